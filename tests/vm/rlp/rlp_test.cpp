#include "vm/rlp/rlp.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

using namespace swarm;
using namespace swarm::rlp;
using nlohmann::json;

namespace {

const std::string kRlpTests = std::string(SWARM_FIXTURES_DIR) + "/ethereum-tests/RLPTests";

json load(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << path;
    return json::parse(in);
}

bytes hex(std::string_view s) {
    auto b = from_hex(s);
    EXPECT_TRUE(b) << s;
    return b.value_or(bytes{});
}

/// Big-endian bytes without leading zeros of a decimal number of any size.
bytes decimal_to_be(std::string_view dec) {
    bytes le;  // little-endian while accumulating
    for (const char c : dec) {
        unsigned carry = static_cast<unsigned>(c - '0');
        for (auto& b : le) {
            const unsigned v = b * 10u + carry;
            b = static_cast<uint8_t>(v);
            carry = v >> 8;
        }
        while (carry != 0) {
            le.push_back(static_cast<uint8_t>(carry));
            carry >>= 8;
        }
    }
    while (!le.empty() && le.back() == 0) le.pop_back();
    return bytes(le.rbegin(), le.rend());
}

/// Encodes a fixture's "in" value: strings, "#<decimal>" big integers, JSON integers, nested lists.
void encode_json(Encoder& e, const json& v) {
    if (v.is_array()) {
        e.begin_list();
        for (const auto& x : v) encode_json(e, x);
        e.end_list();
    } else if (v.is_number_unsigned() || v.is_number_integer()) {
        e.add_uint(v.get<uint64_t>());
    } else {
        const std::string s = v.get<std::string>();
        if (!s.empty() && s[0] == '#')
            e.add_string(decimal_to_be(std::string_view(s).substr(1)));
        else
            e.add_string(as_bytes(s));
    }
}

/// True when the decoded item has the structure and content of the fixture's "in" value.
bool matches(const Item& item, const json& v) {
    if (v.is_array()) {
        if (!item.is_list) return false;
        Reader r(item.payload);
        for (const auto& x : v) {
            auto next = r.next();
            if (!next || !matches(*next, x)) return false;
        }
        return r.at_end();
    }
    if (item.is_list) return false;
    if (v.is_number_unsigned() || v.is_number_integer()) {
        auto n = parse_uint64(item.payload);
        return n && *n == v.get<uint64_t>();
    }
    const std::string s = v.get<std::string>();
    if (!s.empty() && s[0] == '#') return bytes(item.payload) == decimal_to_be(std::string_view(s).substr(1));
    return bytes(item.payload) == bytes(as_bytes(s));
}

/// Re-encodes a decoded item from its parts (a canonical decoder makes this the identity).
bytes reencode(const Item& item) {
    if (!item.is_list) return encode_string(item.payload);
    bytes payload;
    Reader r(item.payload);
    while (!r.at_end()) payload += reencode(r.next().value());
    return encode_list_payload(payload);
}

RlpError error_of(std::string_view h) {
    const auto r = validate(hex(h));
    EXPECT_FALSE(r) << h;
    return r ? RlpError::kEndOfList : r.error();
}

}  // namespace

TEST(RlpFixtureTest, ValidCasesEncodeAndDecode) {
    const json cases = load(kRlpTests + "/rlptest.json");
    ASSERT_GE(cases.size(), 20u);
    for (const auto& [name, c] : cases.items()) {
        const bytes expected = hex(c["out"].get<std::string>());
        Encoder e;
        encode_json(e, c["in"]);
        EXPECT_EQ(to_hex(e.data()), to_hex(expected)) << name;

        const auto item = validate(expected);
        ASSERT_TRUE(item) << name << ": " << to_string(item.error());
        EXPECT_TRUE(matches(*item, c["in"])) << name;
        EXPECT_EQ(reencode(*item), expected) << name;
    }
}

TEST(RlpFixtureTest, InvalidCasesAreRejected) {
    const json cases = load(kRlpTests + "/invalidRLPTest.json");
    ASSERT_GE(cases.size(), 20u);
    for (const auto& [name, c] : cases.items()) {
        ASSERT_EQ(c["in"], "INVALID") << name;
        const auto out = from_hex(c["out"].get<std::string>());
        ASSERT_TRUE(out) << name;
        EXPECT_FALSE(validate(*out)) << name;
    }
}

TEST(RlpFixtureTest, RandomCasesDecode) {
    size_t count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(kRlpTests + "/RandomRLPTests")) {
        const json cases = load(entry.path().string());
        for (const auto& [name, c] : cases.items()) {
            const bytes out = hex(c["out"].get<std::string>());
            const auto item = validate(out);
            ASSERT_TRUE(item) << name;
            EXPECT_EQ(reencode(*item), out) << name;
            ++count;
        }
    }
    EXPECT_GE(count, 1u);
}

