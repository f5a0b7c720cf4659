#pragma once
/// The extension tower both pairing curves of the precompiles use, over a prime field F with p = 3 mod 4
/// and p = 1 mod 6:
///   Fp2  = F[i] / (i^2 + 1),
///   Fp6  = Fp2[v] / (v^3 - xi) with xi = kXi + i (bn254: 9 + i, BLS12-381: 1 + i),
///   Fp12 = Fp6[w] / (w^2 - v), so w^6 = xi.
/// As a polynomial in w over Fp2 the coefficients of w^0..w^5 of an Fp12 element are
/// c0.c0, c1.c0, c0.c1, c1.c1, c0.c2, c1.c2.
/// Internal to vm/precompiles (exposed for its tests). Values are plain structs; every function is pure,
/// constexpr, noexcept and thread-safe, and none is constant-time.

#include <array>
#include <optional>

#include "vm/precompiles/prime_field.hpp"

namespace swarm::vm::field {

// ---------------------------------------------------------------------------------------------------------
// Fp2 = F[i] / (i^2 + 1)

/// c0 + c1 i.
template <class F>
struct Fp2 {
    F c0, c1;

    static constexpr Fp2 zero() noexcept { return {}; }
    static constexpr Fp2 one() noexcept { return {F::one(), F::zero()}; }
    constexpr bool is_zero() const noexcept { return c0.is_zero() && c1.is_zero(); }
    friend constexpr bool operator==(const Fp2& a, const Fp2& b) noexcept = default;
};

/// Componentwise addition, subtraction, negation and doubling.
template <class F>
constexpr Fp2<F> operator+(const Fp2<F>& a, const Fp2<F>& b) noexcept {
    return {a.c0 + b.c0, a.c1 + b.c1};
}
template <class F>
constexpr Fp2<F> operator-(const Fp2<F>& a, const Fp2<F>& b) noexcept {
    return {a.c0 - b.c0, a.c1 - b.c1};
}
template <class F>
constexpr Fp2<F> operator-(const Fp2<F>& a) noexcept {
    return {-a.c0, -a.c1};
}
template <class F>
constexpr Fp2<F> dbl(const Fp2<F>& a) noexcept {
    return {dbl(a.c0), dbl(a.c1)};
}

/// Karatsuba: three F products.
template <class F>
constexpr Fp2<F> operator*(const Fp2<F>& a, const Fp2<F>& b) noexcept {
    const F t0 = a.c0 * b.c0;
    const F t1 = a.c1 * b.c1;
    return {t0 - t1, (a.c0 + a.c1) * (b.c0 + b.c1) - t0 - t1};
}

/// (a0 + a1 i)^2 = (a0 + a1)(a0 - a1) + 2 a0 a1 i: two F products.
template <class F>
constexpr Fp2<F> sqr(const Fp2<F>& a) noexcept {
    const F t = a.c0 * a.c1;
    return {(a.c0 + a.c1) * (a.c0 - a.c1), dbl(t)};
}

/// Scaling by an element of F.
template <class F>
constexpr Fp2<F> operator*(const Fp2<F>& a, const F& s) noexcept {
    return {a.c0 * s, a.c1 * s};
}

/// The conjugate a0 - a1 i, which is also the Frobenius map a^p.
template <class F>
constexpr Fp2<F> conj(const Fp2<F>& a) noexcept {
    return {a.c0, -a.c1};
}

/// a * xi with xi = kXi + i: (kXi a0 - a1) + (kXi a1 + a0) i, using additions only.
template <unsigned kXi, class F>
constexpr Fp2<F> mul_by_xi(const Fp2<F>& a) noexcept {
    const Fp2<F> k = mul_small<kXi>(a);
    return {k.c0 - a.c1, k.c1 + a.c0};
}

/// a^-1 = conj(a) / (a0^2 + a1^2); zero maps to zero.
template <class F>
constexpr Fp2<F> inv(const Fp2<F>& a) noexcept {
    const F n = inv(sqr(a.c0) + sqr(a.c1));
    return {a.c0 * n, -(a.c1 * n)};
}

/// A square root of a, or nullopt when a is not a square in Fp2; which of the two roots is unspecified.
/// Through the norm: if a = (x0 + x1 i)^2 then n = a0^2 + a1^2 = (x0^2 + x1^2)^2 must be a square, and with
/// s = +-sqrt(n), x0^2 is (a0 + s) / 2 or (a0 - s) / 2 and x1 = a1 / (2 x0); when x0 = 0, x1^2 = -a0. Both
/// candidates are tried and a root is returned only once squaring it gives a back.
template <class F>
constexpr std::optional<Fp2<F>> sqrt(const Fp2<F>& a) noexcept {
    const std::optional<F> s = sqrt(sqr(a.c0) + sqr(a.c1));
    if (!s) return std::nullopt;
    const F half = inv(F::from_u64(2));
    for (const F& t : {(a.c0 + *s) * half, (a.c0 - *s) * half}) {
        const std::optional<F> x0 = sqrt(t);
        if (!x0) continue;
        Fp2<F> root;
        if (!x0->is_zero()) {
            root = {*x0, a.c1 * inv(dbl(*x0))};
        } else {
            const std::optional<F> x1 = sqrt(-a.c0);
            if (!x1) continue;
            root = {F::zero(), *x1};
        }
        if (sqr(root) == a) return root;
    }
    return std::nullopt;
}

/// Whether a is the larger of a and -a in the order that compares c1 first, then c0 (the "sign" of the
/// ZCash encoding of a G2 point).
template <class F>
constexpr bool is_lexicographically_largest(const Fp2<F>& a) noexcept {
    if (!a.c1.is_zero()) return is_lexicographically_largest(a.c1);
    return is_lexicographically_largest(a.c0);
}

// ---------------------------------------------------------------------------------------------------------
// Fp6 = Fp2[v] / (v^3 - xi)

/// c0 + c1 v + c2 v^2.
template <class F, unsigned kXi>
struct Fp6 {
    Fp2<F> c0, c1, c2;

