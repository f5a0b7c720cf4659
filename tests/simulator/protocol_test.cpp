#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "simulator/protocol/auth.hpp"
#include "simulator/protocol/codec.hpp"
#include "simulator/protocol/messages.hpp"
#include "simulator/world/rng.hpp"

namespace swarm::sim::protocol {
namespace {

Hash hash_of(uint8_t b) {
    Hash h;
    h.bytes.fill(b);
    return h;
}

std::vector<Message> samples() {
    SensorFrame f;
    f.tick = 123456789;
    f.odometry_linear_mps = 0.12;
    f.odometry_angular_radps = -0.5;
    f.position_x_m = 1.25;
    f.position_y_m = 0.75;
    f.position_yaw_rad = -3.0;
    f.flags = kFrameInScrutable | kFrameCollided;
    f.landmarks = {{7, 0.1, -0.2, 1}, {8, 0.3, 0.0, 0}};
    Welcome w;
    w.role = Role::kRobot;
    w.id = 3;
    w.robot_type = 2;
    w.mode = 1;
    w.robot_count = 15;
    w.tick_rate_hz = 10;
    w.ticks_per_slot = 20;
    w.duration_ticks = 18000;
    w.seed = 99;
    w.arena_width_m = 6;
    w.arena_height_m = 2;
    w.scenario_json = "{\"name\":\"x\"}";
    SlotDone d;
    d.slot_number = 5;
    d.phase = SlotPhase::kSeal;
    d.attempt = 2;
    d.head_hash = hash_of(0xab);
    d.pending_tx_count = 17;
    d.pending_digest = hash_of(0x01);
    SlotReport rep;
    rep.slot_number = 5;
    rep.sync_attempts = 3;
    rep.pending_agreed = 1;
    rep.heads_agree = 0;
    rep.head_hash = hash_of(0x22);
    LandmarkList list;
    list.tick = 40;
    list.landmarks = {{0, 0, 0.5, 0.5, 0, 0}, {4, 1, 1.5, 1.25, 30, 1}};
    Hello signed_hello{kProtocolVersion, Role::kRobot, 0, 7, bytes(kSignatureProofBytes, 0xab)};
    return {Hello{kProtocolVersion, Role::kControl, kHelloFlagSlotBarrier, 0, {}},
            signed_hello,
            Challenge{kProtocolVersion, hash_of(0x5a)},
            w,
            ErrorNotice{ErrorCode::kBadTick, "Command for tick 3, expected 4"},
            RunEnded{EndReason::kClientLost, 777},
            f,
            Command{55, 0.1, -0.25},
            Slot{3, 6000, 60, SlotPhase::kSync, 1},
            d,
            rep,
            ConfirmLandmark{4},
            QueryLandmarks{},
            list,
            LandmarkEvent{12, LandmarkEventKind::kRemoved, 4, 1, 1.5, 1.25},
            Stop{},
            ClientEvent{9, ClientEventKind::kDisconnected, Role::kRobot, 3, "connection closed by peer"}};
}

bytes body_of(const Message& m) {
    bytes frame = encode(m);
    return frame.substr(kLengthPrefixBytes);
}

TEST(ProtocolTest, EveryMessageRoundTrips) {
    for (const Message& m : samples()) {
        SCOPED_TRACE(std::string(to_string(type_of(m))));
        const bytes frame = encode(m);
        ASSERT_GE(frame.size(), kLengthPrefixBytes + 1);
        const uint32_t len = frame[0] | frame[1] << 8 | frame[2] << 16 | static_cast<uint32_t>(frame[3]) << 24;
        EXPECT_EQ(len, frame.size() - kLengthPrefixBytes);
        EXPECT_EQ(frame[4], static_cast<uint8_t>(type_of(m)));
        auto back = decode(body_of(m));
        ASSERT_TRUE(back) << to_string(back.error());
        EXPECT_EQ(*back, m);
    }
}

TEST(ProtocolTest, CommandLayoutIsLittleEndian) {
    const bytes frame = encode(Command{0x0102030405060708ULL, 1.0, -2.0});
    const bytes expected = {
        25,   0,    0,    0,                             // length: type + 8 + 8 + 8
        17,                                              // Command
        0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,  // tick
        0,    0,    0,    0,    0,    0,    0xf0, 0x3f,  // 1.0
        0,    0,    0,    0,    0,    0,    0x00, 0xc0,  // -2.0
    };
    EXPECT_EQ(frame, expected);
    EXPECT_EQ(encode(Stop{}), (bytes{1, 0, 0, 0, 52}));
}

TEST(ProtocolTest, EveryTruncationIsAnError) {
    for (const Message& m : samples()) {
        const bytes body = body_of(m);
        for (size_t n = 1; n < body.size(); ++n) {
            auto r = decode(body.substr(0, n));
            ASSERT_FALSE(r) << to_string(type_of(m)) << " cut at " << n;
            EXPECT_EQ(r.error(), ProtocolError::kTruncated);
        }
    }
}

TEST(ProtocolTest, TrailingBytesAreAnError) {
    bytes body = body_of(Command{1, 0, 0});
    body.push_back(0);
    auto r = decode(body);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), ProtocolError::kTrailingBytes);
    bytes stop = body_of(Stop{});
    stop.push_back(1);
    EXPECT_FALSE(decode(stop));
}

