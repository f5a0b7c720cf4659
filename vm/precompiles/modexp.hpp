#pragma once
/// Arbitrary-precision modular exponentiation: precompile 0x05 with the EIP-198 input format and EIP-2565
/// pricing. Internal to vm/precompiles (exposed for its tests). Thread-safe; allocates only for the numbers
/// present in the input and the mod_len-byte output, never for the zeros implied past the end of the input.

#include <cstdint>
#include <string_view>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"

namespace swarm::vm {

enum class [[nodiscard]] ModexpError{
    kTooLarge,     ///< a modulus over kMaxModexpModulusLength or an input over 2^31 bytes (no block could pay)
    kOutOfMemory,  ///< OpenSSL could not allocate a number
};

/// A short, stable English name of the error.
std::string_view to_string(ModexpError e) noexcept;

/// The longest modulus modexp() computes with: 16 MiB, which EIP-2565 prices at over 10^12 gas.
inline constexpr uint64_t kMaxModexpModulusLength = uint64_t{1} << 24;

/// EIP-2565 gas of an EIP-198 input: max(200, mult_complexity * iteration_count / 3) with
/// mult_complexity = ceil(max(base_len, mod_len) / 8)^2 and iteration_count from the exponent's length and
/// its first 32 bytes. Lengths are 32-byte big-endian words; missing input bytes are zero. Saturates at
/// UINT64_MAX, so lengths that no gas could pay for never overflow.
uint64_t modexp_gas(bytes_view input) noexcept;

/// base^exp mod modulus as mod_len big-endian bytes (EIP-198). A zero modulus gives mod_len zero bytes,
/// mod_len = 0 an empty output, and 0^0 = 1. Fails with kTooLarge when mod_len > kMaxModexpModulusLength
/// (callers charge modexp_gas() first, so in practice this never happens) or kOutOfMemory.
Result<bytes, ModexpError> modexp(bytes_view input) noexcept;

}  // namespace swarm::vm