    static constexpr Fp6 zero() noexcept { return {}; }
    static constexpr Fp6 one() noexcept { return {Fp2<F>::one(), Fp2<F>::zero(), Fp2<F>::zero()}; }
    constexpr bool is_zero() const noexcept { return c0.is_zero() && c1.is_zero() && c2.is_zero(); }
    friend constexpr bool operator==(const Fp6& a, const Fp6& b) noexcept = default;
};

/// Componentwise addition, subtraction and negation.
template <class F, unsigned X>
constexpr Fp6<F, X> operator+(const Fp6<F, X>& a, const Fp6<F, X>& b) noexcept {
    return {a.c0 + b.c0, a.c1 + b.c1, a.c2 + b.c2};
}
template <class F, unsigned X>
constexpr Fp6<F, X> operator-(const Fp6<F, X>& a, const Fp6<F, X>& b) noexcept {
    return {a.c0 - b.c0, a.c1 - b.c1, a.c2 - b.c2};
}
template <class F, unsigned X>
constexpr Fp6<F, X> operator-(const Fp6<F, X>& a) noexcept {
    return {-a.c0, -a.c1, -a.c2};
}

/// Karatsuba over the three coefficients: six Fp2 products.
template <class F, unsigned X>
constexpr Fp6<F, X> operator*(const Fp6<F, X>& a, const Fp6<F, X>& b) noexcept {
    const Fp2<F> t0 = a.c0 * b.c0;
    const Fp2<F> t1 = a.c1 * b.c1;
    const Fp2<F> t2 = a.c2 * b.c2;
    const Fp2<F> c0 = mul_by_xi<X>((a.c1 + a.c2) * (b.c1 + b.c2) - t1 - t2) + t0;
    const Fp2<F> c1 = (a.c0 + a.c1) * (b.c0 + b.c1) - t0 - t1 + mul_by_xi<X>(t2);
    const Fp2<F> c2 = (a.c0 + a.c2) * (b.c0 + b.c2) - t0 - t2 + t1;
    return {c0, c1, c2};
}

/// Chung-Hasan squaring (SQR2): two Fp2 products and three squarings.
template <class F, unsigned X>
constexpr Fp6<F, X> sqr(const Fp6<F, X>& a) noexcept {
    const Fp2<F> s0 = sqr(a.c0);
    const Fp2<F> s1 = dbl(a.c0 * a.c1);
    const Fp2<F> s2 = sqr(a.c0 - a.c1 + a.c2);
    const Fp2<F> s3 = dbl(a.c1 * a.c2);
    const Fp2<F> s4 = sqr(a.c2);
    return {s0 + mul_by_xi<X>(s3), s1 + mul_by_xi<X>(s4), s1 + s2 + s3 - s0 - s4};
}

/// Scaling by an element of Fp2.
template <class F, unsigned X>
constexpr Fp6<F, X> operator*(const Fp6<F, X>& a, const Fp2<F>& s) noexcept {
    return {a.c0 * s, a.c1 * s, a.c2 * s};
}

/// a * v = xi c2 + c0 v + c1 v^2.
template <class F, unsigned X>
constexpr Fp6<F, X> mul_by_v(const Fp6<F, X>& a) noexcept {
    return {mul_by_xi<X>(a.c2), a.c0, a.c1};
}

/// a * (b0 + b1 v): five Fp2 products (a sparse factor of a line function).
template <class F, unsigned X>
constexpr Fp6<F, X> mul_by_01(const Fp6<F, X>& a, const Fp2<F>& b0, const Fp2<F>& b1) noexcept {
    const Fp2<F> t0 = a.c0 * b0;
    const Fp2<F> t1 = a.c1 * b1;
    const Fp2<F> c0 = mul_by_xi<X>(a.c2 * b1) + t0;
    const Fp2<F> c1 = (a.c0 + a.c1) * (b0 + b1) - t0 - t1;
    const Fp2<F> c2 = a.c2 * b0 + t1;
    return {c0, c1, c2};
}

/// a * (b1 v): three Fp2 products.
template <class F, unsigned X>
constexpr Fp6<F, X> mul_by_1(const Fp6<F, X>& a, const Fp2<F>& b1) noexcept {
    return {mul_by_xi<X>(a.c2 * b1), a.c0 * b1, a.c1 * b1};
}

/// a^-1 through the norm to Fp2; zero maps to zero.
template <class F, unsigned X>
constexpr Fp6<F, X> inv(const Fp6<F, X>& a) noexcept {
    const Fp2<F> t0 = sqr(a.c0) - mul_by_xi<X>(a.c1 * a.c2);
    const Fp2<F> t1 = mul_by_xi<X>(sqr(a.c2)) - a.c0 * a.c1;
    const Fp2<F> t2 = sqr(a.c1) - a.c0 * a.c2;
    const Fp2<F> d = inv(a.c0 * t0 + mul_by_xi<X>(a.c2 * t1 + a.c1 * t2));
    return {t0 * d, t1 * d, t2 * d};
}

// ---------------------------------------------------------------------------------------------------------
// Fp12 = Fp6[w] / (w^2 - v)

/// c0 + c1 w.
template <class F, unsigned kXi>
struct Fp12 {
    Fp6<F, kXi> c0, c1;

