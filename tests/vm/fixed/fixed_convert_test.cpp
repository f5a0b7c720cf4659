// Conversions between Fixed<F> and ABI integers (uint256 / two's complement int256), with range checks.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "tests/vm/fixed/fixed_test_util.hpp"
#include "vm/fixed/convert.hpp"

using namespace swarm;
using namespace swarm::vm;

namespace {

uint256 i256(int64_t v) { return v < 0 ? -uint256{static_cast<uint64_t>(-(v + 1))} - 1 : uint256{static_cast<uint64_t>(v)}; }

}  // namespace

TEST(FixedConvertTest, Int256Integers) {
    EXPECT_EQ(*from_int256<48>(i256(-7)), *from_int<48>(-7));
    EXPECT_EQ(*from_int256<48>(i256(32767)), *from_int<48>(32767));
    EXPECT_EQ(from_int256<48>(i256(32768)).error(), FixedError::overflow);
    EXPECT_EQ(*from_int256<48>(i256(-32768)), Fixed48::min());
    EXPECT_EQ(from_int256<48>(i256(-32769)).error(), FixedError::overflow);
    EXPECT_EQ(from_int256<48>(uint256::max() >> 1).error(), FixedError::overflow);     // int256 max
    EXPECT_EQ(from_int256<48>(~(uint256::max() >> 1)).error(), FixedError::overflow);  // int256 min
    EXPECT_EQ(from_int256<48>(uint256{1} << 64).error(), FixedError::overflow);        // no truncation
    EXPECT_EQ(from_int256<48>(-(uint256{1} << 64)).error(), FixedError::overflow);
    EXPECT_EQ(*from_uint256<48>(uint256{100}), *from_int<48>(100));
    EXPECT_EQ(from_uint256<48>(uint256{32768}).error(), FixedError::overflow);
    EXPECT_EQ(from_uint256<48>(uint256::max()).error(), FixedError::overflow);

    const Fixed48 two_and_half = *from_ratio<48>(5, 2);
    EXPECT_EQ(to_int256(two_and_half), i256(3));
    EXPECT_EQ(to_int256(*neg(two_and_half)), i256(-3));
    EXPECT_EQ(to_int256(Fixed48::min()), i256(-32768));
    EXPECT_EQ(*to_uint256(two_and_half), uint256{3});
    EXPECT_EQ(*to_uint256(*from_ratio<48>(-1, 3)), uint256{0});  // rounds to 0, not negative
    EXPECT_EQ(to_uint256(*from_ratio<48>(-2, 3)).error(), FixedError::overflow);
}

TEST(FixedConvertTest, ScaledDecimals) {
    // Micrometres as metres, rounded once.
    EXPECT_EQ(*from_scaled_int256<48>(i256(1'500'000), 1'000'000), *from_ratio<48>(3, 2));
    EXPECT_EQ(*from_scaled_int256<48>(i256(-1), 1'000'000), *from_micrometres<48>(-1));
    EXPECT_EQ(*from_scaled_int256<48>(i256(123'456'789), 1'000'000), *from_micrometres<48>(123'456'789));
    EXPECT_EQ(from_scaled_int256<48>(i256(1), 0).error(), FixedError::division_by_zero);
    EXPECT_EQ(from_scaled_int256<48>(uint256::max() >> 1, 1'000'000).error(), FixedError::overflow);
    EXPECT_EQ(from_scaled_int256<48>(~(uint256::max() >> 1), 3).error(), FixedError::overflow);
    // 10^18-scaled amounts (wei-like) at the edge of the range.
    const uint64_t wad = 1'000'000'000'000'000'000ull;
    EXPECT_EQ(*from_scaled_int256<48>(uint256{32767} * uint256{wad}, wad), *from_int<48>(32767));
    EXPECT_EQ(from_scaled_int256<48>(uint256{32768} * uint256{wad}, wad).error(), FixedError::overflow);
    EXPECT_EQ(*from_scaled_int256<48>(-(uint256{32768} * uint256{wad}), wad), Fixed48::min());

    EXPECT_EQ(to_scaled_int256(*from_ratio<48>(3, 2), 1'000'000), i256(1'500'000));
    EXPECT_EQ(to_scaled_int256(*from_ratio<48>(-3, 2), wad), -uint256{1'500'000'000'000'000'000ull});
    EXPECT_EQ(to_scaled_int256(Fixed48::min(), ~uint64_t{0}), -(uint256{~uint64_t{0}} << 15));
    // Round trips: micrometres -> Fixed48 -> micrometres is the identity over the arena scale.
    swarm::vm::test::SplitMix64 rng(0x636f6e76);
    for (int i = 0; i < 100'000; ++i) {
        const int64_t um = rng.uniform(-30'000'000'000, 30'000'000'000);  // +-30 km
        const auto x = from_scaled_int256<48>(i256(um), 1'000'000);
        ASSERT_TRUE(x);
        ASSERT_EQ(*x, *from_micrometres<48>(um));
        ASSERT_EQ(to_scaled_int256(*x, 1'000'000), i256(um));
    }
}

TEST(FixedConvertTest, RawWordsRoundTrip) {
    for (const int64_t raw : {int64_t{0}, int64_t{1}, int64_t{-1}, std::numeric_limits<int64_t>::max(),
                              std::numeric_limits<int64_t>::min(), int64_t{123456789}}) {
        const auto x = Fixed48::from_raw(raw);
        EXPECT_EQ(to_raw_int256(x), i256(raw));
        EXPECT_EQ(*from_raw_int256<48>(to_raw_int256(x)), x);
    }
    EXPECT_EQ(from_raw_int256<48>(uint256{1} << 63).error(), FixedError::overflow);
    EXPECT_EQ(from_raw_int256<48>(-(uint256{1} << 63) - 1).error(), FixedError::overflow);
    EXPECT_EQ(from_raw_int256<48>(uint256{0, 1, 0, 0}).error(), FixedError::overflow);
}

static_assert((*from_int256<48>(uint256{2})).raw() == 2 * Fixed48::kOneRaw);
