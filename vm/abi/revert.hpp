#pragma once
/// Revert data as Solidity produces it (docs, "Error handling"): Error(string) for require/revert with a
/// message (selector 0x08c379a0), Panic(uint256) for failed asserts, arithmetic overflow, division by zero
/// and the like (selector 0x4e487b71), and custom errors (encoded like calls).

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vm/abi/abi_value.hpp"
#include "vm/abi/codec.hpp"
#include "vm/abi/error.hpp"
#include "vm/abi/signature.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::vm {

/// selector("Error(string)").
inline constexpr Selector kErrorStringSelector{0x08, 0xc3, 0x79, 0xa0};
/// selector("Panic(uint256)").
inline constexpr Selector kPanicSelector{0x4e, 0x48, 0x7b, 0x71};

/// Solidity's panic codes (docs, "Panic via assert and Error via require").
enum class PanicCode : uint8_t {
    generic = 0x00,           ///< generic compiler-inserted panic
    assert_failed = 0x01,     ///< assert(false)
    arithmetic = 0x11,        ///< overflow or underflow outside unchecked { }
    division_by_zero = 0x12,  ///< division or modulo by zero
    enum_conversion = 0x21,   ///< conversion of an out-of-range value to an enum
    storage_encoding = 0x22,  ///< an incorrectly encoded storage byte array
    empty_array_pop = 0x31,   ///< pop() on an empty array
    array_index = 0x32,       ///< an array index out of bounds
    out_of_memory = 0x41,     ///< too much memory or an array too large
    zero_function = 0x51,     ///< a call to a zero-initialised internal function variable
};

/// Error(string) revert data carrying `message`. Never fails.
bytes encode_error_string(std::string_view message);

/// Panic(uint256) revert data carrying `code`. Never fails.
bytes encode_panic(const uint256& code);
inline bytes encode_panic(PanicCode code) { return encode_panic(uint256{static_cast<uint64_t>(code)}); }

/// The message of Error(string) revert data. Returns bad_selector for other data, errors as abi_decode for
/// a malformed payload.
Result<std::string, AbiError> decode_error_string(bytes_view data);

/// The code of Panic(uint256) revert data. Returns bad_selector for other data, errors as abi_decode.
Result<uint256, AbiError> decode_panic(bytes_view data);

/// Revert data for custom error e with `args`. Errors as abi_encode.
Result<bytes, AbiError> encode_custom_error(const AbiCustomError& e, std::span<const AbiValue> args);

/// The arguments of custom error e from revert data. Returns bad_selector when the data does not start with
/// e's selector, errors as abi_decode.
Result<std::vector<AbiValue>, AbiError> decode_custom_error(const AbiCustomError& e, bytes_view data,
                                                            const AbiDecodeOptions& options = {});

}  // namespace swarm::vm
