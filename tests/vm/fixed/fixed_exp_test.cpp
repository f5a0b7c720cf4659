// exp(x): the documented bound (<= 0.51 ulp) on more than a million points over a dense grid of the contract's
// range x <= 0 and on random points, against long double (expl), plus the positive range (where the result's
// 63 bits leave long double's 64-bit mantissa no room, so __float128 is the reference when available), the
// cut-off and overflow.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>

#include "tests/vm/fixed/fixed_test_util.hpp"
#include "vm/fixed/exp.hpp"

#if defined(SWARM_HAVE_QUADMATH)
#include <quadmath.h>
#endif

using namespace swarm::vm;
using swarm::vm::test::MaxError;
using swarm::vm::test::SplitMix64;

namespace {

constexpr long double kExpBoundUlp = 0.51L;

template <int F>
struct Bits {
    static constexpr int value = F;
};

template <class T>
class FixedExpTest : public ::testing::Test {};
using FracBits = ::testing::Types<Bits<32>, Bits<48>, Bits<56>, Bits<60>>;
TYPED_TEST_SUITE(FixedExpTest, FracBits);

/// The error of exp(x) in ulps against expl, for x <= 0 (results <= 1, where long double has 11+ spare bits).
template <int F>
long double exp_error_ld(Fixed<F> x, Fixed<F> got) {
    return swarm::vm::test::ulp_error<F>(got, std::exp(swarm::vm::test::to_ld(x)));
}

/// Checks exp at raw input `xr` for x <= 0 and records the error. Returns false on a failed assertion.
template <int F>
::testing::AssertionResult check_nonpositive(int64_t xr, MaxError& me) {
    const auto x = Fixed<F>::from_raw(xr);
    const auto r = exp(x);
    if (!r) return ::testing::AssertionFailure() << "exp failed at raw " << xr;
    if (r->is_negative()) return ::testing::AssertionFailure() << "negative exp at raw " << xr;
    const long double err = exp_error_ld<F>(x, *r);
    me.add(err, xr);
    // For F = 48 a long double result below 1 has 16 spare bits (slack < 2^-16 ulp); for F = 56 or 60 only
    // 8 or 4, so the reference's own rounding is allowed for.
    const long double ref = std::exp(swarm::vm::test::to_ld(x));
    if (err > kExpBoundUlp + swarm::vm::test::ld_reference_slack<F>(ref, 1))
        return ::testing::AssertionFailure() << "exp error " << static_cast<long double>(err) << " ulp at raw " << xr;
    return ::testing::AssertionSuccess();
}

/// The raw bound of the grid: exp is 0 below about -(F+2) ln 2; the grid goes a little further, or to min()
/// when the type's range ends first (F = 60: [-8, 8)).
template <int F>
int64_t grid_low_raw() {
    const long double low = std::ldexp(-static_cast<long double>(F + 4), F);
    return low <= std::ldexp(-1.0L, 63) ? std::numeric_limits<int64_t>::min() : static_cast<int64_t>(low);
}

/// True when the cut-off -(F+1) ln 2 is inside the type's range.
template <int F>
bool cut_off_representable() {
    return static_cast<long double>(F + 1) * std::log(2.0L) < std::ldexp(1.0L, 63 - F);
}

}  // namespace

TYPED_TEST(FixedExpTest, ExactPoints) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    EXPECT_EQ(*exp(X::zero()), X::one());
    // ln 2 rounded to the grid: exp is 2 within the bound.
    const X ln2 = X::from_raw(static_cast<int64_t>(std::llround(std::ldexp(std::log(2.0L), F))));
    EXPECT_LE(swarm::vm::test::ulp_error<F>(*exp(ln2), std::exp(swarm::vm::test::to_ld(ln2))), kExpBoundUlp);
    if (cut_off_representable<F>()) {
        EXPECT_EQ(*exp(X::min()), X::zero());
    } else {
        EXPECT_LE(swarm::vm::test::ulp_error<F>(*exp(X::min()), std::exp(swarm::vm::test::to_ld(X::min()))),
                  kExpBoundUlp);
    }
    EXPECT_EQ(exp(X::max()).error(), FixedError::overflow);
}

