#pragma once
/// The fields of the alt_bn128 (BN254) curve used by the EIP-196/197 precompiles: the prime field Fp and the
/// tower Fp2 = Fp[i]/(i^2 + 1), Fp6 = Fp2[v]/(v^3 - xi) with xi = 9 + i, Fp12 = Fp6[w]/(w^2 - v), as
/// instances of vm/precompiles/prime_field.hpp and tower.hpp.
/// Internal to vm/precompiles (exposed for its tests). Values are plain structs; every function is pure,
/// constexpr, noexcept and thread-safe. Nothing here is constant-time: the precompiles handle public data only.

#include <cstdint>

#include "vm/precompiles/prime_field.hpp"
#include "vm/precompiles/tower.hpp"

namespace swarm::vm::bn254 {

/// A 256-bit unsigned integer, limbs least significant first (scalars and raw field values).
using Limbs = field::Limbs<4>;

/// The field modulus p = 36u^4 + 36u^3 + 24u^2 + 6u + 1 with u = 4965661367192848881.
inline constexpr Limbs kModulus{0x3c208c16d87cfd47ULL, 0x97816a916871ca8dULL, 0xb85045b68181585dULL,
                                0x30644e72e131a029ULL};
/// The group order r = 36u^4 + 36u^3 + 18u^2 + 6u + 1 (G1, G2 and GT all have order r).
inline constexpr Limbs kGroupOrder{0x43e1f593f0000001ULL, 0x2833e84879b97091ULL, 0xb85045b68181585dULL,
                                   0x30644e72e131a029ULL};
/// The BN parameter u.
inline constexpr uint64_t kCurveU = 4965661367192848881ULL;

struct FpParams {
    static constexpr Limbs kModulus = bn254::kModulus;
};

/// The tower's non-residue xi = 9 + i.
inline constexpr unsigned kXi = 9;

using Fp = field::Fp<FpParams>;
using Fp2 = field::Fp2<Fp>;
using Fp6 = field::Fp6<Fp, kXi>;
using Fp12 = field::Fp12<Fp, kXi>;

/// a * xi.
constexpr Fp2 mul_by_xi(const Fp2& a) noexcept {
    return field::mul_by_xi<kXi>(a);
}

/// The Fp2 element a + b i from raw values below p.
constexpr Fp2 fp2_raw(const Limbs& a, const Limbs& b) noexcept {
    return {Fp::from_raw(a), Fp::from_raw(b)};
}

}  // namespace swarm::vm::bn254