TEST(RlpEncodeTest, StringsAndIntegers) {
    EXPECT_EQ(to_hex(encode_string({})), "80");
    EXPECT_EQ(to_hex(encode_string(hex("00"))), "00");
    EXPECT_EQ(to_hex(encode_string(hex("7f"))), "7f");
    EXPECT_EQ(to_hex(encode_string(hex("80"))), "8180");
    EXPECT_EQ(encode_string(bytes(55, 'a')).substr(0, 1), hex("b7"));
    EXPECT_EQ(encode_string(bytes(56, 'a')).substr(0, 2), hex("b838"));
    EXPECT_EQ(encode_string(bytes(256, 'a')).substr(0, 3), hex("b90100"));
    EXPECT_EQ(to_hex(encode_uint(uint64_t{0})), "80");
    EXPECT_EQ(to_hex(encode_uint(uint64_t{127})), "7f");
    EXPECT_EQ(to_hex(encode_uint(uint64_t{128})), "8180");
    EXPECT_EQ(to_hex(encode_uint(uint64_t{0x0400})), "820400");
    EXPECT_EQ(to_hex(encode_uint(~uint64_t{0})), "88ffffffffffffffff");
    EXPECT_EQ(to_hex(encode_uint(uint256{})), "80");
    EXPECT_EQ(to_hex(encode_uint(uint256{5})), "05");
    EXPECT_EQ(to_hex(encode_uint(uint256{0, 1, 0, 0})), "89010000000000000000");
    EXPECT_EQ(to_hex(encode_uint(uint256::max())), "a0" + std::string(64, 'f'));
}

TEST(RlpEncodeTest, NestedListsAndLongListHeaders) {
    Encoder e;
    e.begin_list().begin_list().end_list().begin_list().begin_list().end_list().end_list().end_list();
    EXPECT_EQ(to_hex(e.data()), "c3c0c1c0");
    Encoder big;
    big.begin_list();
    for (int i = 0; i < 100; ++i) big.add_uint(uint64_t{1000});
    big.end_list();
    EXPECT_EQ(big.open_lists(), 0u);
    const bytes out = std::move(big).finish();
    EXPECT_EQ(out.substr(0, 3), hex("f9012c"));  // 100 * 3 = 300 payload bytes
    EXPECT_EQ(out.size(), 303u);
    EXPECT_EQ(encode_list_payload(hex("8203e8")), hex("c38203e8"));
    Encoder raw;
    raw.begin_list().add_raw(hex("c0")).add_string(as_bytes("dog")).end_list();
    EXPECT_EQ(to_hex(raw.data()), "c5c083646f67");
}

TEST(RlpDecodeTest, NamedErrors) {
    EXPECT_EQ(error_of(""), RlpError::kTruncated);
    EXPECT_EQ(error_of("83646f"), RlpError::kTruncated);
    EXPECT_EQ(error_of("b8"), RlpError::kTruncated);
    EXPECT_EQ(error_of("8100"), RlpError::kNonCanonicalSingleByte);
    EXPECT_EQ(error_of("817f"), RlpError::kNonCanonicalSingleByte);
    EXPECT_EQ(error_of("b800"), RlpError::kLeadingZeroLength);
    EXPECT_EQ(error_of("f90000"), RlpError::kLeadingZeroLength);
    EXPECT_EQ(error_of("b801ff"), RlpError::kNonCanonicalLongForm);
    EXPECT_EQ(error_of("f803112233"), RlpError::kNonCanonicalLongForm);
    EXPECT_EQ(error_of("0102"), RlpError::kTrailingBytes);
    EXPECT_EQ(error_of("c0c0"), RlpError::kTrailingBytes);
    EXPECT_EQ(error_of("c383646f"), RlpError::kOversizedLength);  // a 3-byte string in a 3-byte list
    EXPECT_EQ(error_of("bf0f000000000000021111"), RlpError::kTruncated);
    EXPECT_EQ(error_of("ffffffffffffffffff00"), RlpError::kTruncated);
    // Deep nesting: 200 single-element lists.
    bytes deep;
    for (int i = 0; i < 200; ++i) deep = encode_list_payload(deep);
    EXPECT_TRUE(validate(deep, 200));
    const auto too_deep = validate(deep);
    ASSERT_FALSE(too_deep);
    EXPECT_EQ(too_deep.error(), RlpError::kTooDeep);
    for (const auto e : {RlpError::kTruncated, RlpError::kTooDeep, RlpError::kEndOfList})
        EXPECT_FALSE(to_string(e).empty());
}

