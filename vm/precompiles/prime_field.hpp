#pragma once
/// Multi-limb integers and prime fields in Montgomery form, shared by the pairing curves of the precompiles
/// (bn254 for 0x06..0x08, BLS12-381 for 0x0a). A field is `Fp<P>` for a parameter struct P holding
/// `static constexpr Limbs<N> kModulus` (an odd prime whose top limb is below 2^62, so the reduction needs
/// no extra limb); the Montgomery constants are derived from it at compile time.
/// Internal to vm/precompiles (exposed for its tests). Values are plain structs; every function is pure,
/// constexpr where it can be, noexcept and thread-safe. Nothing here is constant-time: the precompiles
/// handle public data only.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace swarm::vm::field {

using u128 = unsigned __int128;

/// An unsigned integer of 64 N bits, limbs least significant first (raw field values and scalars).
template <size_t N>
using Limbs = std::array<uint64_t, N>;

/// a < b.
template <size_t N>
constexpr bool less(const Limbs<N>& a, const Limbs<N>& b) noexcept {
    for (size_t i = N; i-- > 0;)
        if (a[i] != b[i]) return a[i] < b[i];
    return false;
}

template <size_t N>
constexpr bool is_zero(const Limbs<N>& a) noexcept {
    uint64_t acc = 0;
    for (uint64_t w : a) acc |= w;
    return acc == 0;
}

/// Bit i of a (i < 64 N).
template <size_t N>
constexpr bool bit(const Limbs<N>& a, size_t i) noexcept {
    return (a[i / 64] >> (i % 64)) & 1;
}

namespace detail {
#if defined(__x86_64__)
// adc/sbb chains over the limbs; the portable 128-bit form compiles to far longer code. The limbs are
// expanded by a fold over I rather than a loop, and each intrinsic writes a scalar of its own, so the
// temporaries stay in registers (a local array whose elements' addresses go to the intrinsics is kept in
// memory, and the 16-byte reloads of its 8-byte stores then miss store forwarding).
[[gnu::always_inline]] inline unsigned char adc(unsigned char c, uint64_t a, uint64_t b, uint64_t& out) noexcept {
    unsigned long long r;
    c = _addcarry_u64(c, a, b, &r);
    out = r;
    return c;
}
[[gnu::always_inline]] inline unsigned char sbb(unsigned char c, uint64_t a, uint64_t b, uint64_t& out) noexcept {
    unsigned long long r;
    c = _subborrow_u64(c, a, b, &r);
    out = r;
    return c;
}
template <bool kSub, size_t N, size_t... I>
[[gnu::always_inline]] inline uint64_t add_sub_x86(Limbs<N>& out, const Limbs<N>& a, const Limbs<N>& b,
                                                   std::index_sequence<I...>) noexcept {
    Limbs<N> r;
    unsigned char c = 0;
    if constexpr (kSub) {
        ((c = sbb(c, a[I], b[I], r[I])), ...);
    } else {
        ((c = adc(c, a[I], b[I], r[I])), ...);
    }
    out = r;
    return c;
}
#endif
}  // namespace detail

namespace detail {
// The portable form (and the one constant evaluation uses): 128-bit sums and differences limb by limb.
template <bool kSub, size_t N>
constexpr uint64_t add_sub_portable(Limbs<N>& out, const Limbs<N>& a, const Limbs<N>& b) noexcept {
    uint64_t carry = 0;
    Limbs<N> r{};
    for (size_t i = 0; i < N; ++i) {
        const u128 v = kSub ? u128{a[i]} - b[i] - carry : u128{a[i]} + b[i] + carry;
        r[i] = static_cast<uint64_t>(v);
        carry = static_cast<uint64_t>(v >> 64) & 1;
    }
    out = r;
    return carry;
}
}  // namespace detail

/// out = a - b, returning the borrow out of the top limb. `out` may alias `a` or `b`.
template <size_t N>
constexpr uint64_t sub_borrow(Limbs<N>& out, const Limbs<N>& a, const Limbs<N>& b) noexcept {
#if defined(__x86_64__)
    if (!std::is_constant_evaluated()) return detail::add_sub_x86<true>(out, a, b, std::make_index_sequence<N>{});
#endif
    return detail::add_sub_portable<true>(out, a, b);
}

