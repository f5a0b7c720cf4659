#pragma once
/// The BLAKE2b compression function F with a caller-chosen round count: precompile 0x09 (EIP-152).
/// Internal to vm/precompiles (exposed for its tests). Pure, noexcept, allocation-free and thread-safe.

#include <array>
#include <cstdint>
#include <string_view>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"

namespace swarm::vm {

enum class [[nodiscard]] Blake2fError{
    kBadLength,     ///< EIP-152: the input must be exactly 213 bytes
    kBadFinalFlag,  ///< EIP-152: the final-block flag byte must be 0 or 1
};

/// A short, stable English name of the error.
std::string_view to_string(Blake2fError e) noexcept;

/// EIP-152 input size: rounds (4) || h (64) || m (128) || t (16) || f (1).
inline constexpr size_t kBlake2fInputSize = 213;

/// RFC 7693 F(h, m, t, f) with `rounds` rounds (BLAKE2b itself uses 12); the message schedule repeats
/// every 10 rounds. Updates `h` in place.
void blake2b_compress(uint32_t rounds, uint64_t h[8], const uint64_t m[16], const uint64_t t[2],
                      bool final_block) noexcept;

/// The round count of an EIP-152 input (its first 4 bytes, big-endian), which is also the gas cost;
/// 0 when the input is shorter than 4 bytes.
uint32_t blake2f_rounds(bytes_view input) noexcept;

/// Precompile 0x09 on an EIP-152 input: the new state vector h as 8 little-endian 64-bit words.
/// Fails with kBadLength (input not 213 bytes) or kBadFinalFlag (last byte not 0 or 1).
Result<std::array<uint8_t, 64>, Blake2fError> blake2f(bytes_view input) noexcept;

}  // namespace swarm::vm
