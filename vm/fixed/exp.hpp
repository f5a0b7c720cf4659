#pragma once
/// exp(x) for Fixed<F>: correctly rounded except within 2^-41 ulp of a rounding tie (error <= 0.51 ulp).
///
/// Reference method (exp_series): range reduction by multiples of ln 2, x = k ln 2 + r with 0 <= r < ln 2, so
/// exp(x) = 2^k exp(r); exp(r) by its Taylor series to degree 27 (the first omitted term is below 2^-113) in
/// Q2.126 with 256-bit products; then one rounding of 2^k exp(r) to the output's 2^-F grid. The internal relative
/// error is below 2^-104 (ln 2 to 2^-111 times |k| <= 64 in the reduction; the omitted series terms below 2^-113;
/// 28 truncated products below 2^-121). The result is below 2^(63-F), so that is under 2^-41 ulp before the final
/// rounding:
///   error bound: 0.5 ulp + 2^-41 ulp, documented as <= 0.51 ulp (tests/vm/fixed verify it on > 10^6 points).
/// The output is the correctly rounded value except within 2^-41 ulp of a rounding tie.
///
/// Fast path for x <= 0 (exp_table_raw; the contract's RBF kernel is its main user): x = (64 n + j) ln2/64 + r with
/// 0 <= r < ln2/64, exp(x) = 2^n 2^(j/64) exp(r), a 64-entry table of 2^(j/64) in Q1.63 (computed at compile
/// time by the reference series) and exp(r) to degree 7 in Q.64 with 64-bit products. Its value m of
/// 2^(j/64) exp(r) in Q.63 is within 4 units of the exact one (the bound is derived at exp_table_value). When m is
/// more than 16 units away from a rounding tie of the output grid, m and the exact value round to the same
/// output, and the reference, whose own error there is below 2^-41 of those units, rounds to it too; otherwise
/// exp falls back to the reference. So exp returns the reference's bits for every input, only faster
/// (tests/vm/fixed compare the two on > 10^6 points, near-tie fall-backs included).
///
/// Domain: every x. Below the cut-off -(F + 2) ln 2 the exact result is under a quarter ulp and the function
/// returns 0 (the RBF kernel exp(-d^2 / 2l^2) of far-away points underflows to 0, never to an error). Above
/// about (63 - F) ln 2 the result does not fit and the function returns FixedError::overflow.

#include <array>
#include <cstdint>
#include <limits>
#include <optional>

#include "vm/fixed/fixed.hpp"
#include "vm/fixed/wide.hpp"

