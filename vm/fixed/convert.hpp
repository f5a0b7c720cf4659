#pragma once
/// Conversions between Fixed<F> and the ABI's 256-bit integers (swarm::uint256; an int256 is its two's
/// complement). A contract receives int256/uint256 arguments and returns them, so every conversion checks
/// its range and rounds at most once (to nearest, ties away from zero).
///
/// Three readings of an ABI integer are offered because contracts use all three:
///   - as an integer:           from_int256(7) == 7.0, to_int256(2.5) == 3
///   - as a scaled decimal:     from_scaled_int256(1'500'000, 10^6) == 1.5 (micrometres, wei-like amounts)
///   - as the raw bit pattern:  from_raw_int256(x.raw()) == x (exact storage of a Fixed in a storage slot)

#include <cstdint>

#include "vm/base/uint256.hpp"
#include "vm/fixed/fixed.hpp"
#include "vm/fixed/wide.hpp"

namespace swarm::vm {

namespace detail {

/// A 128-bit magnitude as a uint256.
constexpr uint256 to_u256(wide::u128 m) noexcept {
    return uint256{static_cast<uint64_t>(m), static_cast<uint64_t>(m >> 64), 0, 0};
}

/// The two's complement int256 of a signed 128-bit value.
constexpr uint256 to_i256(wide::i128 v) noexcept {
    const uint256 m = to_u256(wide::uabs(v));
    return v < 0 ? -m : m;
}

/// The fixed-point value with sign `negative` and raw magnitude `mag`; overflow when it does not fit in int64.
template <int F>
constexpr FixedResult<F> from_u256_magnitude(bool negative, const uint256& mag) noexcept {
    if (!mag.fits64()) return tl::unexpected(FixedError::overflow);
    return from_sign_magnitude<F>(negative, wide::u128{mag.w[0]});
}

/// True when v << s keeps every bit of v.
constexpr bool shl_fits(const uint256& v, unsigned s) noexcept { return clz(v) >= s; }

}  // namespace detail

/// The int256 integer v (two's complement) as a fixed-point value. Returns overflow when v is outside
/// [-2^(63-F), 2^(63-F)).
template <int F>
constexpr FixedResult<F> from_int256(const uint256& v) noexcept {
    const bool negative = is_negative(v);
    const uint256 mag = negative ? -v : v;
    if (!detail::shl_fits(mag, F)) return tl::unexpected(FixedError::overflow);
    return detail::from_u256_magnitude<F>(negative, mag << F);
}

/// The uint256 integer v as a fixed-point value. Returns overflow when v >= 2^(63-F).
template <int F>
constexpr FixedResult<F> from_uint256(const uint256& v) noexcept {
    if (!detail::shl_fits(v, F)) return tl::unexpected(FixedError::overflow);
    return detail::from_u256_magnitude<F>(false, v << F);
}

/// x rounded to the nearest integer (ties away from zero) as an int256. Never fails.
template <int F>
constexpr uint256 to_int256(Fixed<F> x) noexcept {
    return detail::to_i256(x.round_to_int());
}

/// x rounded to the nearest integer (ties away from zero) as a uint256. Returns overflow when the rounded
/// value is negative.
template <int F>
constexpr Result<uint256, FixedError> to_uint256(Fixed<F> x) noexcept {
    const int64_t n = x.round_to_int();
    if (n < 0) return tl::unexpected(FixedError::overflow);
    return uint256{static_cast<uint64_t>(n)};
}

/// v / scale as a fixed-point value, rounded once, where v is an int256 (two's complement): e.g. a length in
/// micrometres with scale 10^6 gives metres. Returns division_by_zero when scale is 0, overflow when the
/// quotient is out of range.
template <int F>
constexpr FixedResult<F> from_scaled_int256(const uint256& v, uint64_t scale) noexcept {
    if (scale == 0) return tl::unexpected(FixedError::division_by_zero);
    const bool negative = is_negative(v);
    const uint256 mag = negative ? -v : v;
    // A magnitude that cannot be shifted by F bits gives a quotient >= 2^(256-F-64) > 2^63.
    if (!detail::shl_fits(mag, F)) return tl::unexpected(FixedError::overflow);
    const DivResult qr = udivrem(mag << F, uint256{scale});
    uint256 q = qr.quot;
    if (qr.rem >= uint256{scale} - qr.rem) q += 1;  // 2 * rem >= scale, ties away from zero
    return detail::from_u256_magnitude<F>(negative, q);
}

/// x * scale rounded once to an integer (ties away from zero), as an int256: e.g. scale 10^18 turns a token
/// amount into its smallest units. Never fails (|x * scale| < 2^127).
template <int F>
constexpr uint256 to_scaled_int256(Fixed<F> x, uint64_t scale) noexcept {
    const wide::u128 m = wide::uabs(x.raw()) * wide::u128{scale};  // < 2^63 * 2^64
    const wide::u128 q = detail::round_shr_mag(m, F);
    const uint256 r = detail::to_u256(q);
    return x.is_negative() ? -r : r;
}

/// The raw integer of x as an int256 word: the exact, lossless form for storage slots and ABI values.
template <int F>
constexpr uint256 to_raw_int256(Fixed<F> x) noexcept {
    return detail::to_i256(x.raw());
}

/// The fixed-point value whose raw integer is the int256 v. Returns overflow when v does not fit in int64.
template <int F>
constexpr FixedResult<F> from_raw_int256(const uint256& v) noexcept {
    const bool negative = is_negative(v);
    const uint256 mag = negative ? -v : v;
    return detail::from_u256_magnitude<F>(negative, mag);
}

}  // namespace swarm::vm
