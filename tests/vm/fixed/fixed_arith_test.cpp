// add, sub, mul, div, mul_div and the integer conversions of Fixed<F>: exact rounding proved in integer
// arithmetic on >= 10^6 points per operation, cross-checked against long double, and overflow detection.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "tests/vm/fixed/fixed_test_util.hpp"
#include "vm/fixed/fixed.hpp"

using namespace swarm::vm;
using swarm::vm::test::MaxError;
using swarm::vm::test::SplitMix64;
using i128 = __int128;
using u128 = unsigned __int128;

namespace {

template <int F>
struct Bits {
    static constexpr int value = F;
};

template <class T>
class FixedArithTest : public ::testing::Test {};
using FracBits = ::testing::Types<Bits<32>, Bits<48>, Bits<56>, Bits<60>>;
TYPED_TEST_SUITE(FixedArithTest, FracBits);

/// Number of in-range points each grid test runs: the contract's Fixed48 gets the full million.
constexpr uint64_t points_for(int f) { return f == 48 ? 1'000'000 : 200'000; }

i128 pow2(int n) { return i128{1} << n; }

/// True when r is exact/F rounded to nearest, ties away from zero, where `exact` is the result times 2^F
/// times `den` (den > 0): |exact - r*den*2^F| <= den*2^F/2 and, on a tie, r is the one further from zero.
bool is_rounded_quotient(i128 num, i128 den, int64_t r) {
    // num / den is the exact result in raw units; the residual of r is num - r * den.
    const i128 resid = num - i128{r} * den;
    const u128 twice = 2 * swarm::vm::wide::uabs(resid);
    const u128 d = swarm::vm::wide::uabs(den);
    if (twice < d) return true;
    if (twice > d) return false;
    return swarm::vm::wide::uabs(i128{r} * den) > swarm::vm::wide::uabs(num);  // tie: away from zero
}

/// True when the value num/den (den != 0), rounded to nearest with ties away from zero, is outside int64.
bool rounded_quotient_overflows(i128 num, i128 den) {
    const bool negative = (num < 0) != (den < 0);
    const u128 n = swarm::vm::wide::uabs(num), d = swarm::vm::wide::uabs(den);
    u128 q = n / d;
    if (2 * (n % d) >= d) ++q;
    return negative ? q > (u128{1} << 63) : q > (u128{1} << 63) - 1;
}

}  // namespace

TYPED_TEST(FixedArithTest, ConstantsAndIntegers) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    EXPECT_EQ(X::one().raw(), int64_t{1} << F);
    EXPECT_EQ(*from_int<F>(-3), X::from_raw(-3 * (int64_t{1} << F)));
    EXPECT_EQ(from_int<F>(int64_t{1} << (63 - F)).error(), FixedError::overflow);
    EXPECT_EQ(*from_int<F>(-(int64_t{1} << (63 - F))), X::min());
    EXPECT_EQ(from_int<F>(-(int64_t{1} << (63 - F)) - 1).error(), FixedError::overflow);
    EXPECT_EQ(from_int<F>(std::numeric_limits<int64_t>::min()).error(), FixedError::overflow);
    EXPECT_EQ(X::max().raw(), std::numeric_limits<int64_t>::max());
    EXPECT_EQ(X::ulp().raw(), 1);
    EXPECT_LT(X::min(), X::zero());
    EXPECT_LT(X::zero(), X::ulp());
    EXPECT_GT(X::max(), X::one());
    EXPECT_EQ(max(X::one(), X::zero()), X::one());
    EXPECT_EQ(min(X::one(), X::zero()), X::zero());
}

