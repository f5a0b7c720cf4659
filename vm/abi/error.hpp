#pragma once
/// AbiError: why a Solidity ABI operation (type parsing, encoding, decoding) has no result. Untrusted input
/// (calldata, return data, logs, JSON) always ends in one of these, never in an assert or a crash.

#include <cstdint>
#include <string_view>

namespace swarm::vm {

enum class [[nodiscard]] AbiError : uint8_t {
    bad_type,            ///< a type string that is not a supported Solidity ABI type
    type_too_deep,       ///< a type nested deeper than kAbiMaxTypeDepth
    type_too_large,      ///< a static type larger than kAbiMaxStaticSize bytes
    bad_signature,       ///< a function, event or error signature that does not parse
    value_mismatch,      ///< a value whose kind does not fit its type (e.g. a string for a uint256)
    value_out_of_range,  ///< an integer outside its uintN/intN range, or a bool/address of the wrong form
    wrong_length,        ///< a bytesN value of another length, a fixed array or tuple of another size
    too_many_values,     ///< a value list whose size differs from its type list
    truncated,           ///< data ends before a head, a length or a tail it declares
    bad_offset,          ///< an offset that points outside the data or is not a multiple of 32
    length_too_large,    ///< a declared length that cannot fit in the remaining data
    dirty_bits,          ///< a uintN/intN/address/bool/bytesN word that is not in canonical (padded) form
    non_canonical,       ///< data that decodes but is not the canonical encoding (only with canonical decoding)
    too_large,           ///< data whose decoded form would exceed the decoder's budget (an aliasing bomb)
    bad_selector,        ///< call or revert data too short or with another 4-byte selector
    too_many_indexed,    ///< an event with more indexed parameters than topics allow
    bad_topics,          ///< a log whose topics do not match the event (count or topic0)
};

/// A short English description of e.
std::string_view to_string(AbiError e) noexcept;

}  // namespace swarm::vm
