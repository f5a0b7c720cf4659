// The wide accumulator (one rounding per dot product, Cholesky update or variance) and the sticky checker.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "tests/vm/fixed/fixed_test_util.hpp"
#include "vm/fixed/accumulator.hpp"
#include "vm/fixed/checked.hpp"

using namespace swarm::vm;
using swarm::vm::test::SplitMix64;
using i128 = __int128;

TEST(FixedAccumulatorTest, DotProductRoundsOnceAndBeatsPerTermRounding) {
    SplitMix64 rng(0x646f74);
    long double worst_single = 0, worst_per_term = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        std::vector<Fixed48> a, b;
        i128 exact = 0;
        for (int i = 0; i < 64; ++i) {
            a.push_back(Fixed48::from_raw(rng.uniform(-(int64_t{1} << 48), int64_t{1} << 48)));
            b.push_back(Fixed48::from_raw(rng.uniform(-(int64_t{1} << 48), int64_t{1} << 48)));
            exact += i128{a.back().raw()} * b.back().raw();
        }
        const auto d = dot<48>(a, b);
        ASSERT_TRUE(d);
        const long double err = std::fabs(static_cast<long double>(exact - i128{d->raw()} * (i128{1} << 48)) /
                                          std::ldexp(1.0L, 48));
        ASSERT_LE(err, 0.5L);
        worst_single = std::max(worst_single, err);
        Fixed48 naive;
        for (size_t i = 0; i < a.size(); ++i) naive = *add(naive, *mul(a[i], b[i]));
        worst_per_term = std::max(
            worst_per_term,
            std::fabs(static_cast<long double>(exact - i128{naive.raw()} * (i128{1} << 48)) / std::ldexp(1.0L, 48)));
    }
    EXPECT_LE(worst_single, 0.5L);
    EXPECT_GT(worst_per_term, 1.0L);  // rounding every term would accumulate error: the accumulator does not
}

TEST(FixedAccumulatorTest, CholeskyStyleDivideAndSqrtRoundOnce) {
    const Fixed48 c = *from_int<48>(2);
    const Fixed48 l = *from_ratio<48>(1, 3);
    FixedAccumulator<48> acc;
    acc.add(c).sub_product(l, l).sub_product(l, l);  // 2 - 2/9 (l itself rounded)
    const i128 exact = (i128{c.raw()} << 48) - 2 * (i128{l.raw()} * l.raw());
    EXPECT_EQ(acc.raw_sum(), exact);
    const auto root = acc.sqrt();
    ASSERT_TRUE(root);
    // round(sqrt(exact)) at scale 2^48, checked with the integer bounds (2r-1)^2 < 4 exact < (2r+1)^2.
    const i128 r = root->raw();
    EXPECT_LT((2 * r - 1) * (2 * r - 1), 4 * exact);
    EXPECT_GT((2 * r + 1) * (2 * r + 1), 4 * exact);
    const auto q = acc.divided_by(*from_int<48>(3));
    ASSERT_TRUE(q);
    const i128 d = i128{3} << 48;
    EXPECT_LE(2 * (exact - i128{q->raw()} * d), d);
    EXPECT_GE(2 * (exact - i128{q->raw()} * d), -d);
    EXPECT_EQ(acc.divided_by(Fixed48::zero()).error(), FixedError::division_by_zero);
    FixedAccumulator<48> negative;
    negative.sub(Fixed48::ulp());
    EXPECT_EQ(negative.sqrt().error(), FixedError::negative_sqrt);
    EXPECT_EQ(*negative.value(), Fixed48::from_raw(-1));
}

TEST(FixedAccumulatorTest, OverflowIsStickyNeverWrapped) {
    FixedAccumulator<48> acc;
    // Each max*max product is about 2^30 in value (2^126 raw); the sum's range is 2^31.
    acc.add_product(Fixed48::max(), Fixed48::max());
    acc.add_product(Fixed48::max(), Fixed48::max());
    EXPECT_FALSE(acc.overflowed());
    EXPECT_EQ(acc.value().error(), FixedError::overflow);  // in the accumulator's range, not Fixed48's
    acc.add_product(Fixed48::max(), Fixed48::max());
    EXPECT_TRUE(acc.overflowed());
    acc.sub_product(Fixed48::max(), Fixed48::max());  // would bring it back in range: stays failed
    EXPECT_TRUE(acc.overflowed());
    EXPECT_EQ(acc.value().error(), FixedError::overflow);
    EXPECT_EQ(acc.sqrt().error(), FixedError::overflow);
    EXPECT_EQ(acc.divided_by(Fixed48::one()).error(), FixedError::overflow);
}

TEST(FixedCheckerTest, KeepsTheFirstErrorAndComputesStraightFormulas) {
    FixedChecker<48> c;
    // exp(-d^2 / 2l^2) for d = 0.3 m, l = 0.1 m.
    const Fixed48 d = c.from_micrometres(300'000);
    const Fixed48 l = c.from_micrometres(100'000);
    const Fixed48 k = c.exp(c.neg(c.div(c.mul(d, d), c.mul(c.from_int(2), c.mul(l, l)))));
    ASSERT_TRUE(c.ok());
    EXPECT_LE(std::fabs(std::ldexp(static_cast<long double>(k.raw()), -48) - std::exp(-4.5L)), 1e-13L);
    EXPECT_EQ(*c.result(k), k);

    c.div(Fixed48::one(), Fixed48::zero());
    c.mul(Fixed48::max(), Fixed48::max());
    EXPECT_FALSE(c.ok());
    EXPECT_EQ(c.error(), FixedError::division_by_zero);
    EXPECT_EQ(c.result(k).error(), FixedError::division_by_zero);
    EXPECT_EQ(c.sqrt(*from_int<48>(4)), *from_int<48>(2));  // still computes
    EXPECT_EQ(to_string(*c.error()), "fixed-point division by zero");

    FixedChecker<48> s;
    EXPECT_EQ(s.sqrt(Fixed48::from_raw(-1)), Fixed48::zero());
    EXPECT_EQ(s.error(), FixedError::negative_sqrt);
}
