#pragma once
/// FixedChecker<F>: the sticky-error form of the fixed-point operations, so that a formula is written
/// straight and checked once, as the native-contract SDK needs before it turns a failure into a revert:
///
///   FixedChecker<48> c;
///   const Fixed48 k = c.exp(c.neg(c.div(c.mul(d, d), two_l2)));
///   if (!c.ok()) return revert(to_string(*c.error()));
///
/// After the first error every operation still runs (on zeros) and error() keeps the first error; no result
/// computed after an error may be used.

#include <optional>

#include "vm/fixed/accumulator.hpp"
#include "vm/fixed/exp.hpp"
#include "vm/fixed/fixed.hpp"
#include "vm/fixed/sqrt.hpp"

namespace swarm::vm {

/// Records the first FixedError of a sequence of operations. Not thread-safe (one per computation).
template <int F>
class FixedChecker {
public:
    using Value = Fixed<F>;

    /// The value of r; zero after recording r's error when r failed (only the first error is kept).
    constexpr Value take(FixedResult<F> r) noexcept {
        if (r) return *r;
        if (!error_) error_ = r.error();
        return Value{};
    }

    constexpr Value add(Value a, Value b) noexcept { return take(vm::add(a, b)); }
    constexpr Value sub(Value a, Value b) noexcept { return take(vm::sub(a, b)); }
    constexpr Value neg(Value a) noexcept { return take(vm::neg(a)); }
    constexpr Value abs(Value a) noexcept { return take(vm::abs(a)); }
    constexpr Value mul(Value a, Value b) noexcept { return take(vm::mul(a, b)); }
    constexpr Value div(Value a, Value b) noexcept { return take(vm::div(a, b)); }
    constexpr Value mul_div(Value a, Value b, Value c) noexcept { return take(vm::mul_div(a, b, c)); }
    constexpr Value exp(Value a) noexcept { return take(vm::exp(a)); }
    constexpr Value sqrt(Value a) noexcept { return take(vm::sqrt(a)); }
    constexpr Value from_int(int64_t n) noexcept { return take(vm::from_int<F>(n)); }
    constexpr Value from_ratio(int64_t num, int64_t den) noexcept { return take(vm::from_ratio<F>(num, den)); }
    constexpr Value from_micrometres(int64_t um) noexcept { return take(vm::from_micrometres<F>(um)); }
    /// The accumulator's value() (see accumulator.hpp), recording its error.
    constexpr Value value(const FixedAccumulator<F>& acc) noexcept { return take(acc.value()); }

    /// True when no operation has failed.
    constexpr bool ok() const noexcept { return !error_.has_value(); }
    /// The first error, or nullopt.
    constexpr std::optional<FixedError> error() const noexcept { return error_; }
    /// v when no operation has failed, else the first error.
    constexpr FixedResult<F> result(Value v) const noexcept {
        if (error_) return tl::unexpected(*error_);
        return v;
    }

private:
    std::optional<FixedError> error_;
};

}  // namespace swarm::vm
