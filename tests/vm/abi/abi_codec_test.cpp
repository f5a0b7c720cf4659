// Encoding and strict decoding: value checks, every class of malformed input (truncation, bad offsets,
// oversized lengths, dirty bits, aliasing bombs), canonical mode, and random corruption of valid encodings.

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "tests/vm/abi/abi_test_util.hpp"
#include "vm/abi/codec.hpp"

using namespace swarm;
using namespace swarm::vm;
using swarm::vm::test::hex;
using swarm::vm::test::type;

namespace {

bytes word(const uint256& v) { return to_be_bytes(v); }

bytes cat(std::initializer_list<bytes> parts) {
    bytes out;
    for (const auto& p : parts) out += p;
    return out;
}

AbiError decode_error(std::string_view t, const bytes& data, const AbiDecodeOptions& options = {}) {
    const std::vector<AbiType> types{type(t)};
    auto r = abi_decode(types, data, options);
    EXPECT_FALSE(r) << t << " decoded from " << to_hex(data);
    return r ? AbiError::bad_type : r.error();
}

AbiError encode_error(std::string_view t, const AbiValue& v) {
    const std::vector<AbiType> types{type(t)};
    const std::vector<AbiValue> values{v};
    auto r = abi_encode(types, values);
    EXPECT_FALSE(r) << t;
    return r ? AbiError::bad_type : r.error();
}

uint256 minus(uint64_t v) { return -uint256{v}; }

}  // namespace

TEST(AbiCodecTest, EncodesTheSpecExample) {
    // ABI spec, "Examples": f(uint256,uint32[],bytes10,bytes) with (0x123, [0x456, 0x789], "1234567890",
    // "Hello, world!").
    const std::vector<AbiType> types{type("uint256"), type("uint32[]"), type("bytes10"), type("bytes")};
    const std::vector<AbiValue> values{
        AbiValue::of_uint(0x123),
        AbiValue::of_list({AbiValue::of_uint(0x456), AbiValue::of_uint(0x789)}),
        AbiValue::of_bytes(as_bytes("1234567890")),
        AbiValue::of_bytes(as_bytes("Hello, world!")),
    };
    const auto enc = abi_encode(types, values);
    ASSERT_TRUE(enc);
    EXPECT_EQ(to_hex(*enc),
              "0000000000000000000000000000000000000000000000000000000000000123"
              "0000000000000000000000000000000000000000000000000000000000000080"
              "3132333435363738393000000000000000000000000000000000000000000000"
              "00000000000000000000000000000000000000000000000000000000000000e0"
              "0000000000000000000000000000000000000000000000000000000000000002"
              "0000000000000000000000000000000000000000000000000000000000000456"
              "0000000000000000000000000000000000000000000000000000000000000789"
              "000000000000000000000000000000000000000000000000000000000000000d"
              "48656c6c6f2c20776f726c642100000000000000000000000000000000000000");
    const auto dec = abi_decode(types, *enc, {.canonical = true});
    ASSERT_TRUE(dec);
    EXPECT_EQ(*dec, values);
}