TYPED_TEST(FixedExpTest, CutOffUnderflowsToZeroNeverToAnError) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    if (!cut_off_representable<F>()) {
        // The range ends above the cut-off: the most negative arguments still give a correctly rounded,
        // non-negative result and never an error.
        for (int64_t xr = std::numeric_limits<int64_t>::min(); xr < -(int64_t{1} << F); xr /= 2) {
            const auto r = exp(X::from_raw(xr));
            ASSERT_TRUE(r) << xr;
            const long double ref = std::exp(std::ldexp(static_cast<long double>(xr), -F));
            ASSERT_LE(swarm::vm::test::ulp_error<F>(*r, ref), kExpBoundUlp) << xr;
            ASSERT_GE(r->raw(), 0);
        }
        return;
    }
    // exp(x) < 2^-(F+1) (half an ulp) exactly when x < -(F+1) ln 2: the result is 0 there and 1 ulp just above.
    const long double cut = -static_cast<long double>(F + 1) * std::log(2.0L);
    const int64_t cut_raw = static_cast<int64_t>(std::ldexp(cut, F));
    for (int64_t d = -2000; d <= 2000; ++d) {
        const int64_t xr = cut_raw + d * 4096;
        const auto r = exp(X::from_raw(xr));
        ASSERT_TRUE(r);
        const long double ref = std::exp(std::ldexp(static_cast<long double>(xr), -F));
        ASSERT_LE(swarm::vm::test::ulp_error<F>(*r, ref), kExpBoundUlp) << xr;
        ASSERT_LE(r->raw(), 1);
    }
    for (int64_t xr = std::numeric_limits<int64_t>::min(); xr < cut_raw - (int64_t{1} << F);
         xr /= 2)  // far below the cut-off: exactly 0
        ASSERT_EQ(*exp(X::from_raw(xr)), X::zero());
}

TYPED_TEST(FixedExpTest, DenseGridOfNonPositiveArguments) {
    constexpr int F = TypeParam::value;
    // The contract's range: exp(-d^2 / 2l^2) for every x from about -(F+4) to 0. Fixed48 gets 1.2 million
    // evenly spaced points plus a million random ones; the other widths a tenth of that.
    const uint64_t n = F == 48 ? 1'200'000 : 120'000;
    const int64_t low = grid_low_raw<F>();
    MaxError me{"exp F=" + std::to_string(F) + " dense grid x in [-(F+4), 0] vs long double"};
    const int64_t step = -(low / static_cast<int64_t>(n));
    for (uint64_t i = 0; i <= n; ++i) ASSERT_TRUE(check_nonpositive<F>(-static_cast<int64_t>(i) * step, me));
    SplitMix64 rng(0x657870 ^ F);
    MaxError mr{"exp F=" + std::to_string(F) + " random x in [-(F+4), 0] vs long double"};
    const uint64_t m = F == 48 ? 1'000'000 : 100'000;
    for (uint64_t i = 0; i < m; ++i) ASSERT_TRUE(check_nonpositive<F>(rng.uniform(low, 0), mr));
    // Tiny arguments, where exp(x) = 1 + x + ... must not lose the x.
    MaxError mt{"exp F=" + std::to_string(F) + " tiny x vs long double"};
    for (int64_t xr = -1; xr >= -(int64_t{1} << 24); xr = xr * 3 / 2 - 1) ASSERT_TRUE(check_nonpositive<F>(xr, mt));
    EXPECT_LE(me.max, kExpBoundUlp);
    EXPECT_LE(mr.max, kExpBoundUlp);
}

