#include "vm/precompiles/kzg.hpp"

#include <cstring>

#include "vm/crypto/hashes.hpp"
#include "vm/precompiles/bls12_381.hpp"

namespace swarm::vm::kzg {

std::string_view to_string(KzgError e) noexcept {
    switch (e) {
        case KzgError::kBadInputLength:
            return "point-evaluation input is not 192 bytes";
        case KzgError::kVersionedHashMismatch:
            return "versioned hash does not match the commitment";
        case KzgError::kZNotInField:
            return "z not below BLS_MODULUS";
        case KzgError::kYNotInField:
            return "y not below BLS_MODULUS";
        case KzgError::kBadCommitment:
            return "commitment is not a valid G1 point";
        case KzgError::kBadProof:
            return "proof is not a valid G1 point";
        case KzgError::kProofRejected:
            return "KZG proof does not verify";
        case KzgError::kBadTrustedSetup:
            return "built-in trusted setup point does not decode";
    }
    return "unknown KZG error";
}

namespace {

using namespace bls12_381;

// The two fixed second arguments of the pairing check, -G2 and [tau] G2, with their Miller-loop lines;
// computed once (thread-safe static initialisation).
struct Setup {
    bool ok = false;  // false only if the built-in [tau] G2 did not decode
    G2Prepared minus_g2, tau_g2;
};

const Setup& setup() noexcept {
    static const Setup s = [] {
        Setup r;
        const auto tau = decompress_g2(kTauG2);
        if (!tau) return r;
        r.ok = true;
        r.minus_g2 = prepare_g2(g2_neg(g2_generator()));
        r.tau_g2 = prepare_g2(*tau);
        return r;
    }();
    return s;
}

// A 32-byte big-endian scalar below r, or nullopt.
std::optional<field::Limbs<4>> read_scalar(std::span<const uint8_t, 32> in) noexcept {
    const field::Limbs<4> v = field::load_be<4>(in.data());
    if (!field::less(v, kGroupOrder)) return std::nullopt;
    return v;
}

}  // namespace

Result<bool, KzgError> verify_kzg_proof(std::span<const uint8_t, 48> commitment, std::span<const uint8_t, 32> z_bytes,
                                        std::span<const uint8_t, 32> y_bytes,
                                        std::span<const uint8_t, 48> proof_bytes) noexcept {
    const auto p = decompress_g1(commitment);
    if (!p) return fail(KzgError::kBadCommitment);
    const auto z = read_scalar(z_bytes);
    if (!z) return fail(KzgError::kZNotInField);
    const auto y = read_scalar(y_bytes);
    if (!y) return fail(KzgError::kYNotInField);
    const auto proof = decompress_g1(proof_bytes);
    if (!proof) return fail(KzgError::kBadProof);
    const Setup& s = setup();
    if (!s.ok) return fail(KzgError::kBadTrustedSetup);

    // The specs check e(P - y G1, -G2) e(pi, [tau] G2 - z G2) = 1. By bilinearity e(pi, -z G2) = e(z pi, -G2),
    // so this is e(P - y G1 + z pi, -G2) e(pi, [tau] G2) = 1: the same value for every input, with both G2
    // arguments fixed (their lines computed once) and the scalars applied in G1, in one Straus multiplication.
    const G1Affine lhs = ec::to_affine(
        ec::jac_add_mixed(ec::jac_mul2_naf(g1_neg(g1_generator()), field::to_naf(*y), *proof, field::to_naf(*z)), *p));
    const G1Affine ps[] = {lhs, *proof};
    const G2Prepared* const qs[] = {&s.minus_g2, &s.tau_g2};
    return multi_pairing(ps, std::span<const G2Prepared* const>(qs)) == Fp12::one();
}

Result<std::array<uint8_t, 64>, KzgError> point_evaluation(bytes_view input) noexcept {
    if (input.size() != kPointEvaluationInputSize) return fail(KzgError::kBadInputLength);
    const uint8_t* in = input.data();
    const std::span<const uint8_t, 32> versioned_hash(in, 32);
    const std::span<const uint8_t, 32> z(in + 32, 32);
    const std::span<const uint8_t, 32> y(in + 64, 32);
    const std::span<const uint8_t, 48> commitment(in + 96, 48);
    const std::span<const uint8_t, 48> proof(in + 144, 48);

    // EIP-4844 kzg_to_versioned_hash: VERSIONED_HASH_VERSION_KZG || sha256(commitment)[1:].
    Hash h = sha256(bytes_view(commitment.data(), commitment.size()));
    h.bytes[0] = kVersionedHashVersion;
    if (std::memcmp(h.data(), versioned_hash.data(), 32) != 0) return fail(KzgError::kVersionedHashMismatch);

    auto ok = verify_kzg_proof(commitment, z, y, proof);
    if (!ok) return fail(ok.error());
    if (!*ok) return fail(KzgError::kProofRejected);

    std::array<uint8_t, 64> out{};
    field::store_be(field::Limbs<4>{kFieldElementsPerBlob, 0, 0, 0}, out.data());
    field::store_be(kGroupOrder, out.data() + 32);
    return out;
}

}  // namespace swarm::vm::kzg