namespace swarm::vm {

namespace detail::exp_impl {

using wide::i128;
using wide::u128;

/// ln 2 * 2^127, rounded to nearest (0x58b90bfbe8e7bcd5e4f1d9cc01f97b58).
inline constexpr u128 kLn2Q127 = (u128{0x58b90bfbe8e7bcd5ull} << 64) | u128{0xe4f1d9cc01f97b58ull};

/// Internal scale of the reduced argument.
inline constexpr unsigned kReduceBits = 110;
/// ln 2 in Q.110, rounded.
inline constexpr i128 kLn2Q110 = static_cast<i128>((kLn2Q127 + (u128{1} << 16)) >> 17);

/// Scale of the series evaluation: values in [0, 4) as Q2.126.
inline constexpr unsigned kSeriesBits = 126;
inline constexpr int kDegree = 27;

/// 1/n! in Q2.126 for n = 0..kDegree, each from the previous by one rounded division.
constexpr std::array<u128, kDegree + 1> make_inverse_factorials() noexcept {
    std::array<u128, kDegree + 1> c{};
    c[0] = u128{1} << kSeriesBits;
    for (int n = 1; n <= kDegree; ++n) c[n] = (c[n - 1] + static_cast<u128>(n / 2)) / static_cast<u128>(n);
    return c;
}
inline constexpr std::array<u128, kDegree + 1> kInvFactorial = make_inverse_factorials();

/// exp(r) for 0 <= r < ln 2 given as Q2.126, as Q2.126 in [2^126, 2^127).
constexpr u128 exp_reduced(u128 r) noexcept {
    u128 p = kInvFactorial[kDegree];
    for (int n = kDegree - 1; n >= 0; --n) p = wide::mul_shr(p, r, kSeriesBits) + kInvFactorial[n];
    return p;
}

/// floor(n ln 2 * 2^F) for 0 <= n <= 64, possibly one less (the constant's rounding), as a wide integer.
template <int F>
constexpr i128 ln2_multiple_raw(int n) noexcept {
    return (kLn2Q110 * n) >> (kReduceBits - F);
}

/// Smallest raw x for which exp(x) certainly exceeds max(): above (63 - F) ln 2, with one raw unit of
/// margin for ln2_multiple_raw's rounding (the exact overflow check after rounding covers the rest).
template <int F>
constexpr int64_t overflow_raw() noexcept {
    return static_cast<int64_t>(ln2_multiple_raw<F>(63 - F) + 2);
}

/// Raw x below which exp(x) < 2^-(F+2), a quarter ulp, so it rounds to 0; int64 min when every
/// representable x is above the cut-off (F close to 63, where the range is too small to reach it).
template <int F>
constexpr int64_t underflow_raw() noexcept {
    const i128 cut = -(ln2_multiple_raw<F>(F + 2) + 1);
    return cut < std::numeric_limits<int64_t>::min() ? std::numeric_limits<int64_t>::min() : static_cast<int64_t>(cut);
}

/// --- Table-driven fast path (x <= 0). ---

/// ln2/64 in Q.96, rounded (error below 2^-97).
inline constexpr i128 kLn2Over64Q96 = static_cast<i128>((kLn2Q127 + (u128{1} << 36)) >> 37);
/// 2^62 / ln 2 (64/ln2 in Q.56), truncated: only the first estimate of the reduction uses it.
inline constexpr uint64_t kInvLn2Over64Q56 = static_cast<uint64_t>((u128{1} << 126) / (kLn2Q127 >> 63));

/// 2^(j/64) for j = 0..63 in Q1.63, rounded from the reference series (relative error below 2^-104 before the
/// rounding, so each entry is within 2^-64 + 2^-103 of the exact value).
constexpr std::array<uint64_t, 64> make_pow2_table() noexcept {
    std::array<uint64_t, 64> t{};
    for (unsigned j = 0; j < 64; ++j) {
        // j ln2/64 as Q2.126: ln 2 in Q.120 (error 2^-121) times j, then scaled up by 2^6 / 64 = 1.
        const u128 r = (kLn2Q127 >> 7) * j;
        const u128 e = exp_reduced(r);  // in [2^126, 2^127)
        t[j] = static_cast<uint64_t>((e + (u128{1} << 62)) >> 63);
    }
    return t;
}
inline constexpr std::array<uint64_t, 64> kPow2Q63 = make_pow2_table();

/// 1/n! in Q.64 for n = 2..7, rounded (index n; 0 and 1 unused).
constexpr std::array<uint64_t, 8> make_inverse_factorials_q64() noexcept {
    std::array<uint64_t, 8> c{};
    u128 f = 1;
    for (unsigned n = 2; n < 8; ++n) {
        f *= n;
        c[n] = static_cast<uint64_t>(((u128{1} << 64) + f / 2) / f);
    }
    return c;
}
inline constexpr std::array<uint64_t, 8> kInvFactorialQ64 = make_inverse_factorials_q64();

constexpr uint64_t mulhi(uint64_t a, uint64_t b) noexcept {
    return static_cast<uint64_t>((u128{a} * b) >> 64);
}

/// Units of 2^-63 by which m may differ from the exact 2^(j/64) exp(r) (bound below 4), and the distance from a
/// tie under which the fast path defers to the reference.
inline constexpr uint64_t kTableErrorUnits = 4;
inline constexpr uint64_t kTieMarginUnits = 16;
static_assert(kTieMarginUnits >= 4 * kTableErrorUnits, "the margin must dwarf the table's error");

/// m ~ 2^(j/64) exp(r) in Q.63 and the shift s with exp(x) 2^F = m_exact / 2^s, for underflow_raw<F>() <= raw
/// x <= 0; nullopt when fewer than 8 bits of m would be discarded (F > 55 near x = 0, where the tie margin would
/// cover every output).
///
/// Error of m (value units; r < ln2/64 < 0.01084, |k| < 2^12):
///  - reduction: X = x 2^(96-F) is exact; the constant's error 2^-97 times |k| is below 2^-85; r64 truncates
///    r to Q.64 (below 2^-64), so |r64 - r| < 1.001 * 2^-64;
///  - the series to degree 7 omits less than r^8/8! / (1 - r) < 2^-67;
///  - Horner for q = 1/2 + r/6 + ... + r^5/7!: six coefficients rounded (2^-65 each) and five truncated products
///    (2^-64 each), damped by r at each step: |dq| < 1.6 * 2^-64; t1 = q r64 adds q |dr| + 2^-64 (< 1.55 * 2^-64
///    in all), t2 = t1 r64 one more truncation (< 1.03 * 2^-64), so em1 = r64 + t2 = exp(r) - 1 within
///    1.001 + 1.03 + 0.125 < 2.2 (* 2^-64);
///  - m = T + T em1 / 2^64 in Q.63: the entry's error 2^-64 * (1 + em1), T (< 2) times em1's 2.2 * 2^-64 and
///    one truncation 2^-63 give below 7.5 * 2^-64 = 3.75 units of 2^-63 (tests/vm/fixed measure it against
///    __float128).
struct TableValue {
    u128 m = 0;
    int s = 0;
};

template <int F>
constexpr std::optional<TableValue> exp_table_value(int64_t xr) noexcept {
    // k = floor(x / (ln2/64)): a first estimate from the reciprocal (off by at most one), then exact correction
    // so that 0 <= r < ln2/64 with r = X - k ln2/64 in Q.96.
    const i128 big_x = i128{xr} * (i128{1} << (96 - F));
    i128 k = (i128{xr} * static_cast<i128>(kInvLn2Over64Q56)) >> (56 + F);  // arithmetic shift: floor
    i128 r = big_x - k * kLn2Over64Q96;
    while (r < 0) {
        --k;
        r += kLn2Over64Q96;
    }
    while (r >= kLn2Over64Q96) {
        ++k;
        r -= kLn2Over64Q96;
    }
    const int n = static_cast<int>(k >> 6);  // floor(k / 64) <= 0
    const unsigned j = static_cast<unsigned>(k & 63);
    const int s = 63 - F - n;  // output raw = m / 2^s; at most 66 (n >= -(F + 3) above the cut-off)
    if (s < 8) return std::nullopt;

    const uint64_t r64 = static_cast<uint64_t>(r >> 32);
    uint64_t q = kInvFactorialQ64[7];
    for (unsigned i = 6; i >= 2; --i) q = kInvFactorialQ64[i] + mulhi(q, r64);
    const uint64_t em1 = r64 + mulhi(mulhi(q, r64), r64);
    const uint64_t t = kPow2Q63[j];
    return TableValue{u128{t} + mulhi(t, em1), s};
}

/// exp(x) 2^F rounded, by the table, for underflow_raw<F>() <= raw x <= 0; nullopt when m is within the tie
/// margin of a rounding tie (or exp_table_value declines).
template <int F>
constexpr std::optional<u128> exp_table_raw(int64_t xr) noexcept {
    const std::optional<TableValue> v = exp_table_value<F>(xr);
    if (!v) return std::nullopt;
    const u128 half = u128{1} << (v->s - 1);
    const u128 low = v->m & ((u128{1} << v->s) - 1);
    if (low + kTieMarginUnits >= half && low <= half + kTieMarginUnits) return std::nullopt;
    return detail::round_shr_mag(v->m, static_cast<unsigned>(v->s));
}

/// exp(x) by the reference series, for underflow_raw<F>() <= raw x < overflow_raw<F>().
template <int F>
constexpr FixedResult<F> exp_series(Fixed<F> x) noexcept {
    // Here -(F + 3) ln 2 < x < (64 - F) ln 2, so |x| < 2^6 and x in Q.110 (below 2^116) is exact; the
    // reduction gives -(F + 3) <= k <= 63 - F.
    const i128 big_x = i128{x.raw()} * (i128{1} << (kReduceBits - F));
    i128 k = big_x / kLn2Q110;  // truncates toward zero
    i128 r = big_x - k * kLn2Q110;
    if (r < 0) {  // floor for negative x
        --k;
        r += kLn2Q110;
    }
    const u128 e = exp_reduced(static_cast<u128>(r) << (kSeriesBits - kReduceBits));

    // Result raw = e * 2^(k + F - 126): one right shift by s = 126 - F - k, in [63, 129], rounded to nearest.
    const int s = static_cast<int>(kSeriesBits) - F - static_cast<int>(k);
    if (s >= 128) return Fixed<F>::zero();  // e < 2^127, so the rounding bit is 0 too
    const u128 out = detail::round_shr_mag(e, static_cast<unsigned>(s));
    return detail::from_sign_magnitude<F>(false, out);
}

/// exp(x) for x in the same range: by the table where it decides (x <= 0, away from ties), else by the series.
template <int F>
constexpr FixedResult<F> exp_in_range(Fixed<F> x) noexcept {
    if (x.raw() <= 0) {
        if (const std::optional<u128> out = exp_table_raw<F>(x.raw()))
            return detail::from_sign_magnitude<F>(false, *out);
    }
    return exp_series<F>(x);
}

}  // namespace detail::exp_impl

/// exp(x) rounded to nearest: error <= 0.51 ulp (see the file comment). Returns 0 when x is below the cut-off
/// -(F + 2) ln 2, FixedError::overflow when exp(x) exceeds max(). Never fails otherwise.
template <int F>
constexpr FixedResult<F> exp(Fixed<F> x) noexcept {
    using namespace detail::exp_impl;
    // Any x above (63 - F) ln 2 gives exp(x) > 2^(63 - F) > max(); anything below -(F + 2) ln 2 rounds to 0.
    constexpr int64_t kOverflowRaw = overflow_raw<F>();
    constexpr int64_t kUnderflowRaw = underflow_raw<F>();
    if (x.raw() >= kOverflowRaw) return tl::unexpected(FixedError::overflow);
    if (x.raw() < kUnderflowRaw) return Fixed<F>::zero();

    return exp_in_range<F>(x);
}

}  // namespace swarm::vm