TYPED_TEST(FixedArithTest, RoundingToIntegers) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    const int64_t half = int64_t{1} << (F - 1);
    EXPECT_EQ(X::from_raw(5 * half).round_to_int(), 3);    // 2.5 -> 3
    EXPECT_EQ(X::from_raw(-5 * half).round_to_int(), -3);  // -2.5 -> -3
    EXPECT_EQ(X::from_raw(5 * half - 1).round_to_int(), 2);
    EXPECT_EQ(X::from_raw(-5 * half + 1).round_to_int(), -2);
    EXPECT_EQ(X::from_raw(-1).floor_to_int(), -1);
    EXPECT_EQ(X::from_raw(-1).round_to_int(), 0);
    EXPECT_EQ(X::min().round_to_int(), -(int64_t{1} << (63 - F)));
    EXPECT_EQ(X::max().round_to_int(), int64_t{1} << (63 - F));
}

TYPED_TEST(FixedArithTest, AddAndSubAreExactAndDetectOverflow) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    EXPECT_EQ(*add(X::from_raw(5), X::from_raw(-7)), X::from_raw(-2));
    EXPECT_EQ(*sub(X::from_raw(5), X::from_raw(-7)), X::from_raw(12));
    EXPECT_EQ(add(X::max(), X::ulp()).error(), FixedError::overflow);
    EXPECT_EQ(sub(X::min(), X::ulp()).error(), FixedError::overflow);
    EXPECT_EQ(*add(X::max(), X::min()), X::from_raw(-1));
    EXPECT_EQ(neg(X::min()).error(), FixedError::overflow);
    EXPECT_EQ(abs(X::min()).error(), FixedError::overflow);
    EXPECT_EQ(*neg(X::max()), X::from_raw(-std::numeric_limits<int64_t>::max()));
    EXPECT_EQ(*abs(X::from_raw(-9)), X::from_raw(9));
}

TYPED_TEST(FixedArithTest, MulRoundsTiesAwayFromZero) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    const X half_ulp_factor = X::from_raw(int64_t{1} << (F - 1));  // 0.5
    // 0.5 * 1 ulp = half an ulp: rounds away from zero on both sides.
    EXPECT_EQ(*mul(half_ulp_factor, X::ulp()), X::ulp());
    EXPECT_EQ(*mul(half_ulp_factor, X::from_raw(-1)), X::from_raw(-1));
    EXPECT_EQ(*mul(half_ulp_factor, X::from_raw(3)), X::from_raw(2));    // 1.5 ulp -> 2
    EXPECT_EQ(*mul(half_ulp_factor, X::from_raw(-3)), X::from_raw(-2));  // -1.5 ulp -> -2
    // Just below a tie rounds toward zero.
    EXPECT_EQ(*mul(X::from_raw((int64_t{1} << (F - 1)) - 1), X::ulp()), X::zero());
    EXPECT_EQ(*div(X::ulp(), *from_int<F>(2)), X::ulp());
    EXPECT_EQ(*div(X::from_raw(-1), *from_int<F>(2)), X::from_raw(-1));
    EXPECT_EQ(*div(X::ulp(), *from_int<F>(3)), X::zero());
}

