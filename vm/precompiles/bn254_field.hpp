#pragma once
/// The fields of the alt_bn128 (BN254) curve used by the EIP-196/197 precompiles: the prime field Fp with
/// Montgomery multiplication on four 64-bit limbs, and the tower Fp2 = Fp[i]/(i^2 + 1),
/// Fp6 = Fp2[v]/(v^3 - xi) with xi = 9 + i, Fp12 = Fp6[w]/(w^2 - v).
/// Internal to vm/precompiles (exposed for its tests). Values are plain structs; every function is pure,
/// constexpr where it can be, noexcept and thread-safe. Nothing here is constant-time: the precompiles
/// handle public data only.

#include <array>
#include <cstdint>
#include <type_traits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace swarm::vm::bn254 {

using u128 = unsigned __int128;

/// A 256-bit unsigned integer, limbs least significant first (scalars and raw field values).
using Limbs = std::array<uint64_t, 4>;

/// The field modulus p = 36u^4 + 36u^3 + 24u^2 + 6u + 1 with u = 4965661367192848881.
inline constexpr Limbs kModulus{0x3c208c16d87cfd47ULL, 0x97816a916871ca8dULL, 0xb85045b68181585dULL,
                                0x30644e72e131a029ULL};
/// The group order r = 36u^4 + 36u^3 + 18u^2 + 6u + 1 (G1, G2 and GT all have order r).
inline constexpr Limbs kGroupOrder{0x43e1f593f0000001ULL, 0x2833e84879b97091ULL, 0xb85045b68181585dULL,
                                   0x30644e72e131a029ULL};
/// The BN parameter u.
inline constexpr uint64_t kCurveU = 4965661367192848881ULL;

namespace detail {
/// -p^-1 mod 2^64 (Montgomery reduction).
inline constexpr uint64_t kMontInv = 0x87d20782e4866389ULL;
/// R^2 mod p with R = 2^256, to enter Montgomery form.
inline constexpr Limbs kR2{0xf32cfc5b538afa89ULL, 0xb5e71911d44501fbULL, 0x47ab1eff0a417ff6ULL, 0x06d89f71cab8351fULL};
/// R mod p: one in Montgomery form.
inline constexpr Limbs kR{0xd35d438dc58f0d9dULL, 0x0a78eb28f5c70b3dULL, 0x666ea36f7879462cULL, 0x0e0a77c19a07df2fULL};

/// a < b as 256-bit integers.
constexpr bool less(const Limbs& a, const Limbs& b) noexcept {
    for (int i = 3; i >= 0; --i)
        if (a[i] != b[i]) return a[i] < b[i];
    return false;
}

/// a - b, returning the borrow out of the top limb.
constexpr uint64_t sub_borrow(Limbs& out, const Limbs& a, const Limbs& b) noexcept {
#if defined(__x86_64__)
    if (!std::is_constant_evaluated()) {
        // adc/sbb chains; the portable 128-bit form below compiles to far longer code.
        unsigned long long r0, r1, r2, r3;
        unsigned char c = _subborrow_u64(0, a[0], b[0], &r0);
        c = _subborrow_u64(c, a[1], b[1], &r1);
        c = _subborrow_u64(c, a[2], b[2], &r2);
        c = _subborrow_u64(c, a[3], b[3], &r3);
        out = {r0, r1, r2, r3};
        return c;
    }
#endif
    uint64_t borrow = 0;
    for (int i = 0; i < 4; ++i) {
        const u128 d = u128{a[i]} - b[i] - borrow;
        out[i] = static_cast<uint64_t>(d);
        borrow = static_cast<uint64_t>(d >> 64) & 1;
    }
    return borrow;
}

/// a + b, returning the carry out of the top limb.
constexpr uint64_t add_carry(Limbs& out, const Limbs& a, const Limbs& b) noexcept {
#if defined(__x86_64__)
    if (!std::is_constant_evaluated()) {
        unsigned long long r0, r1, r2, r3;
        unsigned char c = _addcarry_u64(0, a[0], b[0], &r0);
        c = _addcarry_u64(c, a[1], b[1], &r1);
        c = _addcarry_u64(c, a[2], b[2], &r2);
        c = _addcarry_u64(c, a[3], b[3], &r3);
        out = {r0, r1, r2, r3};
        return c;
    }
#endif
    uint64_t carry = 0;
    for (int i = 0; i < 4; ++i) {
        const u128 s = u128{a[i]} + b[i] + carry;
        out[i] = static_cast<uint64_t>(s);
        carry = static_cast<uint64_t>(s >> 64);
    }
    return carry;
}

/// Montgomery product a * b * R^-1 mod p for a, b < p, fully reduced. CIOS with the interleaved reduction
/// that needs no fifth limb: valid because the top limb of p is below (2^64 - 1) / 2 - 1, so every
/// intermediate stays below 2p < 2^255 (the "no-carry" variant used by gnark and others).
constexpr Limbs mont_mul(const Limbs& a, const Limbs& b) noexcept {
    uint64_t t[4]{};
    for (int i = 0; i < 4; ++i) {
        u128 acc = u128{a[0]} * b[i] + t[0];
        uint64_t carry_a = static_cast<uint64_t>(acc >> 64);
        const uint64_t lo = static_cast<uint64_t>(acc);
        const uint64_t m = lo * kMontInv;
        u128 red = u128{m} * kModulus[0] + lo;
        uint64_t carry_r = static_cast<uint64_t>(red >> 64);
        for (int j = 1; j < 4; ++j) {
            acc = u128{a[j]} * b[i] + t[j] + carry_a;
            carry_a = static_cast<uint64_t>(acc >> 64);
            red = u128{m} * kModulus[j] + static_cast<uint64_t>(acc) + carry_r;
            carry_r = static_cast<uint64_t>(red >> 64);
            t[j - 1] = static_cast<uint64_t>(red);
        }
        t[3] = carry_a + carry_r;
    }
    Limbs r{t[0], t[1], t[2], t[3]};
    Limbs d{};
    if (sub_borrow(d, r, kModulus) == 0) return d;
    return r;
}
}  // namespace detail