TEST(AbiCodecTest, RejectsValuesThatDoNotFitTheirTypes) {
    EXPECT_EQ(encode_error("uint8", AbiValue::of_uint(256)), AbiError::value_out_of_range);
    EXPECT_EQ(encode_error("uint248", AbiValue::of_uint(uint256{1} << 248)), AbiError::value_out_of_range);
    EXPECT_EQ(encode_error("int8", AbiValue::of_uint(128)), AbiError::value_out_of_range);
    EXPECT_EQ(encode_error("int8", AbiValue::of_int(-129)), AbiError::value_out_of_range);
    EXPECT_EQ(encode_error("int8", AbiValue::of_uint(255)), AbiError::value_out_of_range);  // not sign-extended
    EXPECT_EQ(encode_error("uint256", AbiValue::of_bool(true)), AbiError::value_mismatch);
    EXPECT_EQ(encode_error("bool", AbiValue::of_uint(1)), AbiError::value_mismatch);
    EXPECT_EQ(encode_error("address", AbiValue::of_uint(1)), AbiError::value_mismatch);
    EXPECT_EQ(encode_error("string", AbiValue::of_bytes(as_bytes("x"))), AbiError::value_mismatch);
    EXPECT_EQ(encode_error("bytes", AbiValue::of_string("x")), AbiError::value_mismatch);
    EXPECT_EQ(encode_error("bytes4", AbiValue::of_bytes(hex("0x010203"))), AbiError::wrong_length);
    EXPECT_EQ(encode_error("bytes4", AbiValue::of_bytes(hex("0x0102030405"))), AbiError::wrong_length);
    EXPECT_EQ(encode_error("uint8[2]", AbiValue::of_list({AbiValue::of_uint(1)})), AbiError::wrong_length);
    EXPECT_EQ(encode_error("string[2]", AbiValue::of_list({AbiValue::of_string("a")})), AbiError::wrong_length);
    EXPECT_EQ(encode_error("(uint8,bool)", AbiValue::of_list({AbiValue::of_uint(1)})), AbiError::wrong_length);
    EXPECT_EQ(encode_error("uint8[]", AbiValue::of_uint(1)), AbiError::value_mismatch);
    EXPECT_EQ(encode_error("uint8[]", AbiValue::of_list({AbiValue::of_uint(300)})), AbiError::value_out_of_range);
    const std::vector<AbiType> two{type("uint8"), type("uint8")};
    const std::vector<AbiValue> one{AbiValue::of_uint(1)};
    EXPECT_EQ(abi_encode(two, one).error(), AbiError::too_many_values);
    // Boundaries that do fit.
    const std::vector<AbiType> ints{type("int8"), type("int8"), type("uint8"), type("int256")};
    const std::vector<AbiValue> edge{AbiValue::of_int(-128), AbiValue::of_int(127), AbiValue::of_uint(255),
                                     AbiValue::of_uint(uint256{1} << 255)};
    EXPECT_TRUE(abi_encode(ints, edge));
}

TEST(AbiCodecTest, RejectsTruncatedData) {
    EXPECT_EQ(decode_error("uint256", bytes(31, 0)), AbiError::truncated);
    EXPECT_EQ(decode_error("uint256[3]", bytes(95, 0)), AbiError::truncated);
    EXPECT_EQ(decode_error("(uint256,bool)", bytes(63, 0)), AbiError::truncated);
    EXPECT_EQ(decode_error("string", bytes{}), AbiError::truncated);
    // An offset to a tail that has no length word.
    EXPECT_EQ(decode_error("string", word(32)), AbiError::bad_offset);
    // A length longer than what follows.
    EXPECT_EQ(decode_error("string", cat({word(32), word(5), hex("0x68656c6c")})), AbiError::length_too_large);
    EXPECT_EQ(decode_error("uint256[]", cat({word(32), word(2), word(1)})), AbiError::length_too_large);
    // A static array inside a dynamic one whose elements run past the end.
    EXPECT_EQ(decode_error("uint256[2][]", cat({word(32), word(1), word(1)})), AbiError::length_too_large);
}

TEST(AbiCodecTest, RejectsBadOffsets) {
    const bytes tail = cat({word(1), hex("0x61" + std::string(62, '0'))});
    EXPECT_TRUE(abi_decode(std::vector<AbiType>{type("string")}, cat({word(32), tail})));
    EXPECT_EQ(decode_error("string", cat({word(33), tail, bytes(1, 0)})), AbiError::bad_offset);     // misaligned
    EXPECT_EQ(decode_error("string", cat({word(96), tail})), AbiError::bad_offset);                  // past the end
    EXPECT_EQ(decode_error("string", cat({word(uint256{1} << 64), tail})), AbiError::bad_offset);    // huge
    EXPECT_EQ(decode_error("string", cat({word(uint256::max()), tail})), AbiError::bad_offset);
    EXPECT_EQ(decode_error("string", cat({word(uint256::max() - 31), tail})), AbiError::bad_offset);  // wraps
    // Offsets inside a nested sequence are relative to that sequence and checked against the data end.
    EXPECT_EQ(decode_error("string[]", cat({word(32), word(1), word(1u << 20)})), AbiError::bad_offset);
    // An offset may point back into the heads, as solc allows: here at itself, read as a length of 0.
    const auto back = abi_decode(std::vector<AbiType>{type("uint256[]")}, word(0));
    ASSERT_TRUE(back);
    EXPECT_EQ((*back)[0], AbiValue::of_list({}));
}

