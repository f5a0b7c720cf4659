#pragma once
/// swarm::vm::Fixed<F>: deterministic binary fixed point for the maths a native contract does on chain
/// (DESIGN.md, "Numerics of the contract"). A value is an int64 `raw` standing for raw / 2^F. Every operation
/// is integer-only (products and quotients through __int128), rounds once per result, is constexpr and
/// noexcept, and has no undefined behaviour for any input, so every node gets the same bits at every
/// optimisation level.
///
/// Rounding: every result is rounded to the nearest representable value, ties away from zero, so
/// op(-a, b) == -op(a, b) for mul and div. The error of add, sub, mul, div and mul_div is therefore at most
/// 0.5 ulp (1 ulp = 2^-F), and add/sub are exact.
///
/// Overflow: a result outside [min(), max()] is never wrapped or saturated; the function returns
/// FixedError::overflow and the native-contract SDK turns it into a revert (see checked.hpp for a sticky form
/// that lets a whole formula be checked once).
///
/// The contract's type is Fixed48 (Q16.48): range [-32768, 32768), resolution 2^-48 (about 3.6e-15). F is a
/// template parameter (32..60) so a formula can trade range for resolution.

#include <compare>
#include <cstdint>
#include <limits>
#include <string_view>

#include "vm/base/result.hpp"
#include "vm/fixed/wide.hpp"

namespace swarm::vm {

/// Why a fixed-point operation has no result.
enum class [[nodiscard]] FixedError : uint8_t {
    overflow,          ///< the exact result lies outside [min(), max()] (also: a conversion whose value does not fit)
    division_by_zero,  ///< a divisor was zero
    negative_sqrt,     ///< sqrt of a negative value
};

/// A short English description, suitable as an Error(string) revert reason.
constexpr std::string_view to_string(FixedError e) noexcept {
    switch (e) {
        case FixedError::overflow:
            return "fixed-point overflow";
        case FixedError::division_by_zero:
            return "fixed-point division by zero";
        case FixedError::negative_sqrt:
            return "fixed-point sqrt of a negative value";
    }
    return "fixed-point error";
}

/// A signed binary fixed-point number with F fractional bits in an int64. Trivially copyable; a value type
/// with no invariants beyond its raw integer, so it is safe to share between threads.
template <int F>
class Fixed {
    static_assert(F >= 32 && F <= 60, "Fixed<F> supports 32..60 fractional bits");

public:
    /// Number of fractional bits.
    static constexpr int kFracBits = F;
    /// The raw value of 1.
    static constexpr int64_t kOneRaw = int64_t{1} << F;

    /// Zero.
    constexpr Fixed() noexcept = default;

    /// The value raw / 2^F. Never fails.
    static constexpr Fixed from_raw(int64_t raw) noexcept {
        Fixed f;
        f.raw_ = raw;
        return f;
    }
    /// The underlying integer (the value times 2^F).
    constexpr int64_t raw() const noexcept { return raw_; }

    /// 0.
    static constexpr Fixed zero() noexcept { return {}; }
    /// 1 (exactly representable for every F).
    static constexpr Fixed one() noexcept { return from_raw(kOneRaw); }
    /// The largest value, 2^(63-F) - 2^-F.
    static constexpr Fixed max() noexcept { return from_raw(std::numeric_limits<int64_t>::max()); }
    /// The most negative value, -2^(63-F).
    static constexpr Fixed min() noexcept { return from_raw(std::numeric_limits<int64_t>::min()); }
    /// One unit in the last place, 2^-F.
    static constexpr Fixed ulp() noexcept { return from_raw(1); }

    /// True when the value is below zero.
    constexpr bool is_negative() const noexcept { return raw_ < 0; }
    /// True when the value is zero.
    constexpr bool is_zero() const noexcept { return raw_ == 0; }

    /// The integer part rounded toward minus infinity. Never fails.
    constexpr int64_t floor_to_int() const noexcept { return raw_ >> F; }
    /// The nearest integer, ties away from zero. Never fails.
    constexpr int64_t round_to_int() const noexcept {
        const uint64_t m = raw_ < 0 ? uint64_t{0} - static_cast<uint64_t>(raw_) : static_cast<uint64_t>(raw_);
        const uint64_t q = (m >> F) + ((m >> (F - 1)) & 1);
        return raw_ < 0 ? -static_cast<int64_t>(q) : static_cast<int64_t>(q);
    }