// ---------------------------------------------------------------------------------------------------------
// Fp

/// An element of Fp in Montgomery form (value * 2^256 mod p), always fully reduced.
struct Fp {
    Limbs m{};

    /// The element with the given raw value, which must be below p.
    static constexpr Fp from_raw(const Limbs& raw) noexcept { return Fp{detail::mont_mul(raw, detail::kR2)}; }
    /// The element n (n small).
    static constexpr Fp from_u64(uint64_t n) noexcept { return from_raw(Limbs{n, 0, 0, 0}); }
    static constexpr Fp zero() noexcept { return Fp{}; }
    static constexpr Fp one() noexcept { return Fp{detail::kR}; }

    /// The raw value in [0, p).
    constexpr Limbs raw() const noexcept { return detail::mont_mul(m, Limbs{1, 0, 0, 0}); }
    constexpr bool is_zero() const noexcept { return (m[0] | m[1] | m[2] | m[3]) == 0; }
    friend constexpr bool operator==(const Fp& a, const Fp& b) noexcept { return a.m == b.m; }
};

/// Field operations on reduced inputs give reduced outputs.
constexpr Fp operator+(const Fp& a, const Fp& b) noexcept {
    // Both below p < 2^254, so the sum has no carry out of 256 bits.
    Limbs s{};
    detail::add_carry(s, a.m, b.m);
    Limbs d{};
    if (detail::sub_borrow(d, s, kModulus) == 0) return Fp{d};
    return Fp{s};
}

constexpr Fp operator-(const Fp& a, const Fp& b) noexcept {
    Limbs d{};
    if (detail::sub_borrow(d, a.m, b.m) != 0) detail::add_carry(d, d, kModulus);
    return Fp{d};
}

constexpr Fp operator-(const Fp& a) noexcept {
    return Fp{} - a;
}
constexpr Fp operator*(const Fp& a, const Fp& b) noexcept {
    return Fp{detail::mont_mul(a.m, b.m)};
}
constexpr Fp sqr(const Fp& a) noexcept {
    return a * a;
}
constexpr Fp dbl(const Fp& a) noexcept {
    return a + a;
}

/// a^e for a 256-bit exponent (square and multiply, most significant bit first).
constexpr Fp pow(const Fp& a, const Limbs& e) noexcept {
    Fp r = Fp::one();
    for (int i = 255; i >= 0; --i) {
        r = sqr(r);
        if ((e[i / 64] >> (i % 64)) & 1) r = r * a;
    }
    return r;
}