TYPED_TEST(FixedExpTest, PositiveArgumentsUpToOverflow) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    const long double top = static_cast<long double>(63 - F) * std::log(2.0L);  // exp(top) = 2^(63-F)
    const int64_t top_raw = static_cast<int64_t>(std::ldexp(top, F));
    SplitMix64 rng(0x706f73 ^ F);
    MaxError me{"exp F=" + std::to_string(F) + " x in (0, (63-F) ln 2)"};
    const uint64_t n = F == 48 ? 300'000 : 50'000;
    uint64_t overflowed = 0;
    for (uint64_t i = 0; i < n; ++i) {
        const int64_t xr = i < n / 2 ? static_cast<int64_t>(i) * (top_raw / static_cast<int64_t>(n / 2))
                                     : rng.uniform(1, top_raw + (int64_t{1} << (F - 4)));
        const auto r = exp(X::from_raw(xr));
#if defined(SWARM_HAVE_QUADMATH)
        const __float128 ref = expq(ldexpq(static_cast<__float128>(xr), -F));
        const __float128 ref_raw = ldexpq(ref, F);
        if (ref_raw >= ldexpq(1, 63) - static_cast<__float128>(1) / 2) {
            ASSERT_FALSE(r) << xr;
            ASSERT_EQ(r.error(), FixedError::overflow);
            ++overflowed;
            continue;
        }
        ASSERT_TRUE(r) << xr;
        const long double err = static_cast<long double>(fabsq(static_cast<__float128>(r->raw()) - ref_raw));
        ASSERT_LE(err, kExpBoundUlp) << xr;
#else
        const long double ref = std::exp(std::ldexp(static_cast<long double>(xr), -F));
        if (!r) {
            ASSERT_EQ(r.error(), FixedError::overflow);
            ASSERT_GE(std::ldexp(ref, F), std::ldexp(1.0L, 63) * (1 - std::ldexp(1.0L, -60)));
            ++overflowed;
            continue;
        }
        // long double's own rounding of a result near 2^(63-F) is worth up to half a Fixed ulp.
        const long double err = swarm::vm::test::ulp_error<F>(*r, ref);
        ASSERT_LE(err, kExpBoundUlp + swarm::vm::test::ld_reference_slack<F>(ref, 1)) << xr;
#endif
        me.add(err, xr);
    }
    EXPECT_GT(overflowed, 0u);
    EXPECT_EQ(exp(X::from_raw(top_raw + (int64_t{1} << (F - 8)))).error(), FixedError::overflow);
}

TYPED_TEST(FixedExpTest, TableGivesTheSeriesBitsOrDefers) {
    // The fast path for x <= 0 must return exactly the reference series' bits wherever it answers, answer on
    // almost every input and defer near rounding ties (counted, so the fall-back is exercised too).
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    using namespace detail::exp_impl;
    const int64_t low = std::max(underflow_raw<F>(), std::numeric_limits<int64_t>::min() + 1);
    uint64_t answered = 0, deferred = 0;
    auto check = [&](int64_t xr) -> ::testing::AssertionResult {
        const std::optional<wide::u128> fast = exp_table_raw<F>(xr);
        const FixedResult<F> ref = exp_series<F>(X::from_raw(xr));
        if (!ref) return ::testing::AssertionFailure() << "series failed at raw " << xr;
        if (!fast) {
            ++deferred;
        } else {
            ++answered;
            if (*fast != static_cast<wide::u128>(ref->raw()))
                return ::testing::AssertionFailure()
                       << "table " << static_cast<uint64_t>(*fast) << " != series " << ref->raw() << " at raw " << xr;
        }
        const FixedResult<F> got = exp(X::from_raw(xr));
        if (!got || *got != *ref) return ::testing::AssertionFailure() << "exp differs from the series at raw " << xr;
        return ::testing::AssertionSuccess();
    };
    const uint64_t n = F == 48 ? 1'000'000 : 200'000;
    const int64_t step = -(low / static_cast<int64_t>(n));
    for (uint64_t i = 0; i <= n; ++i) ASSERT_TRUE(check(-static_cast<int64_t>(i) * step));
    SplitMix64 rng(0x746162 ^ F);
    for (uint64_t i = 0; i < n; ++i) ASSERT_TRUE(check(rng.uniform(low, 0)));
    // Consecutive raw values around every table boundary (multiples of ln2/64) near 0 and near the cut-off.
    const long double step64 = std::log(2.0L) / 64;
    for (int64_t k = 0; k <= 64 * (F + 2); k += (k < 256 ? 1 : 61)) {
        const int64_t centre = -static_cast<int64_t>(std::ldexp(static_cast<long double>(k) * step64, F));
        for (int64_t d = -40; d <= 40; ++d) {
            const int64_t xr = centre + d;
            if (xr <= 0 && xr >= low) {
                ASSERT_TRUE(check(xr));
            }
        }
    }
    // Tiny arguments and the two ends.
    for (int64_t xr = -1; xr >= -(int64_t{1} << 30); xr = xr * 3 / 2 - 1) ASSERT_TRUE(check(xr));
    ASSERT_TRUE(check(0));
    ASSERT_TRUE(check(low));
    std::cout << "[ measured ] exp F=" << F << " table: " << answered << " answered bit-identically, " << deferred
              << " deferred to the series\n";
    // Up to F = 48 the table decides all but the near-tie points; F = 56 and 60 keep fewer than 8 spare bits
    // of m in their top binades and defer there.
    if (F <= 48) {
        EXPECT_GT(answered, 99 * (answered + deferred) / 100);
    } else {
        EXPECT_GT(answered, (answered + deferred) / 2);
    }
    if (F == 48) {
        EXPECT_GT(deferred, 0u);  // s = 15 at the top binade: about 1 in 1000 points is near a tie
    }
}

