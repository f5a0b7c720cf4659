#include "chain/p2p/messages.hpp"

#include <gtest/gtest.h>

#include <random>

#include "chain/p2p/seen_cache.hpp"
#include "vm/rlp/rlp.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain::p2p;

Hash hash_of(uint8_t b) {
    Hash h;
    h.bytes.fill(b);
    return h;
}

std::vector<Message> samples() {
    Hello hello;
    hello.chain_id = 1337;
    hello.genesis_hash = hash_of(1);
    hello.head_number = 42;
    hello.head_hash = hash_of(2);
    hello.total_difficulty = uint256{85};
    hello.node_id = hash_of(3);
    hello.listen_port = 30303;
    return {hello,
            Disconnect{DisconnectReason::kWrongGenesis, "wrong genesis"},
            Ping{7},
            Pong{0},
            Transactions{{bytes{0x02, 0xc0}, bytes(300, 0xab), bytes{}}},
            Transactions{},
            NewBlock{bytes(1000, 0xcd), 9, uint256{0, 0, 0, 1}},
            GetBlocks{1, 128},
            Blocks{{bytes{0xc1, 0x80}, bytes(70, 0x11)}}};
}

TEST(MessagesTest, FramesRoundTrip) {
    for (const Message& m : samples()) {
        const bytes frame = encode_frame(m);
        ASSERT_GE(frame.size(), kFrameHeaderSize);
        const uint32_t len = (uint32_t{frame[0]} << 24) | (uint32_t{frame[1]} << 16) | (uint32_t{frame[2]} << 8) |
                             uint32_t{frame[3]};
        EXPECT_EQ(len + 4u, frame.size());
        EXPECT_EQ(frame[4], static_cast<uint8_t>(type_of(m)));
        auto back = decode_frame(frame);
        ASSERT_TRUE(back.has_value()) << to_string(type_of(m)) << ": " << to_string(back.error());
        EXPECT_EQ(*back, m);
        // The payload is one RLP item.
        EXPECT_TRUE(rlp::validate(bytes_view(frame).substr(kFrameHeaderSize)).has_value());
    }
}

TEST(MessagesTest, FrameLengthLimits) {
    const bytes zero{0, 0, 0, 0};
    EXPECT_EQ(parse_frame_length(zero, 100).error(), P2pError::kEmptyFrame);
    const bytes big{0, 0, 0, 101};
    EXPECT_EQ(parse_frame_length(big, 100).error(), P2pError::kFrameTooLarge);
    EXPECT_EQ(*parse_frame_length(big, 101), 101u);
    EXPECT_EQ(parse_frame_length(bytes{0, 0}, 100).error(), P2pError::kTruncated);
    const bytes huge{0xff, 0xff, 0xff, 0xff};
    EXPECT_EQ(parse_frame_length(huge, kDefaultMaxFrameBytes).error(), P2pError::kFrameTooLarge);
}

TEST(MessagesTest, OversizedFrameRejectedByDecodeFrame) {
    const bytes frame = encode_frame(Transactions{{bytes(200, 1)}});
    EXPECT_EQ(decode_frame(frame, 100).error(), P2pError::kFrameTooLarge);
    EXPECT_TRUE(decode_frame(frame, frame.size()).has_value());
}

TEST(MessagesTest, RejectsTruncatedAndTrailing) {
    bytes frame = encode_frame(Ping{5});
    EXPECT_EQ(decode_frame(bytes_view(frame).substr(0, frame.size() - 1)).error(), P2pError::kTruncated);
    frame.push_back(0);
    EXPECT_EQ(decode_frame(frame).error(), P2pError::kTrailingBytes);
}

TEST(MessagesTest, RejectsUnknownType) {
    bytes frame = encode_frame(Ping{5});
    frame[4] = 8;
    EXPECT_EQ(decode_frame(frame).error(), P2pError::kUnknownType);
    frame[4] = 0xff;
    EXPECT_EQ(decode_frame(frame).error(), P2pError::kUnknownType);
}

TEST(MessagesTest, RejectsBadPayloads) {
    // Not RLP at all.
    EXPECT_EQ(decode_body(bytes{static_cast<uint8_t>(MessageType::kPing), 0xb8}).error(), P2pError::kMalformedRlp);
    // A string where a list is required.
    EXPECT_EQ(decode_body(bytes{static_cast<uint8_t>(MessageType::kPing), 0x05}).error(), P2pError::kBadFields);
    // Missing type byte.
    EXPECT_EQ(decode_body(bytes{}).error(), P2pError::kEmptyFrame);
    // Ping with an extra field.
    rlp::Encoder e;
    e.begin_list().add_uint(1).add_uint(2).end_list();
    bytes body{static_cast<uint8_t>(MessageType::kPing)};
    body += std::move(e).finish();
    EXPECT_EQ(decode_body(body).error(), P2pError::kBadFields);
    // Hello with a 31-byte genesis hash.
    bytes hello = encode_frame(samples()[0]);
    auto ok = decode_frame(hello);
    ASSERT_TRUE(ok.has_value());
    rlp::Encoder h;
    h.begin_list().add_uint(1).add_uint(1).add_string(bytes(31, 0)).add_uint(0).add_string(bytes(32, 0)).add_uint(0)
        .add_string(bytes(32, 0)).add_uint(0).end_list();
    bytes hb{static_cast<uint8_t>(MessageType::kHello)};
    hb += std::move(h).finish();
    EXPECT_EQ(decode_body(hb).error(), P2pError::kBadFields);
    // Transactions whose element is a list.
    rlp::Encoder t;
    t.begin_list().begin_list().end_list().end_list();
    bytes tb{static_cast<uint8_t>(MessageType::kTransactions)};
    tb += std::move(t).finish();
    EXPECT_EQ(decode_body(tb).error(), P2pError::kBadFields);
}