/// a^-1 by Fermat (a^(p-2)); zero maps to zero.
constexpr Fp inv(const Fp& a) noexcept {
    constexpr Limbs kPMinus2{kModulus[0] - 2, kModulus[1], kModulus[2], kModulus[3]};
    return pow(a, kPMinus2);
}

// ---------------------------------------------------------------------------------------------------------
// Fp2 = Fp[i] / (i^2 + 1)

/// c0 + c1 * i.
struct Fp2 {
    Fp c0, c1;

    static constexpr Fp2 zero() noexcept { return {}; }
    static constexpr Fp2 one() noexcept { return {Fp::one(), Fp::zero()}; }
    constexpr bool is_zero() const noexcept { return c0.is_zero() && c1.is_zero(); }
    friend constexpr bool operator==(const Fp2& a, const Fp2& b) noexcept = default;
};

/// Componentwise addition, subtraction, negation and doubling.
constexpr Fp2 operator+(const Fp2& a, const Fp2& b) noexcept {
    return {a.c0 + b.c0, a.c1 + b.c1};
}
constexpr Fp2 operator-(const Fp2& a, const Fp2& b) noexcept {
    return {a.c0 - b.c0, a.c1 - b.c1};
}
constexpr Fp2 operator-(const Fp2& a) noexcept {
    return {-a.c0, -a.c1};
}
constexpr Fp2 dbl(const Fp2& a) noexcept {
    return {dbl(a.c0), dbl(a.c1)};
}

/// Karatsuba: three Fp products.
constexpr Fp2 operator*(const Fp2& a, const Fp2& b) noexcept {
    const Fp t0 = a.c0 * b.c0;
    const Fp t1 = a.c1 * b.c1;
    return {t0 - t1, (a.c0 + a.c1) * (b.c0 + b.c1) - t0 - t1};
}

/// (a0 + a1 i)^2 = (a0 + a1)(a0 - a1) + 2 a0 a1 i: two Fp products.
constexpr Fp2 sqr(const Fp2& a) noexcept {
    const Fp t = a.c0 * a.c1;
    return {(a.c0 + a.c1) * (a.c0 - a.c1), dbl(t)};
}

/// Scaling by an element of Fp.
constexpr Fp2 operator*(const Fp2& a, const Fp& s) noexcept {
    return {a.c0 * s, a.c1 * s};
}

/// The conjugate a0 - a1 i, which is also the Frobenius map a^p.
constexpr Fp2 conj(const Fp2& a) noexcept {
    return {a.c0, -a.c1};
}

/// a * xi with xi = 9 + i: (9 a0 - a1) + (9 a1 + a0) i, using additions only.
constexpr Fp2 mul_by_xi(const Fp2& a) noexcept {
    const Fp2 a8 = dbl(dbl(dbl(a)));
    const Fp2 a9 = a8 + a;
    return {a9.c0 - a.c1, a9.c1 + a.c0};
}

/// a^-1 = conj(a) / (a0^2 + a1^2); zero maps to zero.
constexpr Fp2 inv(const Fp2& a) noexcept {
    const Fp n = inv(sqr(a.c0) + sqr(a.c1));
    return {a.c0 * n, -(a.c1 * n)};
}

// ---------------------------------------------------------------------------------------------------------
// Fp6 = Fp2[v] / (v^3 - xi)

/// c0 + c1 v + c2 v^2.
struct Fp6 {
    Fp2 c0, c1, c2;

    static constexpr Fp6 zero() noexcept { return {}; }
    static constexpr Fp6 one() noexcept { return {Fp2::one(), Fp2::zero(), Fp2::zero()}; }
    constexpr bool is_zero() const noexcept { return c0.is_zero() && c1.is_zero() && c2.is_zero(); }
    friend constexpr bool operator==(const Fp6& a, const Fp6& b) noexcept = default;
};

/// Componentwise addition, subtraction and negation.
constexpr Fp6 operator+(const Fp6& a, const Fp6& b) noexcept {
    return {a.c0 + b.c0, a.c1 + b.c1, a.c2 + b.c2};
}
constexpr Fp6 operator-(const Fp6& a, const Fp6& b) noexcept {
    return {a.c0 - b.c0, a.c1 - b.c1, a.c2 - b.c2};
}
constexpr Fp6 operator-(const Fp6& a) noexcept {
    return {-a.c0, -a.c1, -a.c2};
}

