#pragma once
/// Short Weierstrass curves y^2 = x^3 + b (a = 0) over any field of vm/precompiles/tower.hpp, as both pairing
/// curves of the precompiles and their twists are: points, the group law in Jacobian coordinates, scalar
/// multiplication, and the doubling and addition steps of a Miller loop with their line values.
/// Internal to vm/precompiles (exposed for its tests). Every function is pure, noexcept, allocation-free and
/// thread-safe, and none is constant-time.

#include <algorithm>

#include "vm/precompiles/prime_field.hpp"

namespace swarm::vm::ec {

/// A point in Jacobian coordinates (x/z^2, y/z^3); z == 0 is the point at infinity.
template <class F>
struct Jacobian {
    F x{}, y{}, z{};
    constexpr bool is_infinity() const noexcept { return z.is_zero(); }
};

/// An affine point; `infinity` set means the point at infinity (x and y are then zero).
template <class F>
struct Affine {
    F x{}, y{};
    bool infinity = true;
    friend constexpr bool operator==(const Affine& a, const Affine& b) noexcept = default;
};

/// y^2 == x^3 + b (the point at infinity is on every curve).
template <class F>
bool on_curve(const Affine<F>& p, const F& b) noexcept {
    if (p.infinity) return true;
    return sqr(p.y) == sqr(p.x) * p.x + b;
}

template <class F>
Affine<F> neg(const Affine<F>& a) noexcept {
    return {a.x, -a.y, a.infinity};
}

template <class F>
Jacobian<F> to_jacobian(const Affine<F>& a) noexcept {
    if (a.infinity) return {};
    return {a.x, a.y, F::one()};
}

/// One field inversion.
template <class F>
Affine<F> to_affine(const Jacobian<F>& p) noexcept {
    if (p.is_infinity()) return {};
    const F zi = inv(p.z);
    const F zi2 = sqr(zi);
    return {p.x * zi2, p.y * zi2 * zi, false};
}

/// 2p: dbl-2009-l (a = 0).
template <class F>
Jacobian<F> jac_dbl(const Jacobian<F>& p) noexcept {
    if (p.is_infinity()) return p;
    const F a = sqr(p.x);
    const F b = sqr(p.y);
    const F c = sqr(b);
    const F d = dbl(sqr(p.x + b) - a - c);
    const F e = dbl(a) + a;
    const F f = sqr(e);
    const F x3 = f - dbl(d);
    const F y3 = e * (d - x3) - dbl(dbl(dbl(c)));
    const F z3 = dbl(p.y * p.z);
    return {x3, y3, z3};
}

/// p + q: add-2007-bl, made complete by falling back to doubling (p == q) and infinity (p == -q).
template <class F>
Jacobian<F> jac_add(const Jacobian<F>& p, const Jacobian<F>& q) noexcept {
    if (p.is_infinity()) return q;
    if (q.is_infinity()) return p;
    const F z1z1 = sqr(p.z);
    const F z2z2 = sqr(q.z);
    const F u1 = p.x * z2z2;
    const F u2 = q.x * z1z1;
    const F s1 = p.y * q.z * z2z2;
    const F s2 = q.y * p.z * z1z1;
    const F h = u2 - u1;
    const F rr = s2 - s1;
    if (h.is_zero()) {
        if (rr.is_zero()) return jac_dbl(p);
        return {};
    }
    const F i = sqr(dbl(h));
    const F j = h * i;
    const F r2 = dbl(rr);
    const F v = u1 * i;
    const F x3 = sqr(r2) - j - dbl(v);
    const F y3 = r2 * (v - x3) - dbl(s1 * j);
    const F z3 = (sqr(p.z + q.z) - z1z1 - z2z2) * h;
    return {x3, y3, z3};
}

/// p + q with q affine: madd-2007-bl, complete like jac_add.
template <class F>
Jacobian<F> jac_add_mixed(const Jacobian<F>& p, const Affine<F>& q) noexcept {
    if (q.infinity) return p;
    if (p.is_infinity()) return to_jacobian(q);
    const F z1z1 = sqr(p.z);
    const F u2 = q.x * z1z1;
    const F s2 = q.y * p.z * z1z1;
    const F h = u2 - p.x;
    const F rr = s2 - p.y;
    if (h.is_zero()) {
        if (rr.is_zero()) return jac_dbl(p);
        return {};
    }
    const F hh = sqr(h);
    const F i = dbl(dbl(hh));
    const F j = h * i;
    const F r2 = dbl(rr);
    const F v = p.x * i;
    const F x3 = sqr(r2) - j - dbl(v);
    const F y3 = r2 * (v - x3) - dbl(p.y * j);
    const F z3 = sqr(p.z + h) - z1z1 - hh;
    return {x3, y3, z3};
}

/// k p by signed double-and-add over the non-adjacent form of k, with mixed additions of +-p. Exact for any
/// point of the curve (k is not reduced modulo a group order).
template <class F, size_t N>
Jacobian<F> jac_mul_naf(const Affine<F>& p, const field::Naf<N>& naf) noexcept {
    const Affine<F> minus_p = neg(p);
    Jacobian<F> r{};
    for (size_t i = naf.size; i-- > 0;) {
        r = jac_dbl(r);
        if (naf.digits[i] > 0) r = jac_add_mixed(r, p);
        if (naf.digits[i] < 0) r = jac_add_mixed(r, minus_p);
    }
    return r;
}

/// a p + b q by interleaved signed double-and-add (Straus): the doublings are shared, so this costs little more
/// than one of the two products. Exact for any points of the curve.
template <class F, size_t N>
Jacobian<F> jac_mul2_naf(const Affine<F>& p, const field::Naf<N>& a, const Affine<F>& q,
                         const field::Naf<N>& b) noexcept {
    const Affine<F> minus_p = neg(p), minus_q = neg(q);
    Jacobian<F> r{};
    for (size_t i = std::max(a.size, b.size); i-- > 0;) {
        r = jac_dbl(r);
        const int8_t da = i < a.size ? a.digits[i] : 0;
        const int8_t db = i < b.size ? b.digits[i] : 0;
        if (da != 0) r = jac_add_mixed(r, da > 0 ? p : minus_p);
        if (db != 0) r = jac_add_mixed(r, db > 0 ? q : minus_q);
    }
    return r;
}

/// k p for any k.
template <class F, size_t N>
Affine<F> mul(const Affine<F>& p, const field::Limbs<N>& k) noexcept {
    return to_affine(jac_mul_naf(p, field::to_naf(k)));
}

// ---- Miller loop steps ---------------------------------------------------------------------------------
//
// T runs over multiples of a twist point Q' in Jacobian coordinates over Fp2; the line through T (and Q')
// is evaluated at a point P = (xp, yp) of the curve over Fp after the untwisting map. For either twist type
// the line, scaled by a factor in Fp2 (which the final exponentiation maps to 1), is
//   l_y yp + l_x xp + l_c
// times powers of w that depend on the twist: a D-type twist (bn254) puts l_y at w^0, l_x at w^1 and l_c at
// w^3; an M-type twist (BLS12-381) puts l_c at w^0, l_x at w^2 and l_y at w^3 (see tower.hpp's
// mul_by_w013 and mul_by_w023). These steps need T != +-Q' and T of order above 2, which holds for points
// of prime order r while the loop's multiples stay below r.

/// The coefficients of a line with P's coordinates folded in: y_term = l_y yp, x_term = l_x xp, c = l_c.
template <class F2>
struct Line {
    F2 y_term, x_term, c;
};

/// T <- 2T and the tangent at T, scaled by 2 Y Z^3: y_term = Z3 Z^2 yp, x_term = -3 X^2 Z^2 xp,
/// c = 3 X^3 - 2 Y^2, where Z3 = 2 Y Z. `xp_neg` is -xp.
template <class F2, class F>
Line<F2> doubling_step(Jacobian<F2>& t, const F& xp_neg, const F& yp) noexcept {
    const F2 a = sqr(t.x);
    const F2 b = sqr(t.y);
    const F2 c = sqr(b);
    const F2 d = dbl(sqr(t.x + b) - a - c);
    const F2 e = dbl(a) + a;
    const F2 zz = sqr(t.z);
    const F2 x3 = sqr(e) - dbl(d);
    const F2 y3 = e * (d - x3) - dbl(dbl(dbl(c)));
    const F2 z3 = dbl(t.y * t.z);
    const Line<F2> line{z3 * zz * yp, e * zz * xp_neg, e * t.x - dbl(b)};
    t = {x3, y3, z3};
    return line;
}

/// T <- T + Q (Q affine, (xq, yq)) and the chord through them, scaled by Z3 = Z H: y_term = Z3 yp,
/// x_term = -R xp, c = R xq - Z3 yq, with H = xq Z^2 - X and R = yq Z^3 - Y.
template <class F2, class F>
Line<F2> addition_step(Jacobian<F2>& t, const F2& xq, const F2& yq, const F& xp_neg, const F& yp) noexcept {
    const F2 zz = sqr(t.z);
    const F2 h = xq * zz - t.x;
    const F2 r = yq * zz * t.z - t.y;
    const F2 hh = sqr(h);
    const F2 hhh = hh * h;
    const F2 v = t.x * hh;
    const F2 x3 = sqr(r) - hhh - dbl(v);
    const F2 y3 = r * (v - x3) - t.y * hhh;
    const F2 z3 = t.z * h;
    const Line<F2> line{z3 * yp, r * xp_neg, r * xq - z3 * yq};
    t = {x3, y3, z3};
    return line;
}

}  // namespace swarm::vm::ec