    static constexpr Fp12 one() noexcept { return {Fp6<F, kXi>::one(), Fp6<F, kXi>::zero()}; }
    friend constexpr bool operator==(const Fp12& a, const Fp12& b) noexcept = default;
};

/// Karatsuba: three Fp6 products.
template <class F, unsigned X>
constexpr Fp12<F, X> operator*(const Fp12<F, X>& a, const Fp12<F, X>& b) noexcept {
    const Fp6<F, X> t0 = a.c0 * b.c0;
    const Fp6<F, X> t1 = a.c1 * b.c1;
    return {t0 + mul_by_v(t1), (a.c0 + a.c1) * (b.c0 + b.c1) - t0 - t1};
}

/// Complex squaring: two Fp6 products.
template <class F, unsigned X>
constexpr Fp12<F, X> sqr(const Fp12<F, X>& a) noexcept {
    const Fp6<F, X> t = a.c0 * a.c1;
    const Fp6<F, X> c0 = (a.c0 + a.c1) * (a.c0 + mul_by_v(a.c1)) - t - mul_by_v(t);
    return {c0, t + t};
}

/// a^(p^6) = c0 - c1 w; on the cyclotomic subgroup (after the easy part of the final exponentiation)
/// this is the inverse.
template <class F, unsigned X>
constexpr Fp12<F, X> conj(const Fp12<F, X>& a) noexcept {
    return {a.c0, -a.c1};
}

/// a^-1 = (c0 - c1 w) / (c0^2 - v c1^2); zero maps to zero.
template <class F, unsigned X>
constexpr Fp12<F, X> inv(const Fp12<F, X>& a) noexcept {
    const Fp6<F, X> t = inv(sqr(a.c0) - mul_by_v(sqr(a.c1)));
    return {a.c0 * t, -(a.c1 * t)};
}

/// a * (l0 + l1 w + l3 w^3): the line value of a D-type twist (bn254). Thirteen Fp2 products.
template <class F, unsigned X>
constexpr Fp12<F, X> mul_by_w013(const Fp12<F, X>& a, const Fp2<F>& l0, const Fp2<F>& l1, const Fp2<F>& l3) noexcept {
    // (l0) + (l1 + l3 v) w
    const Fp6<F, X> t0 = a.c0 * l0;
    const Fp6<F, X> t1 = mul_by_01(a.c1, l1, l3);
    const Fp6<F, X> c1 = mul_by_01(a.c0 + a.c1, l0 + l1, l3) - t0 - t1;
    return {t0 + mul_by_v(t1), c1};
}

/// a * (l0 + l2 w^2 + l3 w^3): the line value of an M-type twist (BLS12-381). Thirteen Fp2 products.
template <class F, unsigned X>
constexpr Fp12<F, X> mul_by_w023(const Fp12<F, X>& a, const Fp2<F>& l0, const Fp2<F>& l2, const Fp2<F>& l3) noexcept {
    // (l0 + l2 v) + (l3 v) w
    const Fp6<F, X> t0 = mul_by_01(a.c0, l0, l2);
    const Fp6<F, X> t1 = mul_by_1(a.c1, l3);
    const Fp6<F, X> c1 = mul_by_01(a.c0 + a.c1, l0, l2 + l3) - t0 - t1;
    return {t0 + mul_by_v(t1), c1};
}

/// gamma[k] = xi^(k (p - 1) / 6), k = 0..5: w^p = w * xi^((p-1)/6), so the coefficient of w^k picks up
/// gamma[k] under the Frobenius map. Computed at compile time.
template <class F, unsigned X>
constexpr std::array<Fp2<F>, 6> frobenius_coefficients() noexcept {
    uint64_t rem = 0;
    const auto e = div_small(sub_small(F::kMont.modulus, 1), 6, rem);
    const Fp2<F> xi{F::from_u64(X), F::one()};
    std::array<Fp2<F>, 6> g{};
    g[0] = Fp2<F>::one();
    g[1] = pow(xi, e);
    for (size_t k = 2; k < 6; ++k) g[k] = g[k - 1] * g[1];
    return g;
}

template <class F, unsigned X>
inline constexpr std::array<Fp2<F>, 6> kFrobenius = frobenius_coefficients<F, X>();

/// The Frobenius map a^p: conjugate every Fp2 coefficient of w^k and multiply it by gamma[k].
template <class F, unsigned X>
constexpr Fp12<F, X> frobenius(const Fp12<F, X>& a) noexcept {
    const auto& g = kFrobenius<F, X>;
    return {{conj(a.c0.c0), conj(a.c0.c1) * g[2], conj(a.c0.c2) * g[4]},
            {conj(a.c1.c0) * g[1], conj(a.c1.c1) * g[3], conj(a.c1.c2) * g[5]}};
}

/// Granger-Scott squaring for elements of the cyclotomic subgroup (norm 1 over Fp6 and Fp4), which is what
/// the hard part of a final exponentiation works on. View a = sum g_k w^k and group the coefficients into
/// the three Fp4 = Fp2[w^3] elements (g0, g3), (g4, g1), (g2, g5). Wrong outside that subgroup.
template <class F, unsigned X>
constexpr Fp12<F, X> cyclotomic_sqr(const Fp12<F, X>& a) noexcept {
    const auto fp4_sqr = [](const Fp2<F>& x, const Fp2<F>& y, Fp2<F>& out0, Fp2<F>& out1) {
        // (x + y s)^2 with s^2 = xi: x^2 + xi y^2 + 2 x y s.
        const Fp2<F> t0 = sqr(x);
        const Fp2<F> t1 = sqr(y);
        out0 = mul_by_xi<X>(t1) + t0;
        out1 = sqr(x + y) - t0 - t1;
    };
    Fp2<F> t0, t1, t2, t3, t4, t5;
    fp4_sqr(a.c0.c0, a.c1.c1, t0, t1);
    fp4_sqr(a.c1.c0, a.c0.c2, t2, t3);
    fp4_sqr(a.c0.c1, a.c1.c2, t4, t5);
    Fp12<F, X> r;
    // c0 coefficients: 3 t - 2 g; c1 coefficients: 3 t + 2 g (with the xi twist on one of them).
    r.c0.c0 = dbl(t0 - a.c0.c0) + t0;
    r.c0.c1 = dbl(t2 - a.c0.c1) + t2;
    r.c0.c2 = dbl(t4 - a.c0.c2) + t4;
    const Fp2<F> t3x = mul_by_xi<X>(t5);
    r.c1.c0 = dbl(t3x + a.c1.c0) + t3x;
    r.c1.c1 = dbl(t1 + a.c1.c1) + t1;
    r.c1.c2 = dbl(t3 + a.c1.c2) + t3;
    return r;
}

/// a^e on the cyclotomic subgroup for a 64-bit e > 0 (cyclotomic squarings, most significant bit first).
template <class F, unsigned X>
constexpr Fp12<F, X> cyclotomic_pow(const Fp12<F, X>& a, uint64_t e) noexcept {
    int top = 63;
    while (top > 0 && ((e >> top) & 1) == 0) --top;
    Fp12<F, X> r = a;
    for (int i = top - 1; i >= 0; --i) {
        r = cyclotomic_sqr(r);
        if ((e >> i) & 1) r = r * a;
    }
    return r;
}

/// a^e on the cyclotomic subgroup for e given by its non-adjacent form (a -1 digit multiplies by the
/// inverse, which there is the free conjugate).
template <class F, unsigned X, size_t N>
constexpr Fp12<F, X> cyclotomic_pow(const Fp12<F, X>& a, const Naf<N>& e) noexcept {
    const Fp12<F, X> a_inv = conj(a);
    Fp12<F, X> r = Fp12<F, X>::one();
    for (size_t i = e.size; i-- > 0;) {
        r = cyclotomic_sqr(r);
        if (e.digits[i] > 0) r = r * a;
        if (e.digits[i] < 0) r = r * a_inv;
    }
    return r;
}

}  // namespace swarm::vm::field
