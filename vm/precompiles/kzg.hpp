#pragma once
/// KZG proof verification on BLS12-381 and the point-evaluation precompile 0x0a (EIP-4844): given a
/// versioned hash, a commitment P to a polynomial p, a point z, a claimed value y = p(z) and a proof pi, it
/// checks the versioned hash against P and e(P - y G1, -G2) * e(pi, [tau] G2 - z G2) == 1.
/// Internal to vm/precompiles (exposed for its tests). Pure, noexcept, allocation-free and thread-safe (the
/// Miller-loop lines of -G2 and [tau] G2 are computed once, on first use, under the C++ guarantee for the
/// initialisation of function-local statics).

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"

namespace swarm::vm::kzg {

enum class [[nodiscard]] KzgError{
    kBadInputLength,         ///< the precompile input is not exactly 192 bytes
    kVersionedHashMismatch,  ///< the versioned hash is not 0x01 || sha256(commitment)[1:]
    kZNotInField,            ///< z >= BLS_MODULUS
    kYNotInField,            ///< y >= BLS_MODULUS
    kBadCommitment,          ///< the commitment is not a valid compressed G1 point (see bls12_381.hpp)
    kBadProof,               ///< the proof is not a valid compressed G1 point
    kProofRejected,          ///< every input is valid but the pairing check fails
    kBadTrustedSetup,        ///< the built-in [tau] G2 does not decode (a build defect, never an input's)
};

/// A short, stable English name of the error.
std::string_view to_string(KzgError e) noexcept;

/// EIP-4844 constants: the precompile's gas, FIELD_ELEMENTS_PER_BLOB, the versioned-hash version byte.
inline constexpr int64_t kPointEvaluationGas = 50'000;
inline constexpr uint64_t kFieldElementsPerBlob = 4096;
inline constexpr uint8_t kVersionedHashVersion = 0x01;
inline constexpr size_t kPointEvaluationInputSize = 192;

/// [tau] G2 of the EIP-4844 trusted setup (the KZG ceremony), compressed: G2 point 1 of its monomial
/// form, the 4,098th point of c-kzg-4844's trusted_setup.txt (4,096 G1 points in Lagrange form, then the
/// 65 G2 points [tau^i] G2). The only part of the setup a verifier of single proofs needs; built in so that
/// the precompile (consensus) depends on no file at run time. tests/vm/precompiles/kzg_test.cpp checks it
/// against ../shared/fixtures/kzg/trusted_setup.txt.
inline constexpr std::array<uint8_t, 96> kTauG2 = [] {
    constexpr std::string_view hex =
        "b5bfd7dd8cdeb128843bc287230af38926187075cbfbefa81009a2ce615ac53d2914e5870cb452d2afaaab24f3499f72"
        "185cbfee53492714734429b7b38608e23926c911cceceac9a36851477ba4c60b087041de621000edc98edada20c1def2";
    static_assert(hex.size() == 192);
    const auto nibble = [](char c) { return static_cast<uint8_t>(c <= '9' ? c - '0' : c - 'a' + 10); };
    std::array<uint8_t, 96> out{};
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = static_cast<uint8_t>(nibble(hex[2 * i]) << 4 | nibble(hex[2 * i + 1]));
    return out;
}();

/// The consensus specs' verify_kzg_proof (Deneb polynomial commitments): true when the proof shows p(z) = y,
/// false when the inputs are valid but it does not. Fails with kBadCommitment or kBadProof (a point that is
/// not a canonical compressed G1 element; the point at infinity is allowed) and kZNotInField or kYNotInField
/// (z, y are 32-byte big-endian integers that must be below BLS_MODULUS).
Result<bool, KzgError> verify_kzg_proof(std::span<const uint8_t, 48> commitment, std::span<const uint8_t, 32> z,
                                        std::span<const uint8_t, 32> y, std::span<const uint8_t, 48> proof) noexcept;

/// Precompile 0x0a on versioned_hash (32) || z (32) || y (32) || commitment (48) || proof (48): on success
/// FIELD_ELEMENTS_PER_BLOB and BLS_MODULUS as two 32-byte big-endian words. Fails with kBadInputLength,
/// kVersionedHashMismatch, kProofRejected or an error of verify_kzg_proof; the caller consumes all gas on any
/// failure, as EIP-4844 states.
Result<std::array<uint8_t, 64>, KzgError> point_evaluation(bytes_view input) noexcept;

}  // namespace swarm::vm::kzg