#if defined(SWARM_HAVE_QUADMATH)
TEST(FixedExpTest, TableValueIsWithinItsErrorBound) {
    // exp_table_value's m against __float128 (113-bit mantissa, so about 2^-48 units of m): the derivation in
    // vm/fixed/exp.hpp bounds |m - exact| below 3.75 units; the tie margin assumes kTableErrorUnits = 4.
    using namespace detail::exp_impl;
    constexpr int F = 48;
    const int64_t low = underflow_raw<F>();
    SplitMix64 rng(0x626e64);
    __float128 worst = 0;
    int64_t worst_x = 0;
    auto check = [&](int64_t xr) {
        const std::optional<TableValue> v = exp_table_value<F>(xr);
        ASSERT_TRUE(v) << xr;
        const __float128 exact = ldexpq(expq(ldexpq(static_cast<__float128>(xr), -F)), F + v->s);
        const __float128 err = fabsq(static_cast<__float128>(v->m) - exact);
        if (err > worst) {
            worst = err;
            worst_x = xr;
        }
    };
    for (int i = 0; i < 300'000; ++i) check(rng.uniform(low, 0));
    // Just below each table boundary, where r is largest and the series omits the most.
    for (int64_t k = 1; k <= 64 * 50; ++k) {
        const int64_t edge = -static_cast<int64_t>(std::ldexp(static_cast<long double>(k) * std::log(2.0L) / 64, F));
        if (edge - 2 < low) break;
        check(edge - 1);
        check(edge - 2);
    }
    std::cout << "[ measured ] exp F=48 table value: max error " << static_cast<double>(worst) << " units of m (bound "
              << kTableErrorUnits << ") at raw " << worst_x << "\n";
    EXPECT_LT(worst, static_cast<__float128>(kTableErrorUnits));
}
#endif

TEST(FixedExpTest, MonotoneOnTheContractRange) {
    // A correctly rounded increasing function is non-decreasing on the grid: check on consecutive raw values
    // around places where the series and the reduction change (multiples of ln 2).
    for (int k = -49; k <= 14; ++k) {
        const int64_t centre = static_cast<int64_t>(std::ldexp(static_cast<long double>(k) * std::log(2.0L), 48));
        int64_t prev = exp(Fixed48::from_raw(centre - 5000))->raw();
        for (int64_t xr = centre - 4999; xr <= centre + 5000; ++xr) {
            const int64_t cur = exp(Fixed48::from_raw(xr))->raw();
            ASSERT_GE(cur, prev) << xr;
            prev = cur;
        }
    }
}

static_assert((*exp(Fixed48::zero())).raw() == Fixed48::kOneRaw);
static_assert((*exp(Fixed48::from_raw(-(int64_t{40} << 48)))).raw() == 0);
