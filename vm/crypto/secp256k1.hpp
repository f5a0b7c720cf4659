#pragma once
/// ECDSA over secp256k1 as Ethereum uses it: recoverable signatures (r, s, recovery id) over a 32-byte hash,
/// public-key recovery, and addresses (the last 20 bytes of keccak256 of the 64-byte uncompressed key).
/// Backed by libsecp256k1 with its recovery module; one library context is created on first use and shared
/// (libsecp256k1 contexts are safe to use from many threads once created). Every function here is
/// thread-safe and never throws.

#include <array>
#include <cstdint>
#include <string_view>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm {

enum class [[nodiscard]] CryptoError{
    kInvalidPrivateKey,      ///< zero or not below the group order n
    kInvalidPublicKey,       ///< wrong length/prefix, or not a point on the curve
    kInvalidRecoveryId,      ///< not 0 or 1 (Ethereum uses only these two)
    kInvalidSignatureR,      ///< r is 0 or >= n
    kInvalidSignatureS,      ///< s is 0 or >= n
    kHighS,                  ///< s > n/2 where EIP-2 low-s is required
    kRecoveryFailed,         ///< no public key matches (hash, r, s, recovery id)
    kSigningFailed,          ///< the library could not produce a signature (practically unreachable)
    kRandomnessUnavailable,  ///< the system random generator failed
};

/// A short, stable English name of the error.
std::string_view to_string(CryptoError e) noexcept;

/// secp256k1 group order n.
inline constexpr uint256 kSecp256k1N{0xbfd25e8cd0364141ULL, 0xbaaedce6af48a03bULL, 0xfffffffffffffffeULL,
                                     0xffffffffffffffffULL};
/// n / 2 (rounded down): the largest s allowed by EIP-2.
inline constexpr uint256 kSecp256k1HalfN{0xdfe92f46681b20a0ULL, 0x5d576e7357a4501dULL, 0xffffffffffffffffULL,
                                         0x7fffffffffffffffULL};

/// A recoverable ECDSA signature. `recovery_id` is 0 or 1 (the parity of R's y coordinate); transactions
/// carry it as v = 27 + id (pre-EIP-155), 35 + 2 * chain_id + id (EIP-155) or the bare id (typed
/// transactions); converting v is the caller's business.
struct Signature {
    uint256 r;
    uint256 s;
    uint8_t recovery_id = 0;

    friend constexpr bool operator==(const Signature&, const Signature&) = default;
};

/// Whether recovery enforces EIP-2's low-s rule.
enum class LowS : uint8_t {
    kAllowHigh,  ///< any s in [1, n-1]: the ecrecover precompile (0x01)
    kRequire,    ///< s <= n/2: transaction signatures from Homestead on (EIP-2)
};

/// A public key, kept as the 64-byte uncompressed point x || y (big-endian coordinates, no 0x04 prefix).
class PublicKey {
  public:
    /// Parses a 65-byte 0x04-prefixed uncompressed key, a 64-byte x || y, or a 33-byte compressed key.
    /// Returns kInvalidPublicKey for any other length or a point that is not on the curve.
    static Result<PublicKey, CryptoError> from_bytes(bytes_view encoded) noexcept;

    /// x || y, 64 bytes.
    const std::array<uint8_t, 64>& xy() const noexcept { return xy_; }
    /// 0x04 || x || y, 65 bytes (SEC 1 uncompressed form).
    std::array<uint8_t, 65> uncompressed() const noexcept;
    /// The Ethereum address: the last 20 bytes of keccak256(x || y).
    Address address() const noexcept;

    friend bool operator==(const PublicKey&, const PublicKey&) = default;

  private:
    friend class PrivateKey;
    friend Result<PublicKey, CryptoError> recover_public_key(const Hash&, const Signature&, LowS) noexcept;
    PublicKey() = default;
    std::array<uint8_t, 64> xy_{};
};

/// A private key: a scalar in [1, n-1], stored as 32 big-endian bytes. The bytes are wiped on destruction.
class PrivateKey {
  public:
    /// Exactly 32 big-endian bytes. Returns kInvalidPrivateKey for another length, zero, or a value >= n.
    static Result<PrivateKey, CryptoError> from_bytes(bytes_view secret) noexcept;

    /// The deterministic key for a seed string: keccak256(seed), re-hashed in the (probability ~2^-128) case
    /// that the digest is not a valid scalar. Matches ethereum/tests BasicTests/keyaddrtest.json
    /// ("cow" -> c85ef7d7...). For tests, simulations and reproducible runs; never for real funds.
    static PrivateKey from_seed(std::string_view seed) noexcept;

    /// A fresh key from OpenSSL's CSPRNG. Returns kRandomnessUnavailable if the generator fails.
    static Result<PrivateKey, CryptoError> generate() noexcept;

    PrivateKey(const PrivateKey&) = default;
    PrivateKey& operator=(const PrivateKey&) = default;
    ~PrivateKey();

    /// The 32 secret bytes (big-endian). The reference lives as long as the key.
    const std::array<uint8_t, 32>& secret() const noexcept { return secret_; }

    /// The matching public key.
    PublicKey public_key() const noexcept;
    /// The matching address (same as public_key().address()).
    Address address() const noexcept;

    /// Signs the 32-byte `hash` with an RFC 6979 deterministic nonce, so the same (key, hash) always gives
    /// the same signature. The result is low-s normalized (s <= n/2, EIP-2) with recovery_id 0 or 1.
    /// Returns kSigningFailed only if libsecp256k1 fails, which it does not for a valid key.
    Result<Signature, CryptoError> sign(const Hash& hash) const noexcept;

  private:
    PrivateKey() = default;
    std::array<uint8_t, 32> secret_{};
};

/// Recovers the public key that produced `sig` over `hash`.
/// Fails with kInvalidRecoveryId (id > 1), kInvalidSignatureR / kInvalidSignatureS (0 or >= n), kHighS
/// (s > n/2 when `low_s` is kRequire) or kRecoveryFailed (no such key, e.g. r is not an x coordinate).
Result<PublicKey, CryptoError> recover_public_key(const Hash& hash, const Signature& sig, LowS low_s) noexcept;

/// recover_public_key(...).address(), with the same failures.
Result<Address, CryptoError> recover_address(const Hash& hash, const Signature& sig, LowS low_s) noexcept;

/// True when `sig` is a valid signature of `hash` by `key` (recovery id ignored; any s in [1, n-1]
/// accepted unless `low_s` is kRequire).
bool verify(const PublicKey& key, const Hash& hash, const Signature& sig, LowS low_s) noexcept;

}  // namespace swarm