TEST(AbiCodecTest, RejectsDirtyBits) {
    EXPECT_EQ(decode_error("uint8", word(0x100)), AbiError::dirty_bits);
    EXPECT_EQ(decode_error("uint32", word(uint256{1} << 255)), AbiError::dirty_bits);
    EXPECT_EQ(decode_error("int8", word(0x80)), AbiError::dirty_bits);              // 128 is not an int8
    EXPECT_EQ(decode_error("int8", word(minus(0x81))), AbiError::dirty_bits);  // 0xff..ff7f: high bits set, sign bit clear
    EXPECT_EQ(decode_error("int16", word(uint256{1} << 200)), AbiError::dirty_bits);
    EXPECT_EQ(decode_error("address", word(uint256{1} << 160)), AbiError::dirty_bits);
    EXPECT_EQ(decode_error("bool", word(2)), AbiError::dirty_bits);
    EXPECT_EQ(decode_error("bytes4", word(1)), AbiError::dirty_bits);  // padding is the low bytes
    EXPECT_EQ(decode_error("uint8[]", cat({word(32), word(1), word(0x1ff)})), AbiError::dirty_bits);
    // The clean forms decode.
    const std::vector<AbiType> ts{type("int8"), type("int8"), type("bool"), type("bytes4"), type("uint8")};
    auto ok = abi_decode(ts, cat({word(minus(128)), word(127), word(1), word(uint256{0xdeadbeef} << 224), word(255)}));
    ASSERT_TRUE(ok);
    EXPECT_EQ((*ok)[0], AbiValue::of_int(-128));
    EXPECT_EQ((*ok)[2], AbiValue::of_bool(true));
    EXPECT_EQ((*ok)[3], AbiValue::of_bytes(hex("0xdeadbeef")));
}

TEST(AbiCodecTest, LengthsCannotRequestHugeAllocations) {
    // A 96-byte input declaring 2^60 elements, 2^255 bytes, or 2^64 - 1 strings.
    EXPECT_EQ(decode_error("uint256[]", cat({word(32), word(uint256{1} << 60), word(0)})), AbiError::length_too_large);
    EXPECT_EQ(decode_error("bytes", cat({word(32), word(uint256{1} << 255), word(0)})), AbiError::length_too_large);
    EXPECT_EQ(decode_error("string[]", cat({word(32), word(~uint64_t{0}), word(0)})), AbiError::length_too_large);
    // Elements of a static-array element type need their full size each.
    EXPECT_EQ(decode_error("uint256[1000][]", cat({word(32), word(2), bytes(32 * 1500, 0)})), AbiError::length_too_large);
}

TEST(AbiCodecTest, AliasingBombIsBounded) {
    // uint256[][][][][][]: every level has 16 elements whose offsets all point at one shared child, so a
    // ~3.6 KB input would decode to 16^6 = 16.7 million words. The decoder's budget stops it early.
    constexpr int kFan = 16, kDepth = 6;
    bytes enc = cat({word(kFan), bytes(32 * kFan, 0)});  // the innermost uint256[]: 16 zeros
    std::string t = "uint256[]";
    for (int level = 1; level < kDepth; ++level) {
        bytes outer = word(kFan);
        for (int i = 0; i < kFan; ++i) outer += word(32 * kFan);  // every element -> the one child after the heads
        enc = outer + enc;
        t += "[]";
    }
    enc = word(32) + enc;
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(decode_error(t, enc), AbiError::too_large);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
    // With a small fan-out the same shape is legal and decodes.
    bytes small = cat({word(32), word(2), word(64), word(64), word(1), word(7)});
    auto ok = abi_decode(std::vector<AbiType>{type("uint256[][]")}, small);
    ASSERT_TRUE(ok);
    const auto inner = AbiValue::of_list({AbiValue::of_uint(7)});
    EXPECT_EQ((*ok)[0], AbiValue::of_list({inner, inner}));
}