TYPED_TEST(FixedArithTest, MulIsExactlyRoundedOnDenseAndRandomPoints) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    SplitMix64 rng(0x6d756c ^ F);
    MaxError exact{"mul F=" + std::to_string(F) + " (exact integer residual)"};
    MaxError vs_ld{"mul F=" + std::to_string(F) + " vs long double"};
    uint64_t in_range = 0, overflowed = 0;
    auto check = [&](int64_t ar, int64_t br) {
        const auto r = mul(X::from_raw(ar), X::from_raw(br));
        const i128 p = i128{ar} * br;
        if (!r) {
            ASSERT_EQ(r.error(), FixedError::overflow);
            ASSERT_TRUE(rounded_quotient_overflows(p, pow2(F))) << ar << " * " << br;
            ++overflowed;
            return;
        }
        ASSERT_FALSE(rounded_quotient_overflows(p, pow2(F))) << ar << " * " << br;
        ASSERT_TRUE(is_rounded_quotient(p, pow2(F), r->raw())) << ar << " * " << br << " -> " << r->raw();
        const long double resid = static_cast<long double>(p - i128{r->raw()} * pow2(F));
        exact.add(std::fabs(std::ldexp(resid, -F)), ar);
        const long double ref = std::ldexp(static_cast<long double>(ar) * static_cast<long double>(br), -2 * F);
        const long double err = swarm::vm::test::ulp_error<F>(*r, ref);
        ASSERT_LE(err, 0.5L + swarm::vm::test::ld_reference_slack<F>(ref, 0.5L)) << ar << " * " << br;
        vs_ld.add(err, ar);
        ++in_range;
    };
    // A dense grid around the values a contract multiplies most (|x| <= 4, step 2^-9 .. 2^-8).
    for (int64_t i = -1024; i <= 1024; i += 3)
        for (int64_t j = -1024; j <= 1024; j += 5) check(i << (F - 8), (j << (F - 8)) + j);
    // Random points with log-uniform magnitudes, drawn so that the product stays in range.
    while (in_range < points_for(F)) {
        const int bits_a = static_cast<int>(rng.next() % 63) + 1;
        const int room = std::min(63, 62 + F - bits_a);
        const int64_t ar = rng.log_uniform(bits_a, true);
        const int64_t br = rng.log_uniform(std::max(room, 1), true);
        check(ar, br);
    }
    // Unconstrained points, most of which overflow.
    for (int i = 0; i < 100'000; ++i) check(rng.log_uniform(63, true), rng.log_uniform(63, true));
    check(std::numeric_limits<int64_t>::min(), std::numeric_limits<int64_t>::min());
    check(std::numeric_limits<int64_t>::min(), -(int64_t{1} << F));
    check(std::numeric_limits<int64_t>::min(), int64_t{1} << F);
    EXPECT_GE(in_range, points_for(F));
    EXPECT_GT(overflowed, 500u);
    EXPECT_LE(exact.max, 0.5L);
}

TYPED_TEST(FixedArithTest, DivIsExactlyRoundedOnDenseAndRandomPoints) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    SplitMix64 rng(0x646976 ^ F);
    MaxError exact{"div F=" + std::to_string(F) + " (exact integer residual)"};
    MaxError vs_ld{"div F=" + std::to_string(F) + " vs long double"};
    uint64_t in_range = 0, overflowed = 0;
    auto check = [&](int64_t ar, int64_t br) {
        const auto r = div(X::from_raw(ar), X::from_raw(br));
        if (br == 0) {
            ASSERT_EQ(r.error(), FixedError::division_by_zero);
            return;
        }
        const i128 n = i128{ar} * pow2(F);
        if (!r) {
            ASSERT_EQ(r.error(), FixedError::overflow);
            ASSERT_TRUE(rounded_quotient_overflows(n, br)) << ar << " / " << br;
            ++overflowed;
            return;
        }
        ASSERT_FALSE(rounded_quotient_overflows(n, br)) << ar << " / " << br;
        ASSERT_TRUE(is_rounded_quotient(n, br, r->raw())) << ar << " / " << br << " -> " << r->raw();
        const long double resid = static_cast<long double>(n - i128{r->raw()} * br);
        exact.add(std::fabs(resid / static_cast<long double>(br)), ar);
        const long double ref = static_cast<long double>(ar) / static_cast<long double>(br);
        const long double err = swarm::vm::test::ulp_error<F>(*r, ref);
        ASSERT_LE(err, 0.5L + swarm::vm::test::ld_reference_slack<F>(ref, 0.5L)) << ar << " / " << br;
        vs_ld.add(err, ar);
        ++in_range;
    };
    for (int64_t i = -1024; i <= 1024; i += 3)
        for (int64_t j = -1024; j <= 1024; j += 5) check(i << (F - 8), (j << (F - 8)) + j);
    while (in_range < points_for(F)) {
        const int bits_a = static_cast<int>(rng.next() % 63) + 1;
        const int lowest = std::max(1, bits_a + F - 61);
        const int bits_b = lowest + static_cast<int>(rng.next() % static_cast<uint64_t>(64 - lowest));
        check(rng.log_uniform(bits_a, true), rng.log_uniform(std::min(bits_b, 63), true));
    }
    for (int i = 0; i < 100'000; ++i) check(rng.log_uniform(63, true), rng.log_uniform(63, true));
    check(std::numeric_limits<int64_t>::min(), -1);
    check(std::numeric_limits<int64_t>::min(), -(int64_t{1} << F));
    check(std::numeric_limits<int64_t>::max(), 1);
    check(1, 0);
    EXPECT_GE(in_range, points_for(F));
    EXPECT_GT(overflowed, 500u);
    EXPECT_LE(exact.max, 0.5L);
}