TEST(RlpDecodeTest, IntegersAreCanonical) {
    EXPECT_EQ(parse_uint64({}).value(), 0u);
    EXPECT_EQ(parse_uint64(hex("0400")).value(), 0x400u);
    EXPECT_EQ(parse_uint64(hex("00")).error(), RlpError::kLeadingZeroInteger);
    EXPECT_EQ(parse_uint64(hex("0001")).error(), RlpError::kLeadingZeroInteger);
    EXPECT_EQ(parse_uint64(hex("010000000000000000")).error(), RlpError::kIntegerOverflow);
    EXPECT_EQ(parse_uint256(hex("ff" + std::string(62, '0'))).value(), uint256(0, 0, 0, 0xff00000000000000ULL));
    EXPECT_EQ(parse_uint256(hex("01" + std::string(64, '0'))).error(), RlpError::kIntegerOverflow);
    EXPECT_EQ(parse_uint256(hex("0001")).error(), RlpError::kLeadingZeroInteger);
}

TEST(RlpDecodeTest, ReaderWalksATransactionShapedList) {
    Encoder e;
    const Address to = Address::from_hex("0x13978aee95f38490e9769c39b2773ed763d9cd5f").value();
    e.begin_list().add_uint(uint64_t{9}).add_uint(uint256(0, 0, 1, 0)).add_string(to).begin_list();
    e.add_string(as_bytes("x")).end_list().end_list();
    const bytes enc = std::move(e).finish();

    auto r = Reader::open_list(enc);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->read_uint64().value(), 9u);
    EXPECT_EQ(r->read_uint64().error(), RlpError::kIntegerOverflow);  // failed reads do not consume
    EXPECT_EQ(r->read_uint256().value(), uint256(0, 0, 1, 0));
    EXPECT_EQ(r->read_hash().error(), RlpError::kWrongSize);
    EXPECT_EQ(r->read_list().error(), RlpError::kExpectedList);
    EXPECT_EQ(r->read_address().value(), to);
    EXPECT_EQ(r->read_string().error(), RlpError::kExpectedString);
    EXPECT_EQ(r->finish().error(), RlpError::kTrailingBytes);
    auto inner = r->read_list();
    ASSERT_TRUE(inner);
    EXPECT_EQ(bytes(inner->read_string().value()), bytes(as_bytes("x")));
    EXPECT_TRUE(inner->finish());
    EXPECT_EQ(inner->next().error(), RlpError::kEndOfList);
    EXPECT_TRUE(r->finish());
    EXPECT_EQ(Reader::open_list(hex("80")).error(), RlpError::kExpectedList);
    EXPECT_EQ(Reader::open_list(hex("c0c0")).error(), RlpError::kTrailingBytes);

    bytes_view stream = enc;
    stream = stream.substr(0, enc.size());
    bytes twice = enc + enc;
    bytes_view s2 = twice;
    EXPECT_TRUE(decode_item(s2));
    EXPECT_EQ(s2.size(), enc.size());
    EXPECT_EQ(decode_single(twice).error(), RlpError::kTrailingBytes);
}

TEST(RlpDecodeTest, ReaderCapsDepth) {
    bytes deep;
    for (size_t i = 0; i < kMaxDepth + 5; ++i) deep = encode_list_payload(deep);
    auto r = Reader::open_list(deep);
    ASSERT_TRUE(r);
    size_t levels = 1;
    Result<Reader, RlpError> cur = *r;
    while (true) {
        auto next = cur->read_list();
        if (!next) {
            EXPECT_EQ(next.error(), RlpError::kTooDeep);
            break;
        }
        cur = next;
        ++levels;
    }
    EXPECT_EQ(levels, kMaxDepth);
}

// decode(encode(x)) == x over random nested structures (seeded, so the test is reproducible).
TEST(RlpRoundTripTest, RandomStructures) {
    std::mt19937_64 rng(20240601);
    for (int round = 0; round < 300; ++round) {
        // A random item list of strings, integers and nested lists, recorded as the expected re-encoding.
        std::function<void(Encoder&, int)> build = [&](Encoder& e, int depth) {
            const int n = static_cast<int>(rng() % 6);
            for (int i = 0; i < n; ++i) {
                switch (rng() % 4) {
                    case 0: {
                        bytes s(rng() % 70, 0);
                        for (auto& b : s) b = static_cast<uint8_t>(rng());
                        e.add_string(s);
                        break;
                    }
                    case 1:
                        e.add_uint(rng() >> (rng() % 64));
                        break;
                    case 2:
                        e.add_uint(uint256(rng(), rng(), rng(), rng() >> (rng() % 64)));
                        break;
                    default:
                        if (depth < 6) {
                            e.begin_list();
                            build(e, depth + 1);
                            e.end_list();
                        }
                }
            }
        };
        Encoder e;
        e.begin_list();
        build(e, 0);
        e.end_list();
        const bytes enc = std::move(e).finish();
        const auto item = validate(enc);
        ASSERT_TRUE(item) << to_hex(enc);
        EXPECT_EQ(reencode(*item), enc);
    }
}
