#pragma once
/// BLS12-381 curve arithmetic, the ZCash point encoding and the optimal ate pairing behind the point-evaluation
/// precompile 0x0a (EIP-4844). G1 is the order-r subgroup of y^2 = x^3 + 4 over Fp; G2 is the order-r
/// subgroup of the sextic M-type twist y^2 = x^3 + 4 (1 + u) over Fp2. Internal to vm/precompiles (exposed for
/// its tests). All functions are pure, noexcept, allocation-free and thread-safe; untrusted input gets an
/// error value. Nothing is constant-time (public data only).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "vm/base/result.hpp"
#include "vm/precompiles/bls12_381_field.hpp"
#include "vm/precompiles/curve.hpp"

namespace swarm::vm::bls12_381 {

enum class [[nodiscard]] Bls12381Error{
    kNotCompressed,         ///< the compression flag (top bit of the first byte) is clear
    kBadInfinityEncoding,   ///< the infinity flag is set but the sign flag or a coordinate bit is not zero
    kCoordinateNotInField,  ///< the x coordinate (or one of its Fp parts) is >= p
    kNotOnCurve,            ///< no point of the curve has this x (x^3 + b is not a square)
    kNotInSubgroup,         ///< the point is on the curve but not in the order-r subgroup
};

/// A short, stable English name of the error.
std::string_view to_string(Bls12381Error e) noexcept;

/// Points of G1 (over Fp) and of the twist (over Fp2), projective and affine.
using G1 = ec::Jacobian<Fp>;
using G2 = ec::Jacobian<Fp2>;
using G1Affine = ec::Affine<Fp>;
using G2Affine = ec::Affine<Fp2>;

/// The standard generators of G1 and G2 (the points [1] of the EIP-4844 trusted setup).
G1Affine g1_generator() noexcept;
G2Affine g2_generator() noexcept;

/// Curve membership (the point at infinity is on both curves).
bool on_curve(const G1Affine& p) noexcept;
bool on_curve(const G2Affine& q) noexcept;
/// Whether p is in G1, i.e. r p is the point at infinity. `p` must be on the curve. Decided by the
/// endomorphism sigma(x, y) = (beta x, y), beta a cube root of unity: p is in G1 exactly when
/// sigma(p) = -x^2 p (for such p, (sigma^2 + sigma + 1) p = 0 gives (x^4 - x^2 + 1) p = r p = 0), which costs
/// two multiplications by the 64-bit |x| instead of one by the 255-bit r.
bool in_g1_subgroup(const G1Affine& p) noexcept;
/// Whether q is in G2 (r q is the point at infinity). `q` must be on the twist.
bool in_g2_subgroup(const G2Affine& q) noexcept;

/// The group laws (complete: doubling, inverses and infinity), and k * a for any 256-bit k (not reduced
/// mod r, so exact for any point of the curve).
G1Affine g1_add(const G1Affine& a, const G1Affine& b) noexcept;
G2Affine g2_add(const G2Affine& a, const G2Affine& b) noexcept;
G1Affine g1_mul(const G1Affine& a, const field::Limbs<4>& k) noexcept;
G2Affine g2_mul(const G2Affine& a, const field::Limbs<4>& k) noexcept;
G1Affine g1_neg(const G1Affine& a) noexcept;
G2Affine g2_neg(const G2Affine& a) noexcept;

/// The reduced optimal ate pairing of several pairs multiplied together: prod e(p_i, q_i) in GT, with
/// e(P, Q) = f_{x,Q}(P)^((p^12 - 1) / r) exactly. One Miller loop is shared by up to 8 pairs, then one final
/// exponentiation. Points must be valid (p_i in G1, q_i in G2); pairs with a point at infinity contribute 1;
/// pairs beyond the shorter span are ignored.
Fp12 multi_pairing(std::span<const G1Affine> ps, std::span<const G2Affine> qs) noexcept;

/// The number of line functions of a Miller loop over |x|: 63 doublings and 5 additions.
inline constexpr size_t kMillerSteps = 68;

/// A point of G2 with the lines of its Miller loop computed ahead, for pairings with a fixed second argument
/// (the KZG verifier's -G2 and [tau] G2): each line is then evaluated at P with two Fp2-by-Fp products, and
/// the loop does no G2 arithmetic.
struct G2Prepared {
    std::array<ec::Line<Fp2>, kMillerSteps> lines{};  ///< coefficients of yp, -xp and 1, in the loop's order
    bool infinity = true;
};

/// The lines of q's Miller loop. `q` must be in G2.
G2Prepared prepare_g2(const G2Affine& q) noexcept;

/// multi_pairing with every q_i prepared (none may be null); the same value.
Fp12 multi_pairing(std::span<const G1Affine> ps, std::span<const G2Prepared* const> qs) noexcept;

/// f^((p^12 - 1) / r) for a non-zero f (exposed for its tests).
Fp12 final_exponentiation(const Fp12& f) noexcept;

/// The ZCash compressed encoding (the one of the BLS signature draft and of EIP-4844): x big-endian
/// (for G2, x = x0 + x1 u written x1 then x0) with three flag bits in the top of the first byte:
/// 0x80 compressed (always set here), 0x40 point at infinity (then every other bit is zero), 0x20 set when y is
/// the lexicographically larger of the two roots (for G2, compared on y1 first, then y0).
/// Decoding checks, in this order: the compression flag, the infinity encoding, x < p (each Fp part for
/// G2), that x is on the curve, and membership of G1 or G2 (so the result is a valid group element).
Result<G1Affine, Bls12381Error> decompress_g1(std::span<const uint8_t, 48> in) noexcept;
Result<G2Affine, Bls12381Error> decompress_g2(std::span<const uint8_t, 96> in) noexcept;
std::array<uint8_t, 48> compress_g1(const G1Affine& p) noexcept;
std::array<uint8_t, 96> compress_g2(const G2Affine& q) noexcept;

}  // namespace swarm::vm::bls12_381
