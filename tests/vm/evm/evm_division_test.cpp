// The interpreter's division-based arithmetic (vm/evm/arithmetic.hpp) against the generic uint256 versions
// and against identities, over operands of every limb length.
#include <gtest/gtest.h>

#include <random>

#include "vm/evm/arithmetic.hpp"

namespace swarm::vm::test {
namespace {

/// A value with `limbs` significant 64-bit limbs; mode 1 biases limbs to all-ones and small values so
/// the rare Knuth D corrections (qhat too large, add back) are reached.
uint256 random_word(std::mt19937_64& rng, int limbs, int mode) {
    uint256 v;
    for (int i = 0; i < limbs; ++i) {
        uint64_t x = rng();
        if (mode == 1) {
            switch (rng() % 4) {
                case 0:
                    x = ~uint64_t{0};
                    break;
                case 1:
                    x = 0;
                    break;
                case 2:
                    x = uint64_t{1} << (rng() % 64);
                    break;
                default:
                    break;
            }
        }
        v.w[i] = x;
    }
    if (limbs > 0 && v.w[limbs - 1] == 0) v.w[limbs - 1] = 1 + (rng() >> 1);
    return v;
}

TEST(DivisionTest, MatchesGenericAndSatisfiesTheDivisionIdentity) {
    std::mt19937_64 rng(20240601);
    for (int iter = 0; iter < 20000; ++iter) {
        const int mode = iter % 2;
        const uint256 u = random_word(rng, 1 + static_cast<int>(rng() % 4), mode);
        const uint256 d = random_word(rng, 1 + static_cast<int>(rng() % 4), mode);
        const DivResult fast = arith::divrem(u, d);
        const DivResult generic = swarm::udivrem(u, d);
        ASSERT_EQ(fast.quot, generic.quot) << to_hex_quantity(u) << " / " << to_hex_quantity(d);
        ASSERT_EQ(fast.rem, generic.rem) << to_hex_quantity(u) << " % " << to_hex_quantity(d);
        ASSERT_LT(fast.rem, d);
        ASSERT_EQ(fast.quot * d + fast.rem, u);
        ASSERT_EQ(arith::sdiv(u, d), swarm::sdiv(u, d));
        ASSERT_EQ(arith::smod(u, d), swarm::smod(u, d));
        ASSERT_EQ(arith::div(u, d), fast.quot);
        ASSERT_EQ(arith::mod(u, d), fast.rem);
    }
}

TEST(DivisionTest, ModularArithmeticMatchesGeneric) {
    std::mt19937_64 rng(77);
    for (int iter = 0; iter < 20000; ++iter) {
        const int mode = iter % 2;
        const uint256 a = random_word(rng, static_cast<int>(rng() % 5), mode);
        const uint256 b = random_word(rng, static_cast<int>(rng() % 5), mode);
        const uint256 m = random_word(rng, static_cast<int>(rng() % 5), mode);
        ASSERT_EQ(arith::addmod(a, b, m), swarm::addmod(a, b, m))
            << to_hex_quantity(a) << " " << to_hex_quantity(b) << " " << to_hex_quantity(m);
        ASSERT_EQ(arith::mulmod(a, b, m), swarm::mulmod(a, b, m))
            << to_hex_quantity(a) << " " << to_hex_quantity(b) << " " << to_hex_quantity(m);
    }
}

TEST(WordOpsTest, MatchGeneric) {
    std::mt19937_64 rng(4242);
    for (int iter = 0; iter < 20000; ++iter) {
        const int mode = iter % 2;
        const uint256 a = random_word(rng, static_cast<int>(rng() % 5), mode);
        const uint256 b = random_word(rng, static_cast<int>(rng() % 5), mode);
        ASSERT_EQ(arith::add(a, b), a + b);
        ASSERT_EQ(arith::sub(a, b), a - b);
        ASSERT_EQ(arith::mul(a, b), a * b);
        ASSERT_EQ(arith::lt(a, b), a < b);
        ASSERT_EQ(arith::lt(a, a), false);
        ASSERT_EQ(arith::slt(a, b), swarm::slt(a, b));
        const uint256 n = rng() % 3 == 0 ? b : uint256{rng() % 300};
        ASSERT_EQ(arith::shl(a, n), a << n) << to_hex_quantity(n);
        ASSERT_EQ(arith::shr(a, n), a >> n) << to_hex_quantity(n);
        ASSERT_EQ(arith::sar(a, n), swarm::sar(a, n)) << to_hex_quantity(n);
        const uint256 e = rng() % 2 ? uint256{rng() % 1000} : b;
        ASSERT_EQ(arith::exp(a, e), swarm::exp(a, e));
    }
    EXPECT_EQ(arith::exp(3, 0), 1);
    EXPECT_EQ(arith::exp(0, 0), 1);
    EXPECT_EQ(arith::exp(0, 5), 0);
    EXPECT_EQ(arith::exp(2, 255), uint256{1} << 255);
}

TEST(DivisionTest, EdgeCases) {
    const uint256 max = uint256::max();
    EXPECT_EQ(arith::divrem(max, max).quot, 1);
    EXPECT_EQ(arith::divrem(max, max).rem, 0);
    EXPECT_EQ(arith::divrem(max, 1).quot, max);
    EXPECT_EQ(arith::divrem(5, 0).quot, 0);
    EXPECT_EQ(arith::divrem(5, 0).rem, 0);
    EXPECT_EQ(arith::divrem(max, uint256{1} << 255).quot, 1);
    EXPECT_EQ(arith::divrem(max, (uint256{1} << 128) + 1).quot, (uint256{1} << 128) - 1);
    EXPECT_EQ(arith::sdiv(uint256{1} << 255, max), uint256{1} << 255);  // -2^255 / -1 overflows to itself
    EXPECT_EQ(arith::mulmod(max, max, max), 0);
    EXPECT_EQ(arith::addmod(max, max, max), 0);
    EXPECT_EQ(arith::addmod(max, 1, 0), 0);
}

TEST(DivisionTest, PowersOfTwoDivideByShifting) {
    std::mt19937_64 rng(99);
    for (unsigned k = 0; k < 256; ++k) {
        const uint256 d = uint256{1} << k;
        for (int i = 0; i < 8; ++i) {
            const uint256 u = random_word(rng, 1 + static_cast<int>(rng() % 4), i % 2);
            const DivResult fast = arith::divrem(u, d);
            ASSERT_EQ(fast.quot, u >> k) << k;
            ASSERT_EQ(fast.rem, u - ((u >> k) << k)) << k;
            ASSERT_EQ(arith::sdiv(u, d), swarm::sdiv(u, d)) << k;
            ASSERT_EQ(arith::smod(u, d), swarm::smod(u, d)) << k;
        }
    }
}

TEST(DivisionTest, TopLimbsEqualToTheDivisors) {
    // The quotient-digit estimate would overflow when the dividend's top limbs equal the divisor's.
    const uint64_t hi = 0x8000000000000000ull;
    const std::pair<uint256, uint256> cases[] = {
        {uint256{7, 5, hi, 0}, uint256{5, hi, 0, 0}},
        {uint256{0, 9, 5, hi}, uint256{9, 5, hi, 0}},
        {uint256{~0ull, 3, 5, hi}, uint256{1, 3, 5, hi}},
        {uint256{7, 5, 3, 1}, uint256{5, 3, 1, 0}},
        {uint256{~0ull, ~0ull, ~0ull, 1}, uint256{~0ull, ~0ull, 1, 0}},
    };
    for (const auto& [u, d] : cases) {
        const DivResult fast = arith::divrem(u, d);
        const DivResult generic = swarm::udivrem(u, d);
        EXPECT_EQ(fast.quot, generic.quot) << to_hex_quantity(u) << " / " << to_hex_quantity(d);
        EXPECT_EQ(fast.rem, generic.rem) << to_hex_quantity(u) << " % " << to_hex_quantity(d);
        EXPECT_EQ(arith::mulmod(u, d, d - 1), swarm::mulmod(u, d, d - 1));
    }
}

}  // namespace
}  // namespace swarm::vm::test
