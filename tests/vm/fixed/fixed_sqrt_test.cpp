// sqrt(x): correctly rounded (<= 0.5 ulp) on more than a million points, proved exactly in integers and
// cross-checked against sqrtl (IEEE-correctly rounded in long double).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "tests/vm/fixed/fixed_test_util.hpp"
#include "vm/fixed/sqrt.hpp"

using namespace swarm::vm;
using swarm::vm::test::MaxError;
using swarm::vm::test::SplitMix64;
using u128 = unsigned __int128;

namespace {

template <int F>
struct Bits {
    static constexpr int value = F;
};

template <class T>
class FixedSqrtTest : public ::testing::Test {};
using FracBits = ::testing::Types<Bits<32>, Bits<48>, Bits<56>, Bits<60>>;
TYPED_TEST_SUITE(FixedSqrtTest, FracBits);

/// r is round(sqrt(n)) exactly when (2r - 1)^2 < 4n < (2r + 1)^2 (no ties: 4n is even, (2r +- 1)^2 odd).
bool is_rounded_root(u128 n, u128 r) {
    const u128 four_n = 4 * n;
    const u128 hi = (2 * r + 1) * (2 * r + 1);
    if (four_n >= hi) return false;
    return r == 0 || (2 * r - 1) * (2 * r - 1) < four_n;
}

}  // namespace

TYPED_TEST(FixedSqrtTest, ExactValuesAndDomain) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    EXPECT_EQ(*sqrt(X::zero()), X::zero());
    EXPECT_EQ(*sqrt(X::one()), X::one());
    EXPECT_EQ(*sqrt(*from_int<F>(4)), *from_int<F>(2));
    EXPECT_EQ(*sqrt(X::from_raw(int64_t{1} << (F - 2))), X::from_raw(int64_t{1} << (F - 1)));  // sqrt(1/4)
    EXPECT_EQ(sqrt(X::from_raw(-1)).error(), FixedError::negative_sqrt);
    EXPECT_EQ(sqrt(X::min()).error(), FixedError::negative_sqrt);
    EXPECT_TRUE(sqrt(X::max()));
}

TYPED_TEST(FixedSqrtTest, CorrectlyRoundedOnDenseAndRandomPoints) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    const uint64_t n = F == 48 ? 400'000 : 50'000;
    MaxError vs_ld{"sqrt F=" + std::to_string(F) + " vs long double"};
    auto check = [&](int64_t xr) {
        const auto r = sqrt(X::from_raw(xr));
        ASSERT_TRUE(r) << xr;
        ASSERT_TRUE(is_rounded_root(static_cast<u128>(xr) << F, static_cast<u128>(r->raw()))) << xr;
        const long double ref = std::sqrt(swarm::vm::test::to_ld(X::from_raw(xr)));
        const long double err = swarm::vm::test::ulp_error<F>(*r, ref);
        ASSERT_LE(err, 0.5L + swarm::vm::test::ld_reference_slack<F>(ref, 0.5L)) << xr;
        vs_ld.add(err, xr);
    };
    // Every raw value near 0, where the root grows fastest relative to its grid.
    for (int64_t xr = 0; xr < static_cast<int64_t>(n); ++xr) check(xr);
    // A dense grid over [0, 4] (variances and distances of a contract are mostly O(1)).
    const int64_t step = (int64_t{4} << F) / static_cast<int64_t>(n);
    for (uint64_t i = 0; i <= n; ++i) check(static_cast<int64_t>(i) * step);
    // Inputs whose root lies closest to a rounding boundary r + 1/2 (raw x near (r^2 + r) / 2^F), and their
    // neighbours.
    SplitMix64 rng(0x73717274 ^ F);
    for (uint64_t i = 0; i < n / 4; ++i) {
        const u128 root = static_cast<u128>(rng.log_uniform((63 + F) / 2 - 1, false));
        const u128 sq = (root * root + root) >> F;
        for (int d = -1; d <= 1; ++d) {
            const u128 v = sq + static_cast<u128>(d);
            if (v <= static_cast<u128>(std::numeric_limits<int64_t>::max())) check(static_cast<int64_t>(v));
        }
    }
    // Log-uniform random points over the whole range.
    for (uint64_t i = 0; i < 2 * n; ++i) check(rng.log_uniform(63, false));
    check(std::numeric_limits<int64_t>::max());
    EXPECT_GE(vs_ld.points, F == 48 ? 1'000'000u : 100'000u);
}

TEST(FixedSqrtTest, IntegerSquareRootIsExact) {
    using swarm::vm::wide::isqrt;
    SplitMix64 rng(0x69737172);
    for (int i = 0; i < 200'000; ++i) {
        const u128 n = (static_cast<u128>(rng.next()) << 64 | rng.next()) >> (rng.next() % 128);
        const auto sr = isqrt(n);
        ASSERT_LE(sr.root * sr.root, n);
        ASSERT_EQ(sr.rem, n - sr.root * sr.root);
        // (root + 1)^2 > n, computed without overflow: root + 1 <= 2^64.
        const u128 next = sr.root + 1;
        ASSERT_TRUE(next >> 64 != 0 || next * next > n);
    }
    const u128 all = ~u128{0};
    EXPECT_EQ(isqrt(all).root, static_cast<u128>(~uint64_t{0}));
    EXPECT_EQ(isqrt(0).root, 0u);
    EXPECT_EQ(isqrt(1).root, 1u);
    EXPECT_EQ(isqrt(3).root, 1u);
    EXPECT_EQ(isqrt(4).root, 2u);
}

static_assert((*sqrt(*from_int<48>(9))).raw() == 3 * Fixed48::kOneRaw);
