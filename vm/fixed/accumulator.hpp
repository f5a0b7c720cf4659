#pragma once
/// FixedAccumulator<F>: a sum of exact products in __int128 with one rounding at the end, for dot products,
/// Cholesky updates and GP variances (DESIGN.md: "products and sums through __int128, one rounding per
/// result"). A product of two Fixed<F> is kept at scale 2^(2F) without rounding, so
///   sum_i a_i * b_i,  (c - sum_i a_i * b_i) / d  and  sqrt(c - sum_i a_i^2)
/// are each rounded exactly once (error <= 0.5 ulp) however many terms they have.
///
/// Range of the running sum: |sum| < 2^(127 - 2F) (2^31 for Fixed48, 2^15 for Fixed56). Leaving it sets a
/// sticky overflow flag; every result read afterwards is FixedError::overflow. Never wraps silently.

#include <cassert>
#include <cstdint>
#include <span>

#include "vm/fixed/fixed.hpp"
#include "vm/fixed/sqrt.hpp"
#include "vm/fixed/wide.hpp"

namespace swarm::vm {

/// A wide accumulator of products and values. A plain value type: not shared between threads while it is
/// being updated; copies are independent.
template <int F>
class FixedAccumulator {
public:
    constexpr FixedAccumulator() noexcept = default;

    /// Adds a * b exactly. Returns *this.
    constexpr FixedAccumulator& add_product(Fixed<F> a, Fixed<F> b) noexcept {
        return accumulate(wide::i128{a.raw()} * b.raw(), false);
    }
    /// Subtracts a * b exactly. Returns *this.
    constexpr FixedAccumulator& sub_product(Fixed<F> a, Fixed<F> b) noexcept {
        return accumulate(wide::i128{a.raw()} * b.raw(), true);
    }
    /// Adds a exactly. Returns *this.
    constexpr FixedAccumulator& add(Fixed<F> a) noexcept { return accumulate(scaled(a), false); }
    /// Subtracts a exactly. Returns *this.
    constexpr FixedAccumulator& sub(Fixed<F> a) noexcept { return accumulate(scaled(a), true); }

    /// True once any update left the accumulator's range.
    constexpr bool overflowed() const noexcept { return overflow_; }

    /// The sum rounded to Fixed<F>. Returns overflow after an overflowed update or when the sum is out of
    /// Fixed<F>'s range.
    constexpr FixedResult<F> value() const noexcept {
        if (overflow_) return tl::unexpected(FixedError::overflow);
        return detail::from_wide_shifted<F>(sum_, F);
    }

    /// sum / d rounded once. Returns division_by_zero when d is 0, overflow as value() does.
    constexpr FixedResult<F> divided_by(Fixed<F> d) const noexcept {
        if (overflow_) return tl::unexpected(FixedError::overflow);
        // sum has scale 2^(2F) and d scale 2^F, so the integer quotient has scale 2^F.
        return detail::from_wide_quotient<F>(sum_, d.raw());
    }

    /// sqrt(sum) rounded once (error <= 0.5 ulp). Returns negative_sqrt when the sum is negative, overflow
    /// after an overflowed update or when the root exceeds max().
    constexpr FixedResult<F> sqrt() const noexcept {
        if (overflow_) return tl::unexpected(FixedError::overflow);
        if (sum_ < 0) return tl::unexpected(FixedError::negative_sqrt);
        // sqrt of a scale-2^(2F) integer is the scale-2^F raw value.
        return detail::from_sign_magnitude<F>(false, detail::round_isqrt(static_cast<wide::u128>(sum_)));
    }

    /// The exact sum times 2^(2F) (meaningless once overflowed()).
    constexpr wide::i128 raw_sum() const noexcept { return sum_; }

private:
    static constexpr wide::i128 scaled(Fixed<F> a) noexcept { return wide::i128{a.raw()} * (wide::i128{1} << F); }

    constexpr FixedAccumulator& accumulate(wide::i128 term, bool subtract) noexcept {
        wide::i128 next = 0;
        const bool over = subtract ? __builtin_sub_overflow(sum_, term, &next) : __builtin_add_overflow(sum_, term, &next);
        if (over) {
            overflow_ = true;
        } else {
            sum_ = next;
        }
        return *this;
    }

    wide::i128 sum_ = 0;
    bool overflow_ = false;
};

/// sum_i a[i] * b[i] rounded once (error <= 0.5 ulp). Precondition: a.size() == b.size() (a programmer
/// error otherwise). Returns overflow when a partial sum leaves the accumulator's range or the result is
/// out of range.
template <int F>
constexpr FixedResult<F> dot(std::span<const Fixed<F>> a, std::span<const Fixed<F>> b) noexcept {
    assert(a.size() == b.size());
    FixedAccumulator<F> acc;
    const size_t n = a.size() < b.size() ? a.size() : b.size();
    for (size_t i = 0; i < n; ++i) acc.add_product(a[i], b[i]);
    return acc.value();
}

}  // namespace swarm::vm