TEST(ProtocolTest, UnknownTypeAndEmptyBodyAreErrors) {
    auto r = decode(bytes{0xee, 1, 2});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), ProtocolError::kUnknownType);
    auto e = decode(bytes{});
    ASSERT_FALSE(e);
    EXPECT_EQ(e.error(), ProtocolError::kEmptyFrame);
}

TEST(ProtocolTest, BadFieldValuesAreErrors) {
    bytes hello = body_of(Hello{kProtocolVersion, Role::kRobot, 0, 0, {}});
    hello[3] = 9;  // role
    auto r = decode(hello);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), ProtocolError::kBadValue);
    // A proof longer than a signature is refused before its bytes are read.
    bytes long_proof = body_of(Hello{kProtocolVersion, Role::kRobot, 0, 0, bytes(kMaxProofBytes, 1)});
    long_proof[9] = kMaxProofBytes + 1;
    long_proof.push_back(1);
    auto p = decode(long_proof);
    ASSERT_FALSE(p);
    EXPECT_EQ(p.error(), ProtocolError::kBadValue);

    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto c = decode(body_of(Command{1, nan, 0}));
    ASSERT_FALSE(c);
    EXPECT_EQ(c.error(), ProtocolError::kBadValue);
    auto inf = decode(body_of(Command{1, 0, std::numeric_limits<double>::infinity()}));
    EXPECT_FALSE(inf);

    bytes slot = body_of(Slot{1, 0, 0, SlotPhase::kSync, 0});
    slot[25] = 2;  // phase
    EXPECT_FALSE(decode(slot));
}

TEST(ProtocolTest, HostileListCountsDoNotAllocate) {
    SensorFrame f;
    bytes body = body_of(f);
    // The count is the last four bytes of an empty frame.
    body[body.size() - 4] = 0xff;
    body[body.size() - 3] = 0xff;
    body[body.size() - 2] = 0xff;
    body[body.size() - 1] = 0xff;
    auto r = decode(body);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), ProtocolError::kBadValue);
    body[body.size() - 4] = 0x00;
    body[body.size() - 3] = 0x01;  // 256 landmarks claimed, no bytes behind them
    body[body.size() - 2] = 0x00;
    body[body.size() - 1] = 0x00;
    auto t = decode(body);
    ASSERT_FALSE(t);
    EXPECT_EQ(t.error(), ProtocolError::kTruncated);
}

TEST(ProtocolTest, RandomBytesNeverCrashTheDecoder) {
    Rng rng(2024);
    int decoded = 0;
    for (int i = 0; i < 20000; ++i) {
        bytes b(static_cast<size_t>(rng.below(80)), 0);
        for (auto& x : b) x = static_cast<uint8_t>(rng.next_u64());
        if (!b.empty() && rng.below(2)) b[0] = rng.below(4) ? 17 : 16;  // bias towards the per-tick messages
        if (decode(b)) ++decoded;
    }
    EXPECT_LT(decoded, 20000);  // mostly garbage, and nothing crashed
}

TEST(FrameReaderTest, ReassemblesFramesFedByteByByte) {
    bytes stream;
    const auto msgs = samples();
    for (const auto& m : msgs) append_frame(stream, m);
    FrameReader reader;
    std::vector<Message> got;
    for (uint8_t b : stream) {
        reader.feed(&b, 1);
        for (;;) {
            auto f = reader.next();
            ASSERT_TRUE(f);
            if (!*f) break;
            auto m = decode(**f);
            ASSERT_TRUE(m);
            got.push_back(*m);
        }
    }
    EXPECT_EQ(got, msgs);
    EXPECT_EQ(reader.buffered(), 0u);
}

TEST(FrameReaderTest, ManyFramesInOneFeed) {
    bytes stream;
    for (int i = 0; i < 1000; ++i) append_frame(stream, Command{static_cast<uint64_t>(i), 0.1, 0.2});
    FrameReader reader;
    reader.feed(stream.data(), stream.size());
    for (int i = 0; i < 1000; ++i) {
        auto f = reader.next();
        ASSERT_TRUE(f && *f);
        auto m = decode(**f);
        ASSERT_TRUE(m);
        EXPECT_EQ(std::get<Command>(*m).tick, static_cast<uint64_t>(i));
    }
    auto end = reader.next();
    ASSERT_TRUE(end);
    EXPECT_FALSE(*end);
}

TEST(FrameReaderTest, BadLengthPrefixesAreErrors) {
    FrameReader zero;
    const uint8_t z[] = {0, 0, 0, 0, 1};
    zero.feed(z, sizeof z);
    auto a = zero.next();
    ASSERT_FALSE(a);
    EXPECT_EQ(a.error(), ProtocolError::kEmptyFrame);

    FrameReader big;
    const uint32_t too_big = kMaxFrameBytes + 1;
    const uint8_t b[] = {static_cast<uint8_t>(too_big), static_cast<uint8_t>(too_big >> 8),
                         static_cast<uint8_t>(too_big >> 16), static_cast<uint8_t>(too_big >> 24)};
    big.feed(b, sizeof b);
    auto r = big.next();
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), ProtocolError::kFrameTooLarge);

    FrameReader small(16);
    bytes frame = encode(Welcome{});
    small.feed(frame.data(), frame.size());
    EXPECT_FALSE(small.next());
}

}  // namespace
}  // namespace swarm::sim::protocol