/// Karatsuba over the three coefficients: six Fp2 products.
constexpr Fp6 operator*(const Fp6& a, const Fp6& b) noexcept {
    const Fp2 t0 = a.c0 * b.c0;
    const Fp2 t1 = a.c1 * b.c1;
    const Fp2 t2 = a.c2 * b.c2;
    const Fp2 c0 = mul_by_xi((a.c1 + a.c2) * (b.c1 + b.c2) - t1 - t2) + t0;
    const Fp2 c1 = (a.c0 + a.c1) * (b.c0 + b.c1) - t0 - t1 + mul_by_xi(t2);
    const Fp2 c2 = (a.c0 + a.c2) * (b.c0 + b.c2) - t0 - t2 + t1;
    return {c0, c1, c2};
}

/// Chung-Hasan squaring (SQR2): two Fp2 products and three squarings.
constexpr Fp6 sqr(const Fp6& a) noexcept {
    const Fp2 s0 = sqr(a.c0);
    const Fp2 s1 = dbl(a.c0 * a.c1);
    const Fp2 s2 = sqr(a.c0 - a.c1 + a.c2);
    const Fp2 s3 = dbl(a.c1 * a.c2);
    const Fp2 s4 = sqr(a.c2);
    return {s0 + mul_by_xi(s3), s1 + mul_by_xi(s4), s1 + s2 + s3 - s0 - s4};
}

/// Scaling by an element of Fp2.
constexpr Fp6 operator*(const Fp6& a, const Fp2& s) noexcept {
    return {a.c0 * s, a.c1 * s, a.c2 * s};
}

/// a * v = xi c2 + c0 v + c1 v^2.
constexpr Fp6 mul_by_v(const Fp6& a) noexcept {
    return {mul_by_xi(a.c2), a.c0, a.c1};
}

/// a * (b0 + b1 v): five Fp2 products (the sparse factor of a line function).
constexpr Fp6 mul_by_01(const Fp6& a, const Fp2& b0, const Fp2& b1) noexcept {
    const Fp2 t0 = a.c0 * b0;
    const Fp2 t1 = a.c1 * b1;
    const Fp2 c0 = mul_by_xi(a.c2 * b1) + t0;
    const Fp2 c1 = (a.c0 + a.c1) * (b0 + b1) - t0 - t1;
    const Fp2 c2 = a.c2 * b0 + t1;
    return {c0, c1, c2};
}

/// a^-1 through the norm to Fp2; zero maps to zero.
constexpr Fp6 inv(const Fp6& a) noexcept {
    const Fp2 t0 = sqr(a.c0) - mul_by_xi(a.c1 * a.c2);
    const Fp2 t1 = mul_by_xi(sqr(a.c2)) - a.c0 * a.c1;
    const Fp2 t2 = sqr(a.c1) - a.c0 * a.c2;
    const Fp2 d = inv(a.c0 * t0 + mul_by_xi(a.c2 * t1 + a.c1 * t2));
    return {t0 * d, t1 * d, t2 * d};
}

// ---------------------------------------------------------------------------------------------------------
// Fp12 = Fp6[w] / (w^2 - v)

/// c0 + c1 w. As a polynomial in w over Fp2 (w^6 = xi) the coefficients of w^0..w^5 are
/// c0.c0, c1.c0, c0.c1, c1.c1, c0.c2, c1.c2.
struct Fp12 {
    Fp6 c0, c1;

    static constexpr Fp12 one() noexcept { return {Fp6::one(), Fp6::zero()}; }
    friend constexpr bool operator==(const Fp12& a, const Fp12& b) noexcept = default;
};

/// Karatsuba: three Fp6 products.
constexpr Fp12 operator*(const Fp12& a, const Fp12& b) noexcept {
    const Fp6 t0 = a.c0 * b.c0;
    const Fp6 t1 = a.c1 * b.c1;
    return {t0 + mul_by_v(t1), (a.c0 + a.c1) * (b.c0 + b.c1) - t0 - t1};
}

