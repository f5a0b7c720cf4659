#pragma once
/// The Solidity ABI codec (https://docs.soliditylang.org/en/latest/abi-spec.html, "Formal Specification of
/// the Encoding"): encoding and strict decoding of a tuple of values by a type list, as used for call data
/// (after the selector), return data, event data and revert payloads.
///
/// Decoding is strict and bounded. It returns an AbiError, never crashes or asserts, for:
///   - data too short for a head, a length word or a tail (truncated);
///   - an offset outside the data, above 2^64 or not a multiple of 32 (bad_offset);
///   - a length that cannot fit in the bytes that follow it, for bytes/string (one byte per unit) and for
///     arrays (at least 32 bytes per element), so a tiny input cannot ask for a huge allocation
///     (length_too_large);
///   - a uintN with bits above N, an intN that is not sign-extended, an address with nonzero upper 12 bytes,
///     a bool other than 0 or 1, a bytesN with nonzero padding (dirty_bits);
///   - offsets that alias the same tail so often that the decoded value would outgrow a budget proportional
///     to the input (too_large), the only way a short input could otherwise expand exponentially.
/// This is what solc's ABI decoder v2 rejects, plus misaligned offsets. Like solc, it accepts trailing data
/// and does not look at the padding of bytes/string tails; AbiDecodeOptions::canonical rejects both (every
/// input that is not byte-for-byte the canonical encoding).
///
/// All functions are pure and thread-safe.

#include <cstdint>
#include <span>
#include <vector>

#include "vm/abi/abi_type.hpp"
#include "vm/abi/abi_value.hpp"
#include "vm/abi/error.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"

namespace swarm::vm {

/// How strictly abi_decode reads its input.
struct AbiDecodeOptions {
    /// When true, the data must be exactly the canonical encoding of what it decodes to (no trailing bytes,
    /// no unusual offsets, zero padding after bytes/string): AbiError::non_canonical otherwise. Default false,
    /// as a Solidity contract accepts longer call data.
    bool canonical = false;
    /// Decoded-size budget as a multiple of the input size (plus 4 KiB): a canonical encoding never needs more
    /// than 1. Default 4.
    uint32_t max_expansion = 4;
};

/// The encoding of `values` as the tuple (types...). Returns too_many_values when the counts differ,
/// value_mismatch, value_out_of_range or wrong_length for a value that does not fit its type, bad_type for a
/// type built with invalid parameters, type_too_deep past kAbiMaxTypeDepth.
Result<bytes, AbiError> abi_encode(std::span<const AbiType> types, std::span<const AbiValue> values);

/// The same for a parameter list (the types of `params`).
Result<bytes, AbiError> abi_encode(std::span<const AbiParam> params, std::span<const AbiValue> values);

/// Decodes `data` as the tuple (types...). Returns one value per type, or the first error found (see the file
/// comment).
Result<std::vector<AbiValue>, AbiError> abi_decode(std::span<const AbiType> types, bytes_view data,
                                                   const AbiDecodeOptions& options = {});

/// The same for a parameter list.
Result<std::vector<AbiValue>, AbiError> abi_decode(std::span<const AbiParam> params, bytes_view data,
                                                   const AbiDecodeOptions& options = {});

/// The 32-byte ABI word of a static elementary value (uintN, intN, address, bool, bytesN), with the same
/// checks as abi_encode. Used for indexed event topics. Returns value_mismatch for any other type.
Result<Hash, AbiError> abi_encode_word(const AbiType& type, const AbiValue& value);

/// Decodes one 32-byte word as a static elementary type, with the same strictness as abi_decode.
Result<AbiValue, AbiError> abi_decode_word(const AbiType& type, const Hash& word);

}  // namespace swarm::vm
