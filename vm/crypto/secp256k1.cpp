#include "vm/crypto/secp256k1.hpp"

#include <openssl/crypto.h>
#include <openssl/rand.h>
#include <secp256k1.h>
#include <secp256k1_recovery.h>

#include <cstring>
#include <optional>

#include "vm/crypto/keccak.hpp"

namespace swarm {

namespace {

/// The one shared context. Created on first use (C++ guarantees the initialisation runs once even when
/// threads race) and never destroyed, so it outlives every static that might sign in its destructor.
/// libsecp256k1 only reads the context after creation and randomisation, which makes sharing safe.
const secp256k1_context* context() noexcept {
    static const secp256k1_context* const ctx = [] {
        secp256k1_context* c = secp256k1_context_create(SECP256K1_CONTEXT_NONE);
        // Blinding against timing side channels; results do not depend on the seed, so a failing
        // generator only costs the extra protection.
        unsigned char seed[32];
        if (RAND_bytes(seed, sizeof(seed)) == 1) {
            if (secp256k1_context_randomize(c, seed) != 1) {
                // Only fails for a null seed or a static context; the context stays usable unblinded.
            }
            OPENSSL_cleanse(seed, sizeof(seed));
        }
        return c;
    }();
    return ctx;
}

void write_be32(uint8_t out[32], const uint256& v) noexcept {
    store_be(out, v);
}

/// The range checks shared by recovery and verification (Yellow Paper appendix F: 0 < r, s < n; EIP-2:
/// s <= n/2 for transactions). nullopt when the values are in range.
std::optional<CryptoError> range_error(const Signature& sig, LowS low_s) noexcept {
    if (!sig.r || sig.r >= kSecp256k1N) return CryptoError::kInvalidSignatureR;
    if (!sig.s || sig.s >= kSecp256k1N) return CryptoError::kInvalidSignatureS;
    if (low_s == LowS::kRequire && sig.s > kSecp256k1HalfN) return CryptoError::kHighS;
    return std::nullopt;
}

bool serialize_uncompressed(const secp256k1_pubkey& pk, std::array<uint8_t, 64>& xy) noexcept {
    uint8_t out[65];
    size_t len = sizeof(out);
    if (secp256k1_ec_pubkey_serialize(context(), out, &len, &pk, SECP256K1_EC_UNCOMPRESSED) != 1 || len != 65)
        return false;
    std::memcpy(xy.data(), out + 1, 64);
    return true;
}

bool parse_xy(const std::array<uint8_t, 64>& xy, secp256k1_pubkey& pk) noexcept {
    uint8_t in[65];
    in[0] = 0x04;
    std::memcpy(in + 1, xy.data(), 64);
    return secp256k1_ec_pubkey_parse(context(), &pk, in, sizeof(in)) == 1;
}

}  // namespace

std::string_view to_string(CryptoError e) noexcept {
    switch (e) {
        case CryptoError::kInvalidPrivateKey:
            return "invalid private key";
        case CryptoError::kInvalidPublicKey:
            return "invalid public key";
        case CryptoError::kInvalidRecoveryId:
            return "invalid recovery id";
        case CryptoError::kInvalidSignatureR:
            return "invalid signature r";
        case CryptoError::kInvalidSignatureS:
            return "invalid signature s";
        case CryptoError::kHighS:
            return "signature s above n/2";
        case CryptoError::kRecoveryFailed:
            return "public key recovery failed";
        case CryptoError::kSigningFailed:
            return "signing failed";
        case CryptoError::kRandomnessUnavailable:
            return "randomness unavailable";
    }
    return "unknown crypto error";
}

// ---------------------------------------------------------------------------------------------------------
// PublicKey

Result<PublicKey, CryptoError> PublicKey::from_bytes(bytes_view encoded) noexcept {
    uint8_t buf[65];
    size_t len = encoded.size();
    if (len == 64) {
        buf[0] = 0x04;
        std::memcpy(buf + 1, encoded.data(), 64);
        len = 65;
    } else if (len == 65 || len == 33) {
        std::memcpy(buf, encoded.data(), len);
    } else {
        return fail(CryptoError::kInvalidPublicKey);
    }
    // libsecp256k1 also accepts the hybrid prefixes 0x06/0x07; Ethereum keys are 0x04 (or 0x02/0x03).
    if (!(buf[0] == 0x04 && len == 65) && !((buf[0] == 0x02 || buf[0] == 0x03) && len == 33))
        return fail(CryptoError::kInvalidPublicKey);
    secp256k1_pubkey pk;
    if (secp256k1_ec_pubkey_parse(context(), &pk, buf, len) != 1) return fail(CryptoError::kInvalidPublicKey);
    PublicKey key;
    if (!serialize_uncompressed(pk, key.xy_)) return fail(CryptoError::kInvalidPublicKey);
    return key;
}

std::array<uint8_t, 65> PublicKey::uncompressed() const noexcept {
    std::array<uint8_t, 65> out;
    out[0] = 0x04;
    std::memcpy(out.data() + 1, xy_.data(), 64);
    return out;
}

Address PublicKey::address() const noexcept {
    const Hash h = keccak256({xy_.data(), xy_.size()});
    return Address::from_view(h.view().substr(12));
}

// ---------------------------------------------------------------------------------------------------------
// PrivateKey

PrivateKey::~PrivateKey() {
    OPENSSL_cleanse(secret_.data(), secret_.size());
}

Result<PrivateKey, CryptoError> PrivateKey::from_bytes(bytes_view secret) noexcept {
    if (secret.size() != 32) return fail(CryptoError::kInvalidPrivateKey);
    if (secp256k1_ec_seckey_verify(context(), secret.data()) != 1) return fail(CryptoError::kInvalidPrivateKey);
    PrivateKey key;
    std::memcpy(key.secret_.data(), secret.data(), 32);
    return key;
}

PrivateKey PrivateKey::from_seed(std::string_view seed) noexcept {
    Hash h = keccak256(as_bytes(seed));
    while (secp256k1_ec_seckey_verify(context(), h.data()) != 1) h = keccak256(h.view());
    PrivateKey key;
    key.secret_ = h.bytes;
    return key;
}

Result<PrivateKey, CryptoError> PrivateKey::generate() noexcept {
    PrivateKey key;
    // A uniform 256-bit value is >= n with probability ~2^-128; draw again rather than reduce (no bias).
    for (int attempt = 0; attempt < 64; ++attempt) {
        if (RAND_bytes(key.secret_.data(), static_cast<int>(key.secret_.size())) != 1)
            return fail(CryptoError::kRandomnessUnavailable);
        if (secp256k1_ec_seckey_verify(context(), key.secret_.data()) == 1) return key;
    }
    return fail(CryptoError::kRandomnessUnavailable);
}

PublicKey PrivateKey::public_key() const noexcept {
    secp256k1_pubkey pk;
    PublicKey out;
    // Cannot fail: the secret was range-checked when the key was made.
    if (secp256k1_ec_pubkey_create(context(), &pk, secret_.data()) == 1) (void)serialize_uncompressed(pk, out.xy_);
    return out;
}

Address PrivateKey::address() const noexcept {
    return public_key().address();
}

Result<Signature, CryptoError> PrivateKey::sign(const Hash& hash) const noexcept {
    secp256k1_ecdsa_recoverable_signature rsig;
    // nullptr nonce function = RFC 6979; libsecp256k1 always emits low-s signatures.
    if (secp256k1_ecdsa_sign_recoverable(context(), &rsig, hash.data(), secret_.data(), nullptr, nullptr) != 1)
        return fail(CryptoError::kSigningFailed);
    uint8_t compact[64];
    int recid = 0;
    (void)secp256k1_ecdsa_recoverable_signature_serialize_compact(context(), compact, &recid, &rsig);
    Signature sig;
    sig.r = load_be32(compact);
    sig.s = load_be32(compact + 32);
    sig.recovery_id = static_cast<uint8_t>(recid);
    if (sig.recovery_id > 1 || sig.s > kSecp256k1HalfN) return fail(CryptoError::kSigningFailed);
    return sig;
}

// ---------------------------------------------------------------------------------------------------------
// Recovery and verification

Result<PublicKey, CryptoError> recover_public_key(const Hash& hash, const Signature& sig, LowS low_s) noexcept {
    // Ethereum accepts only ids 0 and 1: ids 2/3 (r = x - n) occur with probability ~2^-127 and are
    // rejected by the Yellow Paper's v in {27, 28}.
    if (sig.recovery_id > 1) return fail(CryptoError::kInvalidRecoveryId);
    if (const auto e = range_error(sig, low_s)) return fail(*e);
    uint8_t compact[64];
    write_be32(compact, sig.r);
    write_be32(compact + 32, sig.s);
    secp256k1_ecdsa_recoverable_signature rsig;
    if (secp256k1_ecdsa_recoverable_signature_parse_compact(context(), &rsig, compact, sig.recovery_id) != 1)
        return fail(CryptoError::kRecoveryFailed);
    secp256k1_pubkey pk;
    if (secp256k1_ecdsa_recover(context(), &pk, &rsig, hash.data()) != 1) return fail(CryptoError::kRecoveryFailed);
    PublicKey out;
    if (!serialize_uncompressed(pk, out.xy_)) return fail(CryptoError::kRecoveryFailed);
    return out;
}

Result<Address, CryptoError> recover_address(const Hash& hash, const Signature& sig, LowS low_s) noexcept {
    auto key = recover_public_key(hash, sig, low_s);
    if (!key) return fail(key.error());
    return key->address();
}

bool verify(const PublicKey& key, const Hash& hash, const Signature& sig, LowS low_s) noexcept {
    if (range_error(sig, low_s)) return false;
    secp256k1_pubkey pk;
    if (!parse_xy(key.xy(), pk)) return false;
    uint8_t compact[64];
    write_be32(compact, sig.r);
    write_be32(compact + 32, sig.s);
    secp256k1_ecdsa_signature esig;
    if (secp256k1_ecdsa_signature_parse_compact(context(), &esig, compact) != 1) return false;
    // secp256k1_ecdsa_verify rejects high s by design; normalising first lets kAllowHigh accept it.
    (void)secp256k1_ecdsa_signature_normalize(context(), &esig, &esig);
    return secp256k1_ecdsa_verify(context(), &esig, hash.data(), &pk) == 1;
}

}  // namespace swarm