/// out = a + b, returning the carry out of the top limb. `out` may alias `a` or `b`.
template <size_t N>
constexpr uint64_t add_carry(Limbs<N>& out, const Limbs<N>& a, const Limbs<N>& b) noexcept {
#if defined(__x86_64__)
    if (!std::is_constant_evaluated()) return detail::add_sub_x86<false>(out, a, b, std::make_index_sequence<N>{});
#endif
    return detail::add_sub_portable<false>(out, a, b);
}

/// a / d for a small divisor d > 0; `remainder` receives a mod d.
template <size_t N>
constexpr Limbs<N> div_small(const Limbs<N>& a, uint64_t d, uint64_t& remainder) noexcept {
    Limbs<N> q{};
    u128 rem = 0;
    for (size_t i = N; i-- > 0;) {
        const u128 cur = (rem << 64) | a[i];
        q[i] = static_cast<uint64_t>(cur / d);
        rem = cur % d;
    }
    remainder = static_cast<uint64_t>(rem);
    return q;
}

/// The integer k (< 2^64) with N limbs.
template <size_t N>
constexpr Limbs<N> limbs_of(uint64_t k) noexcept {
    Limbs<N> r{};
    r[0] = k;
    return r;
}

/// a + k and a - k for a small k, wrapping modulo 2^(64 N).
template <size_t N>
constexpr Limbs<N> add_small(Limbs<N> a, uint64_t k) noexcept {
    add_carry(a, a, limbs_of<N>(k));
    return a;
}
template <size_t N>
constexpr Limbs<N> sub_small(Limbs<N> a, uint64_t k) noexcept {
    sub_borrow(a, a, limbs_of<N>(k));
    return a;
}

/// The integer written as 8 N big-endian bytes at `in`.
template <size_t N>
constexpr Limbs<N> load_be(const uint8_t* in) noexcept {
    Limbs<N> r{};
    for (size_t i = 0; i < N; ++i) {
        uint64_t w = 0;
        for (size_t j = 0; j < 8; ++j) w = (w << 8) | in[8 * (N - 1 - i) + j];
        r[i] = w;
    }
    return r;
}

/// Writes v as 8 N big-endian bytes at `out`.
template <size_t N>
constexpr void store_be(const Limbs<N>& v, uint8_t* out) noexcept {
    for (size_t i = 0; i < N; ++i) {
        const uint64_t w = v[N - 1 - i];
        for (size_t j = 0; j < 8; ++j) out[8 * i + j] = static_cast<uint8_t>(w >> (56 - 8 * j));
    }
}

/// The non-adjacent form of an integer, least significant digit first: digits in {-1, 0, 1}, no two
/// adjacent ones non-zero (about a third of them are), at most 64 N + 1 of them.
template <size_t N>
struct Naf {
    std::array<int8_t, 64 * N + 1> digits{};
    size_t size = 0;
};

template <size_t N>
constexpr Naf<N> to_naf(const Limbs<N>& k) noexcept {
    Naf<N> naf;
    std::array<uint64_t, N + 1> w{};
    for (size_t i = 0; i < N; ++i) w[i] = k[i];
    const auto nonzero = [&w] {
        uint64_t acc = 0;
        for (uint64_t x : w) acc |= x;
        return acc != 0;
    };
    while (nonzero()) {
        int8_t d = 0;
        if (w[0] & 1) {
            d = (w[0] & 2) ? -1 : 1;
            if (d == 1) {
                w[0] -= 1;
            } else {
                for (auto& limb : w)
                    if (++limb != 0) break;
            }
        }
        naf.digits[naf.size++] = d;
        for (size_t i = 0; i < N; ++i) w[i] = (w[i] >> 1) | (w[i + 1] << 63);
        w[N] >>= 1;
    }
    return naf;
}

// ---------------------------------------------------------------------------------------------------------
// Montgomery arithmetic

/// The constants of Montgomery arithmetic modulo p with R = 2^(64 N).
template <size_t N>
struct Montgomery {
    Limbs<N> modulus{};
    uint64_t inv = 0;  ///< -p^-1 mod 2^64
    Limbs<N> r{};      ///< R mod p: one in Montgomery form
    Limbs<N> r2{};     ///< R^2 mod p, to enter Montgomery form
};

