#include "chain/types/log.hpp"

#include <gtest/gtest.h>

#include "chain/types/receipt.hpp"
#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;

Log sample_log() {
    Log log;
    log.address = *Address::from_hex("0x0f572e5295c57f15886f9b263e2f6d2d6c7b5ec6");
    Hash t;
    t.bytes[31] = 1;
    log.topics = {t, keccak256(as_bytes("Transfer(address,address,uint256)"))};
    log.data = bytes{0xde, 0xad};
    return log;
}

size_t popcount(const Bloom& b) {
    size_t n = 0;
    for (uint8_t x : b.bytes) n += static_cast<size_t>(__builtin_popcount(x));
    return n;
}

TEST(LogTest, EmptyLogsHashIsKeccakOfEmptyList) {
    // keccak256(0xc0), the `logs` of every state-test case without logs.
    EXPECT_EQ(logs_hash({}).hex(), "0x1dcc4de8dec75d7aab85b567b6ccd41ad312451b948a7413f0a142fd40d49347");
}

TEST(LogTest, EncodingIsAddressTopicsData) {
    const Log log = sample_log();
    const bytes enc = encode_log(log);
    auto r = rlp::Reader::open_list(enc);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(*r->read_address(), log.address);
    auto topics = r->read_list();
    ASSERT_TRUE(topics.has_value());
    EXPECT_EQ(*topics->read_hash(), log.topics[0]);
    EXPECT_EQ(*topics->read_hash(), log.topics[1]);
    EXPECT_TRUE(topics->at_end());
    EXPECT_EQ(bytes(*r->read_string()), log.data);
    EXPECT_TRUE(r->finish().has_value());
    const Log logs[] = {log};
    EXPECT_EQ(logs_hash(logs), keccak256(encode_logs(logs)));
    EXPECT_NE(logs_hash(logs), logs_hash({}));
}

TEST(LogTest, BloomSetsAtMostThreeBitsPerItem) {
    Bloom b;
    b.add(as_bytes("hello"));
    EXPECT_GE(popcount(b), 1u);
    EXPECT_LE(popcount(b), 3u);
    EXPECT_TRUE(b.may_contain(as_bytes("hello")));
    Bloom empty;
    EXPECT_FALSE(empty.may_contain(as_bytes("hello")));
}

TEST(LogTest, BloomMatchesYellowPaperBitOrder) {
    // keccak256 of the 20-byte zero address starts 5380c7b7ae81a58eb98d...; its bit indexes are
    // 0x5380 & 2047 = 896, 0xc7b7 & 2047 = 1975, 0xae81 & 2047 = 1665, each counted from the low end of the
    // big-endian 2048-bit filter.
    const Hash h = keccak256(Address{}.view());
    ASSERT_EQ(to_hex(bytes_view{h.data(), 6}), "5380c7b7ae81");
    Bloom b;
    b.add(Address{}.view());
    for (unsigned bit : {896u, 1975u, 1665u}) EXPECT_NE(b.bytes[255 - bit / 8] & (1u << (bit % 8)), 0u) << bit;
    EXPECT_EQ(popcount(b), 3u);
}

TEST(LogTest, LogsBloomCoversAddressAndTopics) {
    const Log logs[] = {sample_log()};
    const Bloom b = logs_bloom(logs);
    EXPECT_TRUE(b.may_contain(logs[0].address.view()));
    EXPECT_TRUE(b.may_contain(logs[0].topics[0].view()));
    EXPECT_TRUE(b.may_contain(logs[0].topics[1].view()));
    Bloom sum;
    sum |= b;
    EXPECT_EQ(sum, b);
}

TEST(ReceiptTest, TypedReceiptsCarryTheTypeByte) {
    Receipt r;
    r.success = true;
    r.cumulative_gas_used = 21000;
    r.logs = {sample_log()};
    r.bloom = logs_bloom(r.logs);
    const bytes legacy = encode_receipt(r);
    EXPECT_GE(legacy[0], 0xc0);
    r.type = TxType::kDynamicFee;
    const bytes typed = encode_receipt(r);
    EXPECT_EQ(typed[0], 0x02);
    EXPECT_EQ(typed.substr(1), legacy);
    auto reader = rlp::Reader::open_list(legacy);
    ASSERT_TRUE(reader.has_value());
    EXPECT_EQ(*reader->read_uint64(), 1u);
    EXPECT_EQ(*reader->read_uint64(), 21000u);
    EXPECT_EQ(reader->read_string()->size(), 256u);
}

}  // namespace
