#include <gtest/gtest.h>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"

using namespace swarm;

TEST(BytesTest, HexRoundTrips) {
    const auto b = from_hex("0x00ff10Ab");
    ASSERT_TRUE(b);
    EXPECT_EQ(to_hex(*b), "00ff10ab");
    EXPECT_FALSE(from_hex("0x1"));
    EXPECT_FALSE(from_hex("zz"));
}

TEST(BytesTest, AddressParsesExactLength) {
    EXPECT_TRUE(Address::from_hex("0x000000000000000000000000000000000000dead"));
    EXPECT_FALSE(Address::from_hex("0xdead"));
}