/// 2a mod p for a < p.
template <size_t N>
constexpr Limbs<N> double_mod(const Limbs<N>& a, const Limbs<N>& p) noexcept {
    Limbs<N> s{};
    const uint64_t carry = add_carry(s, a, a);
    Limbs<N> d{};
    const uint64_t borrow = sub_borrow(d, s, p);
    return (carry != 0 || borrow == 0) ? d : s;
}

template <size_t N>
constexpr Montgomery<N> montgomery(const Limbs<N>& p) noexcept {
    Montgomery<N> m;
    m.modulus = p;
    // Newton's iteration for p^-1 mod 2^64 doubles the correct low bits each step (p is odd: 1 bit to start).
    uint64_t inv = 1;
    for (int i = 0; i < 6; ++i) inv *= 2 - p[0] * inv;
    m.inv = ~inv + 1;
    Limbs<N> x{};
    x[0] = 1;
    for (size_t i = 0; i < 64 * N; ++i) x = double_mod(x, p);
    m.r = x;
    for (size_t i = 0; i < 64 * N; ++i) x = double_mod(x, p);
    m.r2 = x;
    return m;
}

/// The Montgomery constants of the field with parameters P.
template <class P>
inline constexpr Montgomery<P::kModulus.size()> kMontgomery = montgomery(P::kModulus);

/// Montgomery product a * b * R^-1 mod p for a, b < p, fully reduced, p = P::kModulus. CIOS with the
/// interleaved reduction that needs no extra limb: valid because the top limb of p is below 2^62, so every
/// intermediate stays below 2p (the "no-carry" variant used by gnark and others). The modulus is a
/// compile-time constant, so its limbs are immediates.
template <class P, size_t N>
constexpr Limbs<N> mont_mul(const Limbs<N>& a, const Limbs<N>& b) noexcept {
    constexpr const Limbs<N>& p = P::kModulus;
    constexpr uint64_t pinv = kMontgomery<P>.inv;
    Limbs<N> t{};
    for (size_t i = 0; i < N; ++i) {
        u128 acc = u128{a[0]} * b[i] + t[0];
        uint64_t carry_a = static_cast<uint64_t>(acc >> 64);
        const uint64_t lo = static_cast<uint64_t>(acc);
        const uint64_t m = lo * pinv;
        u128 red = u128{m} * p[0] + lo;
        uint64_t carry_r = static_cast<uint64_t>(red >> 64);
        for (size_t j = 1; j < N; ++j) {
            acc = u128{a[j]} * b[i] + t[j] + carry_a;
            carry_a = static_cast<uint64_t>(acc >> 64);
            red = u128{m} * p[j] + static_cast<uint64_t>(acc) + carry_r;
            carry_r = static_cast<uint64_t>(red >> 64);
            t[j - 1] = static_cast<uint64_t>(red);
        }
        t[N - 1] = carry_a + carry_r;
    }
    Limbs<N> d{};
    if (sub_borrow(d, t, p) == 0) return d;
    return t;
}

// ---------------------------------------------------------------------------------------------------------
// Fp

/// An element of the prime field of P::kModulus in Montgomery form (value * R mod p), always fully reduced.
template <class P>
struct Fp {
    static constexpr size_t kLimbs = P::kModulus.size();
    using Raw = Limbs<kLimbs>;
    static constexpr const Montgomery<kLimbs>& kMont = kMontgomery<P>;
    static_assert(P::kModulus[0] & 1, "the modulus must be odd");
    static_assert(P::kModulus[kLimbs - 1] < (uint64_t{1} << 62), "the reduction needs two spare top bits");

    Raw m{};

    /// The element with the given raw value, which must be below p.
    static constexpr Fp from_raw(const Raw& raw) noexcept { return Fp{mont_mul<P>(raw, kMont.r2)}; }
    /// The element n (any n: it is below p).
    static constexpr Fp from_u64(uint64_t n) noexcept { return from_raw(limbs_of<kLimbs>(n)); }
    static constexpr Fp zero() noexcept { return Fp{}; }
    static constexpr Fp one() noexcept { return Fp{kMont.r}; }

