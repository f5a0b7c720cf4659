#include "robots/common/rng.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>

namespace swarm::robots {
namespace {

TEST(RngTest, SplitMix64MatchesReferenceOutputs) {
    // Reference outputs of SplitMix64 from state 0 (Vigna's splitmix64.c).
    uint64_t state = 0;
    EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
    EXPECT_EQ(splitmix64(state), 0x6e789e6aa1b965f4ULL);
    EXPECT_EQ(splitmix64(state), 0x06c45d188009454fULL);
}

TEST(RngTest, FirstOutputIsXoshiroStarStarOfTheSeededState) {
    // xoshiro256**: the first output is rotl(s[1] * 5, 7) * 9 with s seeded by SplitMix64.
    uint64_t state = 0;
    splitmix64(state);
    const uint64_t s1 = splitmix64(state);
    const uint64_t m = s1 * 5;
    const uint64_t expected = ((m << 7) | (m >> 57)) * 9;
    Rng rng(0);
    EXPECT_EQ(rng.next_u64(), expected);
}

TEST(RngTest, SameSeedSameStreamDifferentSeedDifferentStream) {
    Rng a(42), b(42), c(43);
    bool differs = false;
    for (int i = 0; i < 100; ++i) {
        const uint64_t x = a.next_u64();
        EXPECT_EQ(x, b.next_u64());
        if (x != c.next_u64()) differs = true;
    }
    EXPECT_TRUE(differs);
}

TEST(RngTest, Uniform01IsInUnitIntervalWithMeanOneHalf) {
    Rng rng(7);
    double sum = 0.0;
    constexpr int kN = 100000;
    for (int i = 0; i < kN; ++i) {
        const double u = rng.uniform01();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        // A multiple of 2^-53.
        ASSERT_EQ(std::ldexp(u, 53), std::floor(std::ldexp(u, 53)));
        sum += u;
    }
    EXPECT_NEAR(sum / kN, 0.5, 0.005);
}

TEST(RngTest, UniformRespectsBoundsAndHasTheUniformVariance) {
    Rng rng(9);
    constexpr int kN = 100000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < kN; ++i) {
        const double u = rng.uniform(-0.5, 0.5);
        ASSERT_GE(u, -0.5);
        ASSERT_LT(u, 0.5);
        sum += u;
        sum2 += u * u;
    }
    // U[-a, a] has variance a^2/3 = 1/12 for a = 1/2.
    EXPECT_NEAR(sum / kN, 0.0, 0.005);
    EXPECT_NEAR(sum2 / kN, 1.0 / 12.0, 0.002);
    EXPECT_EQ(rng.uniform(3.0, 3.0), 3.0);
}

TEST(RngTest, BelowIsUnbiasedOverItsRange) {
    Rng rng(11);
    std::array<int, 6> counts{};
    constexpr int kN = 60000;
    for (int i = 0; i < kN; ++i) {
        const uint64_t v = rng.below(6);
        ASSERT_LT(v, 6u);
        ++counts[v];
    }
    for (int c : counts) EXPECT_NEAR(c, kN / 6, 400);
    EXPECT_EQ(rng.below(0), 0u);
    EXPECT_EQ(rng.below(1), 0u);
}

TEST(RngTest, BernoulliFrequencyMatchesP) {
    Rng rng(13);
    int hits = 0;
    constexpr int kN = 50000;
    for (int i = 0; i < kN; ++i) hits += rng.bernoulli(0.3) ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(hits) / kN, 0.3, 0.01);
    EXPECT_FALSE(rng.bernoulli(0.0));
    EXPECT_TRUE(rng.bernoulli(1.0));
}

TEST(RngTest, ForkIsDeterministicAndDoesNotAdvanceTheParent) {
    Rng parent(5);
    Rng copy = parent;
    Rng f1 = parent.fork(1);
    Rng f1_again = parent.fork(1);
    Rng f2 = parent.fork(2);
    EXPECT_EQ(parent.next_u64(), copy.next_u64());
    const uint64_t a = f1.next_u64();
    EXPECT_EQ(a, f1_again.next_u64());
    EXPECT_NE(a, f2.next_u64());
}

}  // namespace
}  // namespace swarm::robots
