#include "chain/block/block.hpp"

#include <gtest/gtest.h>

#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;

Header sample_header() {
    Header h;
    h.parent_hash.bytes[0] = 0x11;
    h.coinbase.bytes[19] = 0x22;
    h.state_root.bytes[5] = 0x33;
    h.logs_bloom.bytes[100] = 0x44;
    h.difficulty = 2;
    h.number = 7;
    h.gas_limit = 30'000'000;
    h.gas_used = 21'000;
    h.timestamp = 1'700'000'000;
    h.extra_data = bytes(97, 0xab);
    h.nonce[7] = 1;
    h.base_fee_per_gas = 0;
    return h;
}

Transaction signed_tx(TxType type, uint64_t nonce) {
    Transaction tx;
    tx.type = type;
    tx.chain_id = 1337;
    tx.nonce = nonce;
    tx.gas_limit = 21000;
    tx.max_fee_per_gas = 1;
    tx.max_priority_fee_per_gas = 1;
    Address to;
    to.bytes[0] = 0x77;
    tx.to = to;
    tx.value = 5;
    EXPECT_TRUE(sign_transaction(tx, PrivateKey::from_seed("alice")).has_value());
    return tx;
}

TEST(BlockTest, EmptyOmmersHashIsKeccakOfEmptyList) {
    const uint8_t empty_list = 0xc0;
    EXPECT_EQ(kEmptyOmmersHash, keccak256(bytes_view{&empty_list, 1}));
}

TEST(BlockTest, HeaderRoundTripsAndHashesItsEncoding) {
    const Header h = sample_header();
    const bytes enc = encode_header(h);
    auto d = decode_header(enc);
    ASSERT_TRUE(d.has_value()) << to_string(d.error());
    EXPECT_EQ(*d, h);
    EXPECT_EQ(h.hash(), keccak256(enc));
    Header other = h;
    other.timestamp += 1;
    EXPECT_NE(other.hash(), h.hash());
}

TEST(BlockTest, HeaderHasTwentyFields) {
    const bytes enc = encode_header(sample_header());
    auto r = rlp::Reader::open_list(enc);
    ASSERT_TRUE(r.has_value());
    int n = 0;
    while (!r->at_end()) {
        ASSERT_TRUE(r->next().has_value());
        ++n;
    }
    EXPECT_EQ(n, 20);
}

TEST(BlockTest, HeaderDecodeRejectsExtraFieldAndTruncation) {
    const bytes enc = encode_header(sample_header());
    auto item = rlp::decode_single(enc);
    ASSERT_TRUE(item.has_value());
    bytes payload(item->payload);
    payload += rlp::encode_uint(1);
    auto longer = decode_header(rlp::encode_list_payload(payload));
    ASSERT_FALSE(longer.has_value());
    EXPECT_EQ(longer.error(), BlockCodecError::kWrongFieldCount);
    bytes truncated = enc.substr(0, enc.size() - 1);
    EXPECT_FALSE(decode_header(truncated).has_value());
    EXPECT_FALSE(decode_header(bytes{}).has_value());
}

TEST(BlockTest, BlockWithLegacyAndTypedTransactionsRoundTrips) {
    Block b;
    b.header = sample_header();
    b.transactions = {signed_tx(TxType::kLegacy, 0), signed_tx(TxType::kDynamicFee, 1)};
    b.header.transactions_root = transactions_root(b.transactions);
    const bytes enc = encode_block(b);
    auto d = decode_block(enc);
    ASSERT_TRUE(d.has_value()) << to_string(d.error());
    EXPECT_EQ(*d, b);
    EXPECT_EQ(d->hash(), b.header.hash());

    auto body = decode_body(encode_body(BlockBody{b.transactions}));
    ASSERT_TRUE(body.has_value());
    EXPECT_EQ(body->transactions, b.transactions);
}

TEST(BlockTest, BlockDecodeRejectsOmmers) {
    rlp::Encoder e;
    e.begin_list().add_raw(encode_header(sample_header())).begin_list().end_list();
    e.begin_list().add_raw(encode_header(sample_header())).end_list();
    e.begin_list().end_list().end_list();
    auto d = decode_block(std::move(e).finish());
    ASSERT_FALSE(d.has_value());
    EXPECT_EQ(d.error(), BlockCodecError::kNonEmptyOmmers);
}

TEST(BlockTest, BlockDecodeRejectsGarbageTransaction) {
    rlp::Encoder e;
    e.begin_list().add_raw(encode_header(sample_header())).begin_list().add_string(as_bytes("\x02zz")).end_list();
    e.begin_list().end_list().begin_list().end_list().end_list();
    auto d = decode_block(std::move(e).finish());
    ASSERT_FALSE(d.has_value());
    EXPECT_EQ(d.error(), BlockCodecError::kBadTransaction);
}

TEST(BlockTest, ReceiptsRoundTripWithLogs) {
    Receipt a;
    a.type = TxType::kLegacy;
    a.success = true;
    a.cumulative_gas_used = 21000;
    Log log;
    log.address.bytes[0] = 9;
    log.topics.push_back(Hash{});
    log.data = bytes{1, 2, 3};
    a.logs.push_back(log);
    a.bloom = logs_bloom(a.logs);
    Receipt b;
    b.type = TxType::kDynamicFee;
    b.success = false;
    b.cumulative_gas_used = 50000;
    const std::vector<Receipt> receipts{a, b};
    auto d = decode_receipts(encode_receipts(receipts));
    ASSERT_TRUE(d.has_value()) << to_string(d.error());
    EXPECT_EQ(*d, receipts);
    EXPECT_EQ(block_bloom(receipts), a.bloom);
    EXPECT_NE(receipts_root(receipts), kEmptyTrieRoot);
}

TEST(BlockTest, EmptyListsHaveEmptyTrieRoots) {
    EXPECT_EQ(transactions_root({}), kEmptyTrieRoot);
    EXPECT_EQ(receipts_root({}), kEmptyTrieRoot);
    EXPECT_EQ(block_bloom({}), Bloom{});
}

TEST(BlockTest, MutatedEncodingsNeverCrashAndNeverDecodeToTheSameBlockSilently) {
    Block b;
    b.header = sample_header();
    b.transactions = {signed_tx(TxType::kLegacy, 0), signed_tx(TxType::kDynamicFee, 1)};
    const bytes enc = encode_block(b);
    size_t decoded = 0;
    for (size_t i = 0; i < enc.size(); ++i) {
        for (uint8_t flip : {uint8_t{0x01}, uint8_t{0x80}, uint8_t{0xff}}) {
            bytes m = enc;
            m[i] ^= flip;
            auto d = decode_block(m);
            if (d) {
                ++decoded;
                EXPECT_NE(encode_block(*d), enc) << "a changed byte must change the block";
            }
        }
        EXPECT_FALSE(decode_block(enc.substr(0, i)).has_value()) << "truncated at " << i;
    }
    EXPECT_GT(decoded, 0u) << "payload bytes (e.g. in the extra data) still decode";
    auto receipts = decode_receipts(bytes{0xc1, 0x05});
    EXPECT_FALSE(receipts.has_value());
}

}  // namespace
