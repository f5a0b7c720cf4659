#pragma once
/// The fields of the BLS12-381 curve used by the point-evaluation precompile (EIP-4844): the 381-bit prime
/// field Fp and the tower Fp2 = Fp[u]/(u^2 + 1), Fp6 = Fp2[v]/(v^3 - xi) with xi = 1 + u,
/// Fp12 = Fp6[w]/(w^2 - v), as instances of vm/precompiles/prime_field.hpp and tower.hpp.
/// Internal to vm/precompiles (exposed for its tests). Values are plain structs; every function is pure,
/// constexpr, noexcept and thread-safe. Nothing here is constant-time: the precompile handles public data only.

#include <cstdint>

#include "vm/precompiles/prime_field.hpp"
#include "vm/precompiles/tower.hpp"

namespace swarm::vm::bls12_381 {

/// The curve parameter x = -0xd201000000010000 (negative): p = (x - 1)^2 (x^4 - x^2 + 1) / 3 + x and
/// r = x^4 - x^2 + 1.
inline constexpr uint64_t kAbsX = 0xd201000000010000ULL;

/// The 381-bit field modulus p.
inline constexpr field::Limbs<6> kModulus{0xb9feffffffffaaabULL, 0x1eabfffeb153ffffULL, 0x6730d2a0f6b0f624ULL,
                                          0x64774b84f38512bfULL, 0x4b1ba7b6434bacd7ULL, 0x1a0111ea397fe69aULL};
/// The 255-bit prime order r of G1, G2 and GT (EIP-4844's BLS_MODULUS).
inline constexpr field::Limbs<4> kGroupOrder{0xffffffff00000001ULL, 0x53bda402fffe5bfeULL, 0x3339d80809a1d805ULL,
                                             0x73eda753299d7d48ULL};

struct FpParams {
    static constexpr field::Limbs<6> kModulus = bls12_381::kModulus;
};

/// The tower's non-residue xi = 1 + u.
inline constexpr unsigned kXi = 1;

using Fp = field::Fp<FpParams>;
using Fp2 = field::Fp2<Fp>;
using Fp6 = field::Fp6<Fp, kXi>;
using Fp12 = field::Fp12<Fp, kXi>;

}  // namespace swarm::vm::bls12_381