TEST(AbiCodecTest, CanonicalModeRejectsTrailingDataAndDirtyPadding) {
    const std::vector<AbiType> ts{type("string")};
    const bytes good = cat({word(32), word(1), hex("0x61" + std::string(62, '0'))});
    EXPECT_TRUE(abi_decode(ts, good, {.canonical = true}));
    const bytes trailing = good + bytes(32, 0);
    EXPECT_TRUE(abi_decode(ts, trailing));
    EXPECT_EQ(abi_decode(ts, trailing, {.canonical = true}).error(), AbiError::non_canonical);
    bytes dirty = good;
    dirty.back() = 1;  // padding after the one content byte
    EXPECT_TRUE(abi_decode(ts, dirty));
    EXPECT_EQ(abi_decode(ts, dirty, {.canonical = true}).error(), AbiError::non_canonical);
    // A tail at an unusual (but valid) offset is accepted by default only.
    const bytes moved = cat({word(64), word(0), word(1), hex("0x61" + std::string(62, '0'))});
    EXPECT_TRUE(abi_decode(ts, moved));
    EXPECT_EQ(abi_decode(ts, moved, {.canonical = true}).error(), AbiError::non_canonical);
}

TEST(AbiCodecTest, TypesAtTheDepthLimitEncodeAndDecode) {
    std::string t = "uint8";
    for (unsigned i = 0; i < kAbiMaxTypeDepth; ++i) t += "[]";
    const std::vector<AbiType> types{type(t)};
    AbiValue v = AbiValue::of_list({AbiValue::of_uint(5)});
    for (unsigned i = 1; i < kAbiMaxTypeDepth; ++i) v = AbiValue::of_list({v});
    const std::vector<AbiValue> values{v};
    const auto enc = abi_encode(types, values);
    ASSERT_TRUE(enc);
    const auto dec = abi_decode(types, *enc, {.canonical = true});
    ASSERT_TRUE(dec);
    EXPECT_EQ((*dec)[0], v);
    // One level deeper is refused by every entry point, factories included.
    const std::vector<AbiType> deeper{AbiType::dynamic_array(types[0])};
    EXPECT_EQ(abi_encode(deeper, std::vector<AbiValue>{AbiValue::of_list({})}).error(), AbiError::type_too_deep);
    EXPECT_EQ(abi_decode(deeper, *enc).error(), AbiError::type_too_deep);
}

TEST(AbiCodecTest, WordsForTopics) {
    const auto w = abi_encode_word(type("int16"), AbiValue::of_int(-2));
    ASSERT_TRUE(w);
    EXPECT_EQ(w->hex(), "0xfffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffe");
    EXPECT_EQ(*abi_decode_word(type("int16"), *w), AbiValue::of_int(-2));
    EXPECT_EQ(abi_decode_word(type("uint16"), *w).error(), AbiError::dirty_bits);
    EXPECT_EQ(abi_encode_word(type("string"), AbiValue::of_string("x")).error(), AbiError::value_mismatch);
    EXPECT_EQ(abi_encode_word(type("uint8[2]"), AbiValue::of_list({})).error(), AbiError::value_mismatch);
}

TEST(AbiCodecTest, RandomCorruptionNeverCrashesAndCanonicalResultsRoundTrip) {
    const auto v = swarm::vm::test::vectors("ethers_vectors.json");
    uint64_t state = 0x616269;
    auto next = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return state >> 33;
    };
    size_t decoded = 0, rejected = 0;
    for (const auto& c : v["encodings"]) {
        std::vector<AbiType> types;
        for (const auto& t : c["types"]) types.push_back(type(t.get<std::string>()));
        const bytes original = hex(c["encoded"].get<std::string>());
        for (int i = 0; i < 3000; ++i) {
            bytes data = original;
            switch (next() % 4) {
                case 0:  // flip one byte
                    if (!data.empty()) data[next() % data.size()] ^= static_cast<uint8_t>(1 + next() % 255);
                    break;
                case 1:  // truncate
                    data.resize(data.empty() ? 0 : next() % data.size());
                    break;
                case 2:  // overwrite a word with a small or huge number
                    if (data.size() >= 32) {
                        const size_t at = (next() % (data.size() / 32)) * 32;
                        const uint256 val = next() % 2 ? uint256{next() % 512} : uint256::max() - next() % 64;
                        store_be(data.data() + at, val);
                    }
                    break;
                default:  // append garbage
                    data.append(static_cast<size_t>(next() % 64), static_cast<uint8_t>(next()));
            }
            const auto r = abi_decode(types, data, {.canonical = true});
            if (!r) {
                ++rejected;
                continue;
            }
            ++decoded;
            const auto again = abi_encode(types, *r);
            ASSERT_TRUE(again);
            ASSERT_EQ(*again, data);
        }
    }
    EXPECT_GT(decoded, 0u);
    EXPECT_GT(rejected, 0u);
}
