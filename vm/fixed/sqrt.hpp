#pragma once
/// sqrt(x) for Fixed<F>, correctly rounded: the bitwise integer square root of raw * 2^F (exact floor and
/// remainder in 128 bits) followed by one rounding to nearest. Error <= 0.5 ulp for every input; a tie is
/// impossible because (s + 1/2)^2 is never an integer.

#include <cstdint>

#include "vm/fixed/fixed.hpp"
#include "vm/fixed/wide.hpp"

namespace swarm::vm {

namespace detail {

/// round(sqrt(n)) as an integer: floor(sqrt(n)) plus one when n - floor^2 > floor (that is, sqrt(n) > floor
/// + 1/2, because n is an integer and floor^2 + floor + 1/4 is not).
constexpr wide::u128 round_isqrt(wide::u128 n) noexcept {
    const wide::SqrtRem sr = wide::isqrt(n);
    return sr.rem > sr.root ? sr.root + 1 : sr.root;
}

}  // namespace detail

/// sqrt(x) rounded to nearest: error <= 0.5 ulp. Returns FixedError::negative_sqrt when x < 0. Never
/// overflows (sqrt(max()) < max() for every F the type supports).
template <int F>
constexpr FixedResult<F> sqrt(Fixed<F> x) noexcept {
    if (x.is_negative()) return tl::unexpected(FixedError::negative_sqrt);
    // raw * 2^F < 2^(63+F) <= 2^123: exact, and sqrt(raw * 2^F) is the raw value of sqrt(x).
    const wide::u128 n = static_cast<wide::u128>(x.raw()) << F;
    return detail::from_sign_magnitude<F>(false, detail::round_isqrt(n));
}

}  // namespace swarm::vm
