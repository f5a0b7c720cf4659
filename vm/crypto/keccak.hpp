#pragma once
/// Keccak-256 as Ethereum uses it: Keccak-f[1600], rate 1088 bits (136 bytes), capacity 512 bits and the
/// original Keccak padding (domain byte 0x01), which differs from FIPS-202 SHA3-256 (domain byte 0x06).
/// Pure functions, no allocation, thread-safe.

#include <cstddef>
#include <cstdint>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"

namespace swarm {

/// Keccak-256 of `data` (Ethereum's KECCAK256 / "sha3"). Never fails.
Hash keccak256(bytes_view data) noexcept;

/// Applies the 24-round Keccak-f[1600] permutation to `state` in place (lanes in the little-endian order
/// of FIPS-202: lane (x, y) at index x + 5y). Exposed for tests and for hashers with another rate.
void keccak_f1600(uint64_t state[25]) noexcept;

/// Incremental Keccak-256: feed pieces with update() and read the digest with finalize(), which gives the
/// same hash as keccak256() of the concatenated pieces without building the concatenation.
/// Not thread-safe per object (one object per thread); copyable, so a common prefix can be hashed once.
class Keccak256 {
  public:
    /// Bytes absorbed per permutation (1088-bit rate).
    static constexpr size_t kRate = 136;

    Keccak256() noexcept = default;

    /// Absorbs `data`. Returns *this for chaining. Calling update() after finalize() without reset() is a
    /// programmer error (the digest would be of a padded message).
    Keccak256& update(bytes_view data) noexcept;

    /// Pads, permutes and returns the digest of everything absorbed since construction or reset().
    /// The object must be reset() before it is reused.
    Hash finalize() noexcept;

    /// Forgets everything absorbed; the object behaves as freshly constructed.
    void reset() noexcept;

  private:
    uint64_t state_[25]{};
    uint8_t buffer_[kRate]{};
    size_t buffered_ = 0;
};

}  // namespace swarm