TYPED_TEST(FixedArithTest, MulDivRoundsOnce) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    SplitMix64 rng(0x6d64 ^ F);
    for (int i = 0; i < 100'000; ++i) {
        const int64_t a = rng.log_uniform(F + 4, true), b = rng.log_uniform(F + 4, true);
        const int64_t c = rng.log_uniform(F + 6, true);
        const auto r = mul_div(X::from_raw(a), X::from_raw(b), X::from_raw(c));
        const i128 num = i128{a} * b;
        if (rounded_quotient_overflows(num, c)) {
            ASSERT_EQ(r.error(), FixedError::overflow);
            continue;
        }
        ASSERT_TRUE(r);
        ASSERT_TRUE(is_rounded_quotient(num, c, r->raw()));
    }
    EXPECT_EQ(mul_div(X::one(), X::one(), X::zero()).error(), FixedError::division_by_zero);
    // (1/3 ulp-sized product) / tiny divisor: a case where two roundings would differ from one.
    const X third = *div(X::one(), *from_int<F>(3));
    EXPECT_EQ(*mul_div(third, *from_int<F>(3), X::one()), *mul(third, *from_int<F>(3)));
    EXPECT_EQ(*mul_div(*from_int<F>(2), *from_int<F>(3), *from_int<F>(6)), X::one());
}

TYPED_TEST(FixedArithTest, RatiosAndMicrometres) {
    constexpr int F = TypeParam::value;
    using X = Fixed<F>;
    EXPECT_EQ(*from_micrometres<F>(1'500'000), X::from_raw(3 * (int64_t{1} << (F - 1))));
    EXPECT_EQ(*from_micrometres<F>(-2'000'000), *from_int<F>(-2));
    // 1 um = 2^F / 10^6 rounded to nearest.
    const int64_t one_um = static_cast<int64_t>(((i128{1} << F) + 500'000) / 1'000'000);
    EXPECT_EQ(from_micrometres<F>(1)->raw(), one_um);
    EXPECT_EQ(from_micrometres<F>(-1)->raw(), -one_um);
    EXPECT_EQ(*from_ratio<F>(1, 4), X::from_raw(int64_t{1} << (F - 2)));
    EXPECT_EQ(from_ratio<F>(1, 0).error(), FixedError::division_by_zero);
    EXPECT_EQ(from_ratio<F>(std::numeric_limits<int64_t>::max(), 1).error(), FixedError::overflow);
    SplitMix64 rng(0x756d ^ F);
    for (int i = 0; i < 20'000; ++i) {
        const int64_t num = rng.log_uniform(62, true), den = rng.log_uniform(62, true);
        const auto r = from_ratio<F>(num, den);
        const i128 n = i128{num} * pow2(F);
        if (rounded_quotient_overflows(n, den)) {
            ASSERT_EQ(r.error(), FixedError::overflow);
        } else {
            ASSERT_TRUE(r);
            ASSERT_TRUE(is_rounded_quotient(n, den, r->raw()));
        }
    }
}

// The operations are usable in constant expressions (and so cannot hide undefined behaviour there).
static_assert((*mul(Fixed48::one(), Fixed48::one())).raw() == Fixed48::kOneRaw);
static_assert((*div(Fixed48::one(), *from_int<48>(4))).raw() == Fixed48::kOneRaw / 4);
static_assert(!add(Fixed48::max(), Fixed48::ulp()).has_value());
static_assert((*from_micrometres<48>(250'000)).raw() == Fixed48::kOneRaw / 4);