    /// Comparisons are those of the raw integers: exact, total and free of rounding.
    friend constexpr bool operator==(Fixed, Fixed) noexcept = default;
    friend constexpr std::strong_ordering operator<=>(Fixed, Fixed) noexcept = default;

private:
    int64_t raw_ = 0;
};

/// The contract's main type: Q16.48.
using Fixed48 = Fixed<48>;
/// More resolution, less range: Q8.56, range [-128, 128).
using Fixed56 = Fixed<56>;

/// The result of a fixed-point operation that can fail.
template <int F>
using FixedResult = Result<Fixed<F>, FixedError>;

namespace detail {

using wide::i128;
using wide::u128;

/// The fixed-point value with sign `negative` and raw magnitude `mag`, or overflow when it does not fit in
/// an int64 (a magnitude of 2^63 fits only when negative).
template <int F>
constexpr FixedResult<F> from_sign_magnitude(bool negative, u128 mag) noexcept {
    constexpr u128 kMaxPos = static_cast<u128>(std::numeric_limits<int64_t>::max());
    if (mag <= kMaxPos) {
        const int64_t v = static_cast<int64_t>(mag);
        return Fixed<F>::from_raw(negative ? -v : v);
    }
    if (negative && mag == kMaxPos + 1) return Fixed<F>::min();
    return tl::unexpected(FixedError::overflow);
}

/// |v| / 2^s rounded to nearest, ties away from zero (0 < s < 128), as a magnitude.
constexpr u128 round_shr_mag(u128 mag, unsigned s) noexcept {
    // mag < 2^128 - 2^(s-1) in every caller (a product or sum of int64 values), so the addition cannot wrap.
    return (mag + (u128{1} << (s - 1))) >> s;
}

/// |n / d| rounded to nearest, ties away from zero; d != 0.
constexpr u128 round_div_mag(u128 n, u128 d) noexcept {
    u128 q = n / d;
    const u128 r = n % d;
    if (r >= d - r) ++q;  // 2r >= d without overflow
    return q;
}

/// v / 2^s as Fixed<F>, rounded once.
template <int F>
constexpr FixedResult<F> from_wide_shifted(i128 v, unsigned s) noexcept {
    return from_sign_magnitude<F>(v < 0, round_shr_mag(wide::uabs(v), s));
}

/// n / d as Fixed<F> (n and d already scaled so that the quotient has scale 2^F), rounded once.
template <int F>
constexpr FixedResult<F> from_wide_quotient(i128 n, i128 d) noexcept {
    if (d == 0) return tl::unexpected(FixedError::division_by_zero);
    return from_sign_magnitude<F>((n < 0) != (d < 0), round_div_mag(wide::uabs(n), wide::uabs(d)));
}

}  // namespace detail

/// a + b, exact. Returns overflow when the sum is out of range.
template <int F>
constexpr FixedResult<F> add(Fixed<F> a, Fixed<F> b) noexcept {
    int64_t r = 0;
    if (__builtin_add_overflow(a.raw(), b.raw(), &r)) return tl::unexpected(FixedError::overflow);
    return Fixed<F>::from_raw(r);
}

/// a - b, exact. Returns overflow when the difference is out of range.
template <int F>
constexpr FixedResult<F> sub(Fixed<F> a, Fixed<F> b) noexcept {
    int64_t r = 0;
    if (__builtin_sub_overflow(a.raw(), b.raw(), &r)) return tl::unexpected(FixedError::overflow);
    return Fixed<F>::from_raw(r);
}

/// -a, exact. Returns overflow for min().
template <int F>
constexpr FixedResult<F> neg(Fixed<F> a) noexcept {
    return sub(Fixed<F>{}, a);
}

/// |a|, exact. Returns overflow for min().
template <int F>
constexpr FixedResult<F> abs(Fixed<F> a) noexcept {
    return a.is_negative() ? neg(a) : FixedResult<F>{a};
}

/// a * b rounded to nearest (ties away from zero): error <= 0.5 ulp. Returns overflow when the rounded
/// product is out of range.
template <int F>
constexpr FixedResult<F> mul(Fixed<F> a, Fixed<F> b) noexcept {
    return detail::from_wide_shifted<F>(detail::i128{a.raw()} * b.raw(), F);
}

/// a / b rounded to nearest (ties away from zero): error <= 0.5 ulp. Returns division_by_zero when b is 0,
/// overflow when the rounded quotient is out of range.
template <int F>
constexpr FixedResult<F> div(Fixed<F> a, Fixed<F> b) noexcept {
    // |a.raw| * 2^F <= 2^(63+F) <= 2^123: exact in __int128.
    return detail::from_wide_quotient<F>(detail::i128{a.raw()} * (detail::i128{1} << F), b.raw());
}

/// a * b / c with a single rounding (the 126-bit product is divided exactly): error <= 0.5 ulp. Returns
/// division_by_zero when c is 0, overflow when the rounded result is out of range.
template <int F>
constexpr FixedResult<F> mul_div(Fixed<F> a, Fixed<F> b, Fixed<F> c) noexcept {
    return detail::from_wide_quotient<F>(detail::i128{a.raw()} * b.raw(), c.raw());
}

/// The integer n. Returns overflow when |n| is too large for Fixed<F> (n outside [-2^(63-F), 2^(63-F))).
template <int F>
constexpr FixedResult<F> from_int(int64_t n) noexcept {
    constexpr int64_t kLimit = int64_t{1} << (63 - F);
    if (n < -kLimit || n >= kLimit) return tl::unexpected(FixedError::overflow);
    return Fixed<F>::from_raw(static_cast<int64_t>(static_cast<uint64_t>(n) << F));
}

/// num / den rounded to nearest (ties away from zero). Returns division_by_zero when den is 0, overflow when
/// the quotient is out of range.
template <int F>
constexpr FixedResult<F> from_ratio(int64_t num, int64_t den) noexcept {
    return detail::from_wide_quotient<F>(detail::i128{num} * (detail::i128{1} << F), den);
}

/// A length in integer micrometres as a value in metres (um / 10^6, rounded once). Returns overflow when out
/// of range. Positions are kept in micrometres so that squared distances are exact integers (DESIGN.md).
template <int F>
constexpr FixedResult<F> from_micrometres(int64_t um) noexcept {
    return from_ratio<F>(um, 1'000'000);
}

/// The smaller of a and b.
template <int F>
constexpr Fixed<F> min(Fixed<F> a, Fixed<F> b) noexcept {
    return b < a ? b : a;
}

/// The larger of a and b.
template <int F>
constexpr Fixed<F> max(Fixed<F> a, Fixed<F> b) noexcept {
    return a < b ? b : a;
}

}  // namespace swarm::vm