/// Complex squaring: two Fp6 products.
constexpr Fp12 sqr(const Fp12& a) noexcept {
    const Fp6 t = a.c0 * a.c1;
    const Fp6 c0 = (a.c0 + a.c1) * (a.c0 + mul_by_v(a.c1)) - t - mul_by_v(t);
    return {c0, t + t};
}

/// a^(p^6) = c0 - c1 w; on the cyclotomic subgroup (after the easy part of the final exponentiation)
/// this is the inverse.
constexpr Fp12 conj(const Fp12& a) noexcept {
    return {a.c0, -a.c1};
}

/// a^-1 = (c0 - c1 w) / (c0^2 - v c1^2); zero maps to zero.
constexpr Fp12 inv(const Fp12& a) noexcept {
    const Fp6 t = inv(sqr(a.c0) - mul_by_v(sqr(a.c1)));
    return {a.c0 * t, -(a.c1 * t)};
}

/// a * l for a line value l = l0 + (l1 + l2 v) w: thirteen Fp2 products instead of eighteen.
constexpr Fp12 mul_by_line(const Fp12& a, const Fp2& l0, const Fp2& l1, const Fp2& l2) noexcept {
    const Fp6 t0 = a.c0 * l0;
    const Fp6 t1 = mul_by_01(a.c1, l1, l2);
    const Fp6 c1 = mul_by_01(a.c0 + a.c1, l0 + l1, l2) - t0 - t1;
    return {t0 + mul_by_v(t1), c1};
}

namespace detail {
constexpr Fp2 fp2_raw(const Limbs& a, const Limbs& b) noexcept {
    return {Fp::from_raw(a), Fp::from_raw(b)};
}

/// kFrobenius[k] = xi^(k (p - 1) / 6), k = 0..5: w^p = w * xi^((p-1)/6), so the coefficient of w^k picks up
/// this factor under the Frobenius map.
inline constexpr std::array<Fp2, 6> kFrobenius{
    Fp2::one(),
    fp2_raw({0xd60b35dadcc9e470ULL, 0x5c521e08292f2176ULL, 0xe8b99fdd76e68b60ULL, 0x1284b71c2865a7dfULL},
            {0xca5cf05f80f362acULL, 0x747992778eeec7e5ULL, 0xa6327cfe12150b8eULL, 0x246996f3b4fae7e6ULL}),
    fp2_raw({0x99e39557176f553dULL, 0xb78cc310c2c3330cULL, 0x4c0bec3cf559b143ULL, 0x2fb347984f7911f7ULL},
            {0x1665d51c640fcba2ULL, 0x32ae2a1d0b7c9dceULL, 0x4ba4cc8bd75a0794ULL, 0x16c9e55061ebae20ULL}),
    fp2_raw({0xdc54014671a0135aULL, 0xdbaae0eda9c95998ULL, 0xdc5ec698b6e2f9b9ULL, 0x063cf305489af5dcULL},
            {0x82d37f632623b0e3ULL, 0x21807dc98fa25bd2ULL, 0x0704b5a7ec796f2bULL, 0x07c03cbcac41049aULL}),
    fp2_raw({0x848a1f55921ea762ULL, 0xd33365f7be94ec72ULL, 0x80f3c0b75a181e84ULL, 0x05b54f5e64eea801ULL},
            {0xc13b4711cd2b8126ULL, 0x3685d2ea1bdec763ULL, 0x9f3a80b03b0b1c92ULL, 0x2c145edbe7fd8aeeULL}),
    fp2_raw({0x2ea2c810eab7692fULL, 0x425c459b55aa1bd3ULL, 0xe93a3661a4353ff4ULL, 0x0183c1e74f798649ULL},
            {0x24c6b8ee6e0c2c4bULL, 0xb080cb99678e2ac0ULL, 0xa27fb246c7729f7dULL, 0x12acf2ca76fd0675ULL}),
};
}  // namespace detail

/// The Frobenius map a^p: conjugate every Fp2 coefficient of w^k and multiply it by xi^(k (p-1)/6).
constexpr Fp12 frobenius(const Fp12& a) noexcept {
    const auto& g = detail::kFrobenius;
    return {{conj(a.c0.c0), conj(a.c0.c1) * g[2], conj(a.c0.c2) * g[4]},
            {conj(a.c1.c0) * g[1], conj(a.c1.c1) * g[3], conj(a.c1.c2) * g[5]}};
}

}  // namespace swarm::vm::bn254
