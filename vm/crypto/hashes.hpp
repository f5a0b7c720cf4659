#pragma once
/// SHA-256 and RIPEMD-160 through OpenSSL, for the precompiles at 0x02 and 0x03 (Yellow Paper appendix E).
/// Thread-safe; the OpenSSL algorithm objects are fetched once on first use.

#include <array>
#include <cstdint>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"

namespace swarm {

/// SHA-256 (FIPS 180-4) of `data`. Aborts the process only if OpenSSL cannot provide SHA-256 at all
/// (a broken installation, not a property of the input).
Hash sha256(bytes_view data) noexcept;

/// RIPEMD-160 of `data`, 20 bytes. Uses OpenSSL's default provider (OpenSSL >= 3.0.7) or else the legacy
/// provider; aborts the process only if neither offers RIPEMD-160 (a broken installation).
std::array<uint8_t, 20> ripemd160(bytes_view data) noexcept;

}  // namespace swarm