TEST(MessagesTest, RejectsOutOfRangeValues) {
    for (uint64_t count : {uint64_t{0}, uint64_t{129}}) {
        rlp::Encoder e;
        e.begin_list().add_uint(1).add_uint(count).end_list();
        bytes body{static_cast<uint8_t>(MessageType::kGetBlocks)};
        body += std::move(e).finish();
        EXPECT_EQ(decode_body(body).error(), P2pError::kValueOutOfRange) << count;
    }
    rlp::Encoder d;
    d.begin_list().add_uint(200).add_string(bytes{}).end_list();
    bytes db{static_cast<uint8_t>(MessageType::kDisconnect)};
    db += std::move(d).finish();
    EXPECT_EQ(decode_body(db).error(), P2pError::kValueOutOfRange);
    Blocks many;
    many.blocks.assign(129, bytes{1});
    EXPECT_EQ(decode_frame(encode_frame(many)).error(), P2pError::kValueOutOfRange);
}

TEST(MessagesTest, RandomInputsNeverCrash) {
    std::mt19937_64 rng(12345);
    size_t decoded = 0;
    for (int i = 0; i < 20000; ++i) {
        bytes in(rng() % 64, 0);
        for (auto& b : in) b = static_cast<uint8_t>(rng());
        if (!in.empty() && (i & 1)) in[0] = static_cast<uint8_t>(rng() % 8);
        if (auto m = decode_body(in)) {
            ++decoded;
            EXPECT_EQ(bytes_view(encode_frame(*m)).substr(4), bytes_view(in));
        }
        (void)decode_frame(in);
    }
    // Mutations of valid frames: single-byte flips.
    for (const Message& m : samples()) {
        const bytes frame = encode_frame(m);
        for (size_t i = 0; i < frame.size(); ++i) {
            bytes bad = frame;
            bad[i] ^= static_cast<uint8_t>(1 + rng() % 255);
            if (auto r = decode_frame(bad)) {
                EXPECT_EQ(encode_frame(*r), bad);
            }
        }
    }
    SUCCEED() << decoded << " random bodies decoded";
}

TEST(MessagesTest, EveryNameIsKnown) {
    for (int t = 0; t <= 7; ++t) EXPECT_NE(to_string(static_cast<MessageType>(t)), "unknown");
    for (int r = 0; r <= 9; ++r) EXPECT_NE(to_string(static_cast<DisconnectReason>(r)), "unknown");
    for (int e = 0; e <= static_cast<int>(P2pError::kBadAddress); ++e)
        EXPECT_NE(to_string(static_cast<P2pError>(e)), "unknown p2p error");
}

TEST(SeenCacheTest, InsertReportsNovelty) {
    SeenCache c(4);
    EXPECT_TRUE(c.insert(hash_of(1)));
    EXPECT_FALSE(c.insert(hash_of(1)));
    EXPECT_TRUE(c.contains(hash_of(1)));
    EXPECT_FALSE(c.contains(hash_of(2)));
    EXPECT_EQ(c.size(), 1u);
}

TEST(SeenCacheTest, EvictsLeastRecentlyUsed) {
    SeenCache c(3);
    ASSERT_TRUE(c.insert(hash_of(1)));
    ASSERT_TRUE(c.insert(hash_of(2)));
    ASSERT_TRUE(c.insert(hash_of(3)));
    EXPECT_FALSE(c.insert(hash_of(1)));  // refresh 1: 2 is now the oldest
    ASSERT_TRUE(c.insert(hash_of(4)));
    EXPECT_EQ(c.size(), 3u);
    EXPECT_FALSE(c.contains(hash_of(2)));
    EXPECT_TRUE(c.contains(hash_of(1)));
    EXPECT_TRUE(c.contains(hash_of(3)));
    EXPECT_TRUE(c.contains(hash_of(4)));
    c.erase(hash_of(3));
    EXPECT_FALSE(c.contains(hash_of(3)));
    EXPECT_EQ(c.size(), 2u);
}

TEST(SeenCacheTest, ZeroCapacityHoldsOne) {
    SeenCache c(0);
    EXPECT_EQ(c.capacity(), 1u);
    ASSERT_TRUE(c.insert(hash_of(1)));
    ASSERT_TRUE(c.insert(hash_of(2)));
    EXPECT_FALSE(c.contains(hash_of(1)));
    EXPECT_TRUE(c.contains(hash_of(2)));
}

}  // namespace
