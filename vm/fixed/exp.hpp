#pragma once
/// exp(x) for Fixed<F>: correctly rounded except within 2^-41 ulp of a rounding tie (error <= 0.51 ulp).
///
/// Method: range reduction by multiples of ln 2, x = k ln 2 + r with 0 <= r < ln 2, so exp(x) = 2^k exp(r);
/// exp(r) by its Taylor series to degree 27 (the first omitted term is below 2^-113) in Q2.126 with 256-bit
/// products; then one rounding of 2^k exp(r) to the output's 2^-F grid. The internal relative error is below
/// 2^-104 (ln 2 to 2^-111 times |k| <= 64 in the reduction; the omitted series terms below 2^-113; 28 truncated
/// products below 2^-121). The result is below 2^(63-F), so that is under 2^-41 ulp before the final rounding:
///   error bound: 0.5 ulp + 2^-41 ulp, documented as <= 0.51 ulp (tests/vm/fixed verify it on > 10^6 points).
/// The output is the correctly rounded value except within 2^-41 ulp of a rounding tie.
///
/// Domain: every x. Below the cut-off -(F + 2) ln 2 the exact result is under a quarter ulp and the function
/// returns 0 (the RBF kernel exp(-d^2 / 2l^2) of far-away points underflows to 0, never to an error). Above
/// about (63 - F) ln 2 the result does not fit and the function returns FixedError::overflow.

#include <array>
#include <cstdint>
#include <limits>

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

}  // namespace swarm::vm