    /// The raw value in [0, p).
    constexpr Raw raw() const noexcept { return mont_mul<P>(m, limbs_of<kLimbs>(1)); }
    constexpr bool is_zero() const noexcept { return field::is_zero(m); }
    friend constexpr bool operator==(const Fp& a, const Fp& b) noexcept = default;
};

/// Field operations on reduced inputs give reduced outputs.
template <class P>
[[gnu::always_inline]] constexpr Fp<P> operator+(const Fp<P>& a, const Fp<P>& b) noexcept {
    // Both below p < 2^(64 N - 2), so the sum has no carry out of the top limb.
    typename Fp<P>::Raw s{};
    add_carry(s, a.m, b.m);
    typename Fp<P>::Raw d{};
    if (sub_borrow(d, s, P::kModulus) == 0) return Fp<P>{d};
    return Fp<P>{s};
}

template <class P>
[[gnu::always_inline]] constexpr Fp<P> operator-(const Fp<P>& a, const Fp<P>& b) noexcept {
    typename Fp<P>::Raw d{};
    if (sub_borrow(d, a.m, b.m) != 0) add_carry(d, d, P::kModulus);
    return Fp<P>{d};
}

template <class P>
constexpr Fp<P> operator-(const Fp<P>& a) noexcept {
    return Fp<P>{} - a;
}
template <class P>
constexpr Fp<P> operator*(const Fp<P>& a, const Fp<P>& b) noexcept {
    return Fp<P>{mont_mul<P>(a.m, b.m)};
}
template <class P>
constexpr Fp<P> sqr(const Fp<P>& a) noexcept {
    return a * a;
}
template <class P>
constexpr Fp<P> dbl(const Fp<P>& a) noexcept {
    return a + a;
}

/// k a for a small constant k, by additions (k = 9: three doublings and one addition). Works in any field
/// with + and dbl.
template <unsigned k, class T>
constexpr T mul_small(const T& a) noexcept {
    static_assert(k >= 1);
    if constexpr (k == 1) {
        return a;
    } else if constexpr (k % 2 == 0) {
        return dbl(mul_small<k / 2>(a));
    } else {
        return mul_small<k - 1>(a) + a;
    }
}

/// a^e in any type with one() and * (square and multiply, most significant bit first).
template <class T, size_t M>
constexpr T pow(const T& a, const Limbs<M>& e) noexcept {
    T r = T::one();
    size_t top = 64 * M;
    while (top > 0 && !bit(e, top - 1)) --top;
    for (size_t i = top; i-- > 0;) {
        r = r * r;
        if (bit(e, i)) r = r * a;
    }
    return r;
}

/// a^-1 by Fermat (a^(p-2)); zero maps to zero.
template <class P>
constexpr Fp<P> inv(const Fp<P>& a) noexcept {
    return pow(a, sub_small(P::kModulus, 2));
}

/// Whether a is a square (zero included): Euler's criterion a^((p-1)/2) != -1.
template <class P>
constexpr bool is_square(const Fp<P>& a) noexcept {
    uint64_t rem = 0;
    const auto e = div_small(sub_small(P::kModulus, 1), 2, rem);
    return pow(a, e) != -Fp<P>::one();
}

/// A square root of a, or nullopt when a is not a square. p = 3 mod 4, so a^((p+1)/4) is a root whenever one
/// exists; which of the two roots is returned is unspecified.
template <class P>
constexpr std::optional<Fp<P>> sqrt(const Fp<P>& a) noexcept {
    static_assert((P::kModulus[0] & 3) == 3, "the square root needs p = 3 mod 4");
    uint64_t rem = 0;
    const Fp<P> s = pow(a, div_small(add_small(P::kModulus, 1), 4, rem));
    if (sqr(s) != a) return std::nullopt;
    return s;
}

/// Whether a is the larger of a and -a as integers in [0, p), i.e. a > (p - 1) / 2 (the "sign" of the
/// ZCash point encoding).
template <class P>
constexpr bool is_lexicographically_largest(const Fp<P>& a) noexcept {
    uint64_t rem = 0;
    const auto half = div_small(P::kModulus, 2, rem);  // (p - 1) / 2, p odd
    return less(half, a.raw());
}

}  // namespace swarm::vm::field
