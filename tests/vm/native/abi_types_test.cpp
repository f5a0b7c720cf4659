#include "vm/native/abi_types.hpp"

#include <gtest/gtest.h>

#include <random>

#include "vm/crypto/keccak.hpp"
#include "vm/native/event.hpp"

namespace swarm::vm::native {
namespace {

bytes hex(std::string_view h) {
    return *from_hex(h);
}

std::string word(uint64_t v) {
    std::string s(64, '0');
    static const char* d = "0123456789abcdef";
    for (int i = 0; i < 16; ++i) s[63 - i] = d[(v >> (4 * i)) & 0xf];
    return s;
}

TEST(AbiTypesTest, NamesFollowSolidity) {
    EXPECT_EQ(AbiTraits<uint256>::name(), "uint256");
    EXPECT_EQ(AbiTraits<Int256>::name(), "int256");
    EXPECT_EQ(AbiTraits<uint8_t>::name(), "uint8");
    EXPECT_EQ(AbiTraits<int64_t>::name(), "int64");
    EXPECT_EQ(AbiTraits<Address>::name(), "address");
    EXPECT_EQ(AbiTraits<Hash>::name(), "bytes32");
    EXPECT_EQ(AbiTraits<FixedBytes<4>>::name(), "bytes4");
    EXPECT_EQ(AbiTraits<std::string>::name(), "string");
    EXPECT_EQ((AbiTraits<std::vector<std::array<uint16_t, 3>>>::name()), "uint16[3][]");
    EXPECT_EQ((AbiTraits<std::tuple<bool, std::vector<bytes>>>::name()), "(bool,bytes[])");
}

TEST(AbiTypesTest, EncodesTheSpecExample) {
    // Solidity ABI spec: f(uint256,uint32[],bytes10,bytes) with (0x123, [0x456, 0x789], "1234567890", "Hello, world!").
    FixedBytes<10> b10;
    for (int i = 0; i < 10; ++i) b10.bytes[i] = static_cast<uint8_t>('1' + (i == 9 ? -1 : i));
    const bytes enc =
        abi_encode(uint256{0x123}, std::vector<uint32_t>{0x456, 0x789}, b10, bytes(as_bytes("Hello, world!")));
    const std::string expected = word(0x123) + word(0x80) +
                                 "3132333435363738393000000000000000000000000000000000000000000000" + word(0xe0) +
                                 word(2) + word(0x456) + word(0x789) + word(13) +
                                 "48656c6c6f2c20776f726c642100000000000000000000000000000000000000";
    EXPECT_EQ(to_hex(enc), expected);

    std::tuple<uint256, std::vector<uint32_t>, FixedBytes<10>, bytes> back;
    ASSERT_TRUE(abi_decode(enc, back));
    EXPECT_EQ(std::get<0>(back), uint256{0x123});
    EXPECT_EQ(std::get<1>(back), (std::vector<uint32_t>{0x456, 0x789}));
    EXPECT_EQ(std::get<2>(back), b10);
    EXPECT_EQ(std::get<3>(back), bytes(as_bytes("Hello, world!")));
}

TEST(AbiTypesTest, NestedDynamicArraysRoundTrip) {
    // Spec example g(uint256[][],string[]) with ([[1, 2], [3]], ["one", "two", "three"]).
    const std::vector<std::vector<uint256>> a{{1, 2}, {3}};
    const std::vector<std::string> s{"one", "two", "three"};
    const bytes enc = abi_encode(a, s);
    EXPECT_EQ(enc.size(), 20u * 32u);
    std::tuple<std::vector<std::vector<uint256>>, std::vector<std::string>> back;
    ASSERT_TRUE(abi_decode(enc, back));
    EXPECT_EQ(std::get<0>(back), a);
    EXPECT_EQ(std::get<1>(back), s);
    // The first head word is the offset of the first dynamic argument: 0x40.
    EXPECT_EQ(load_be32(enc.data()), uint256{0x40});
    EXPECT_EQ(load_be32(enc.data() + 32), uint256{0x140});
}

TEST(AbiTypesTest, SignedIntegersAreSignExtended) {
    const bytes enc = abi_encode(int8_t{-1}, Int256::from_int64(-2), int64_t{5});
    EXPECT_EQ(to_hex(enc.substr(0, 32)), std::string(64, 'f'));
    EXPECT_EQ(to_hex(enc.substr(32, 32)), std::string(63, 'f') + "e");
    std::tuple<int8_t, Int256, int64_t> back;
    ASSERT_TRUE(abi_decode(enc, back));
    EXPECT_EQ(std::get<0>(back), -1);
    EXPECT_EQ(std::get<1>(back), Int256::from_int64(-2));
    EXPECT_LT(std::get<1>(back), Int256::from_int64(0));
    EXPECT_EQ(std::get<2>(back), 5);
    EXPECT_EQ(Int256::from_int64(INT64_MIN).bits, -uint256{uint64_t{1} << 63});
}

TEST(AbiTypesTest, RejectsDirtyValuesLikeSolc) {
    std::tuple<Address> a;
    EXPECT_FALSE(abi_decode(hex("01" + std::string(62, '0') + "ff"), a));
    std::tuple<bool> b;
    EXPECT_FALSE(abi_decode(hex(word(2)), b));
    EXPECT_TRUE(abi_decode(hex(word(1)), b));
    std::tuple<uint8_t> u8;
    EXPECT_FALSE(abi_decode(hex(word(256)), u8));
    EXPECT_TRUE(abi_decode(hex(word(255)), u8));
    std::tuple<int8_t> i8;
    EXPECT_FALSE(abi_decode(hex(word(0x80)), i8));  // 128 is not an int8 unless sign-extended
    EXPECT_TRUE(abi_decode(hex(std::string(62, 'f') + "80"), i8));
    EXPECT_EQ(std::get<0>(i8), -128);
    std::tuple<FixedBytes<4>> b4;
    EXPECT_FALSE(abi_decode(hex("12345678" + std::string(54, '0') + "01"), b4));
    EXPECT_TRUE(abi_decode(hex("12345678" + std::string(56, '0')), b4));
}

TEST(AbiTypesTest, RejectsShortDataAndBadOffsets) {
    std::tuple<uint256, uint256> two;
    EXPECT_FALSE(abi_decode(hex(word(1)), two));
    std::tuple<std::string> s;
    EXPECT_FALSE(abi_decode(hex(word(0x20)), s));                       // length missing
    EXPECT_FALSE(abi_decode(hex(word(0x20) + word(33) + word(0)), s));  // content too short
    EXPECT_FALSE(abi_decode(hex(word(0x1000) + word(0)), s));           // offset outside
    std::string huge = std::string(48, '0') + "ffffffffffffffff";
    EXPECT_FALSE(abi_decode(hex(huge + word(0)), s));  // offset beyond 2^32
    std::tuple<std::vector<uint256>> v;
    EXPECT_FALSE(abi_decode(hex(word(0x20) + huge), v));  // length beyond data
    EXPECT_FALSE(abi_decode(hex(word(0x20) + word(3) + word(1) + word(2)), v));
    // Trailing data is ignored, as by solc.
    std::tuple<uint256> one;
    EXPECT_TRUE(abi_decode(hex(word(7) + "abcdef"), one));
}

TEST(AbiTypesTest, AliasedOffsetsAreBoundedByTheWordBudget) {
    // uint256[][] with 64 entries that all point at one 64-element inner array: 4096 words decoded from
    // ~130 words of data. A budget of 1000 words stops it.
    std::string enc = word(0x20) + word(64);
    for (int i = 0; i < 64; ++i) enc += word(64 * 32);
    enc += word(64);
    for (int i = 0; i < 64; ++i) enc += word(i);
    const bytes data = hex(enc);
    std::tuple<std::vector<std::vector<uint256>>> out;
    AbiReader limited(data, 1000);
    EXPECT_FALSE(abi_decode_tuple(limited, 0, out));
    EXPECT_TRUE(limited.budget_exhausted());
    AbiReader unlimited(data);
    ASSERT_TRUE(abi_decode_tuple(unlimited, 0, out));
    EXPECT_EQ(std::get<0>(out).size(), 64u);
    EXPECT_GT(unlimited.words_read(), 4096u);
}

TEST(AbiTypesTest, RandomBytesNeverCrashTheDecoder) {
    std::mt19937_64 rng(7);
    for (int i = 0; i < 3000; ++i) {
        bytes data(rng() % 300, 0);
        for (auto& b : data) b = static_cast<uint8_t>(rng() % 4 == 0 ? rng() : (rng() % 3));
        // Small words make offsets and lengths plausible.
        std::tuple<std::vector<std::string>, bytes, std::tuple<bool, std::vector<uint256>>, std::array<Address, 2>> t;
        AbiReader r(data, 10000);
        (void)abi_decode_tuple(r, 0, t);
        EXPECT_LE(r.words_read(), 10000u);
    }
}

TEST(AbiTypesTest, CallDataIsSelectorThenArguments) {
    const bytes in = abi_encode_call("transfer(address,uint256)", Address{}, uint256{5});
    EXPECT_EQ(to_hex(in), "a9059cbb" + word(0) + word(5));
    EXPECT_EQ(to_hex(abi_encode_call("submitReport(int256,int256,uint8)").substr(0, 4)), "2e63e3a2");
}

TEST(AbiTypesTest, EventTopicsHashNonValueTypes) {
    EXPECT_EQ(indexed_topic(uint256{5}), Hash::from_view(abi_encode(uint256{5})));
    EXPECT_EQ(indexed_topic(std::string("abc")), keccak256(as_bytes("abc")));
    // Arrays are hashed over their padded elements, without length.
    EXPECT_EQ(indexed_topic(std::vector<uint8_t>{1, 2}), keccak256(abi_encode(uint8_t{1}, uint8_t{2})));
}

}  // namespace
}  // namespace swarm::vm::native
