// The server in-process on ephemeral loopback ports, driven by protocol clients from the test thread.
#include "simulator/sim/server.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "simulator/protocol/client.hpp"
#include "simulator/protocol/codec.hpp"

namespace swarm::sim {
namespace {

namespace proto = protocol;

Scenario small(uint32_t robots, uint64_t ticks) {
    Scenario s;
    s.name = "server-test";
    s.robots.low_drift = robots;
    s.robots.high_drift = 0;
    s.arena.width_m = 1.0;
    s.arena.height_m = 1.0;
    s.landmarks.count = 2;
    s.landmarks.placement = LandmarkPlacement::kFixed;
    s.landmarks.positions = {{0.3, 0.3}, {0.7, 0.7}};
    s.landmarks.wall_margin_m = 0.1;
    s.landmarks.min_separation_m = 0.2;
    s.time.duration_ticks = ticks;
    s.time.block_period_ms = 500;  // 5 ticks per slot
    s.clock.connect_timeout_ms = 10000;
    s.clock.tick_timeout_ms = 10000;
    return s;
}

// A server running on its own thread; stopped and joined on destruction.
class RunningServer {
  public:
    explicit RunningServer(const Scenario& s, std::string truth_path = {}) {
        ServerOptions o;
        o.log = &log_;
        o.truth_path = std::move(truth_path);
        auto created = Server::create(s, o);
        EXPECT_TRUE(created) << created.error().message;
        server_ = std::move(*created);
        thread_ = std::thread([this] { summary_ = server_->run(); });
    }
    ~RunningServer() {
        if (thread_.joinable()) {
            server_->request_stop();
            thread_.join();
        }
    }
    uint16_t port() const { return server_->port(); }
    RunSummary join() {
        thread_.join();
        return summary_;
    }
    std::string log() const { return log_.str(); }  // only after join()

  private:
    std::ostringstream log_;
    std::unique_ptr<Server> server_;
    std::thread thread_;
    RunSummary summary_;
};

proto::Client connect(uint16_t port) {
    auto c = proto::Client::connect("127.0.0.1", port);
    EXPECT_TRUE(c);
    return std::move(*c);
}

proto::Client robot(uint16_t port, uint32_t id) {
    proto::Client c = connect(port);
    auto w = c.handshake(proto::Role::kRobot, id);
    EXPECT_TRUE(w) << c.error_text();
    return c;
}

// Receives until a message of type T arrives (skipping others); fails the test on error or timeout.
template <class T>
T expect_next(proto::Client& c, int timeout_ms = 5000) {
    for (;;) {
        auto m = c.receive(timeout_ms);
        if (!m) {
            ADD_FAILURE() << "receive failed: " << proto::to_string(m.error());
            return T{};
        }
        if (auto* v = std::get_if<T>(&*m)) return *v;
    }
}

// Answers every frame with a small forward command until RunEnded; returns it.
proto::RunEnded drive_to_end(proto::Client& c) {
    for (;;) {
        auto m = c.receive(5000);
        if (!m) {
            ADD_FAILURE() << "receive failed: " << proto::to_string(m.error());
            return {};
        }
        if (auto* e = std::get_if<proto::RunEnded>(&*m)) return *e;
        if (auto* f = std::get_if<proto::SensorFrame>(&*m)) (void)c.send(proto::Command{f->tick, 0.05, 0.3});
    }
}

bytes raw_frame(std::initializer_list<uint8_t> body) {
    bytes out;
    const uint32_t n = static_cast<uint32_t>(body.size());
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(n >> (8 * i)));
    out.append(body.begin(), body.end());
    return out;
}

void send_raw(proto::Client& c, const bytes& b) {
    ASSERT_EQ(::send(c.fd(), b.data(), b.size(), MSG_NOSIGNAL), static_cast<ssize_t>(b.size()));
}

proto::ErrorNotice expect_closed_with(proto::Client& c) {
    auto notice = expect_next<proto::ErrorNotice>(c);
    auto after = c.receive(5000);
    EXPECT_FALSE(after);
    if (!after) {
        EXPECT_EQ(after.error(), proto::ProtocolError::kConnectionClosed);
    }
    return notice;
}

TEST(ServerTest, MalformedClientsAreClosedAndTheRunGoesOn) {
    RunningServer srv(small(2, 30));
    proto::Client r0 = robot(srv.port(), 0);

    proto::Client huge = connect(srv.port());
    send_raw(huge, {0xff, 0xff, 0xff, 0xff});
    EXPECT_EQ(expect_closed_with(huge).code, proto::ErrorCode::kMalformedFrame);

    proto::Client empty = connect(srv.port());
    send_raw(empty, {0, 0, 0, 0});
    EXPECT_EQ(expect_closed_with(empty).code, proto::ErrorCode::kMalformedFrame);

    proto::Client unknown = connect(srv.port());
    send_raw(unknown, raw_frame({0xee, 1, 2, 3}));
    EXPECT_EQ(expect_closed_with(unknown).code, proto::ErrorCode::kMalformedFrame);

    proto::Client truncated = connect(srv.port());
    send_raw(truncated, raw_frame({1, proto::kProtocolVersion, 0}));  // Hello cut after the version
    EXPECT_EQ(expect_closed_with(truncated).code, proto::ErrorCode::kMalformedFrame);

    proto::Client no_hello = connect(srv.port());
    ASSERT_TRUE(no_hello.send(proto::Command{0, 0, 0}));
    EXPECT_EQ(expect_closed_with(no_hello).code, proto::ErrorCode::kUnexpectedMessage);

    proto::Client r1 = robot(srv.port(), 1);  // the run starts now
    // Drive both robots through the whole run, then check it completed despite the bad clients.
    for (uint64_t t = 0;; ++t) {
        auto m0 = r0.receive(5000);
        auto m1 = r1.receive(5000);
        ASSERT_TRUE(m0 && m1);
        if (std::holds_alternative<proto::RunEnded>(*m0)) {
            EXPECT_EQ(std::get<proto::RunEnded>(*m0).reason, proto::EndReason::kCompleted);
            EXPECT_EQ(t, 30u);
            break;
        }
        ASSERT_TRUE(r0.send(proto::Command{t, 0.1, 0}));
        ASSERT_TRUE(r1.send(proto::Command{t, 0.1, 0}));
    }
    const RunSummary s = srv.join();
    EXPECT_EQ(s.reason, proto::EndReason::kCompleted);
    EXPECT_EQ(s.ticks, 30u);
    EXPECT_NE(srv.log().find("bad frame: frame larger than the size cap"), std::string::npos) << srv.log();
    EXPECT_NE(srv.log().find("the first message must be Hello"), std::string::npos);
}

TEST(ServerTest, HandshakeRejectionsSayWhy) {
    RunningServer srv(small(2, 10));
    proto::Client r0 = robot(srv.port(), 0);

    proto::Client dup = connect(srv.port());
    EXPECT_FALSE(dup.handshake(proto::Role::kRobot, 0));
    EXPECT_EQ(dup.error_text(), "robot 0 is already connected");

    proto::Client range = connect(srv.port());
    EXPECT_FALSE(range.handshake(proto::Role::kRobot, 2));
    EXPECT_NE(range.error_text().find("out of range"), std::string::npos);

    proto::Client version = connect(srv.port());
    ASSERT_TRUE(version.send(proto::Hello{99, proto::Role::kRobot, 0, 1}));
    EXPECT_EQ(expect_closed_with(version).code, proto::ErrorCode::kVersionMismatch);

    proto::Client flags = connect(srv.port());
    EXPECT_FALSE(flags.handshake(proto::Role::kClock, 0, 0x80));

    proto::Client wrong_role_msg = connect(srv.port());
    ASSERT_TRUE(wrong_role_msg.handshake(proto::Role::kControl, 0));
    ASSERT_TRUE(wrong_role_msg.send(proto::Command{0, 0, 0}));
    EXPECT_EQ(expect_closed_with(wrong_role_msg).code, proto::ErrorCode::kUnexpectedMessage);
}

TEST(ServerTest, WelcomeDescribesTheRun) {
    Scenario s = small(2, 10);
    s.robots.low_drift = 1;
    s.robots.malicious = 1;
    RunningServer srv(s);
    proto::Client c = connect(srv.port());
    auto w = c.handshake(proto::Role::kRobot, 1);
    ASSERT_TRUE(w);
    EXPECT_EQ(w->robot_type, 2);  // malicious
    EXPECT_EQ(w->robot_count, 2u);
    EXPECT_EQ(w->tick_rate_hz, 10u);
    EXPECT_EQ(w->ticks_per_slot, 5u);
    EXPECT_EQ(w->duration_ticks, 10u);
    EXPECT_DOUBLE_EQ(w->arena_width_m, 1.0);
    auto parsed = parse_scenario(w->scenario_json);
    ASSERT_TRUE(parsed) << parsed.error().message;
    EXPECT_EQ(parsed->name, "server-test");
}

TEST(ServerTest, CommandForTheWrongTickEndsTheRunUnderStopPolicy) {
    RunningServer srv(small(2, 50));
    proto::Client r0 = robot(srv.port(), 0);
    proto::Client r1 = robot(srv.port(), 1);
    expect_next<proto::SensorFrame>(r0);
    expect_next<proto::SensorFrame>(r1);
    ASSERT_TRUE(r0.send(proto::Command{0, 0.1, 0}));
    ASSERT_TRUE(r1.send(proto::Command{7, 0.1, 0}));
    const auto notice = expect_closed_with(r1);
    EXPECT_EQ(notice.code, proto::ErrorCode::kBadTick);
    EXPECT_EQ(notice.message, "Command for tick 7, expected 0");
    const auto ended = expect_next<proto::RunEnded>(r0);
    EXPECT_EQ(ended.reason, proto::EndReason::kClientLost);
    const RunSummary s = srv.join();
    EXPECT_EQ(s.reason, proto::EndReason::kClientLost);
    EXPECT_EQ(s.clients_lost, 1u);
}

TEST(ServerTest, ContinuePolicyReportsTheLossAndAcceptsAReconnect) {
    Scenario s = small(2, 40);
    s.clock.on_disconnect = DisconnectPolicy::kContinue;
    const std::string truth =
        (std::filesystem::temp_directory_path() / ("server-test-" + std::to_string(::getpid()) + ".csv")).string();
    RunningServer srv(s, truth);
    proto::Client control = connect(srv.port());
    ASSERT_TRUE(control.handshake(proto::Role::kControl, 0));
    proto::Client r0 = robot(srv.port(), 0);
    std::optional<proto::Client> r1 = robot(srv.port(), 1);
    for (uint64_t t = 0; t < 5; ++t) {
        ASSERT_EQ(expect_next<proto::SensorFrame>(r0).tick, t);
        ASSERT_EQ(expect_next<proto::SensorFrame>(*r1).tick, t);
        ASSERT_TRUE(r0.send(proto::Command{t, 0.1, 0}));
        ASSERT_TRUE(r1->send(proto::Command{t, 0.1, 0}));
    }
    ASSERT_EQ(expect_next<proto::SensorFrame>(r0).tick, 5u);
    r1.reset();  // robot 1's controller dies while tick 5 waits for it
    // The control client hears about it, the run goes on with robot 0 alone.
    for (;;) {
        auto e = expect_next<proto::ClientEvent>(control);
        if (e.kind == proto::ClientEventKind::kDisconnected) {
            EXPECT_EQ(e.role, proto::Role::kRobot);
            EXPECT_EQ(e.id, 1u);
            EXPECT_EQ(e.tick, 5u);
            break;
        }
    }
    ASSERT_TRUE(r0.send(proto::Command{5, 0.1, 0}));
    for (uint64_t t = 6; t < 10; ++t) {
        ASSERT_EQ(expect_next<proto::SensorFrame>(r0).tick, t);
        ASSERT_TRUE(r0.send(proto::Command{t, 0.1, 0}));
    }
    // Robot 1 comes back and gets frames again from the next tick.
    proto::Client again = robot(srv.port(), 1);
    ASSERT_EQ(expect_next<proto::SensorFrame>(r0).tick, 10u);
    ASSERT_TRUE(r0.send(proto::Command{10, 0.1, 0}));
    const auto f = expect_next<proto::SensorFrame>(again);
    EXPECT_GE(f.tick, 10u);
    ASSERT_TRUE(again.send(proto::Command{f.tick, 0.0, 0}));
    std::thread other([&] { drive_to_end(again); });
    const auto end = drive_to_end(r0);
    other.join();
    EXPECT_EQ(end.reason, proto::EndReason::kCompleted);
    EXPECT_EQ(end.tick, 40u);
    const RunSummary sum = srv.join();
    EXPECT_EQ(sum.clients_lost, 1u);
    std::ifstream in(truth);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("5,500,robot_disconnected,1,,,,"), std::string::npos);
    std::filesystem::remove(truth);
}

TEST(ServerTest, SlotBarrierHoldsTheTicksUntilEveryClockAnswers) {
    Scenario s = small(1, 12);
    s.clock.clock_clients = 2;
    RunningServer srv(s);
    proto::Client control = connect(srv.port());
    ASSERT_TRUE(control.handshake(proto::Role::kControl, 0));
    proto::Client a = connect(srv.port());
    ASSERT_TRUE(a.handshake(proto::Role::kClock, 0));
    proto::Client r = robot(srv.port(), 0);
    // One clock client connected out of two: the run has not started.
    auto early = r.receive(200);
    ASSERT_FALSE(early);
    EXPECT_EQ(early.error(), proto::ProtocolError::kTimeout);
    proto::Client b = connect(srv.port());
    ASSERT_TRUE(b.handshake(proto::Role::kClock, 1));
    for (uint64_t t = 0; t < 5; ++t) {
        ASSERT_EQ(expect_next<proto::SensorFrame>(r).tick, t);
        ASSERT_TRUE(r.send(proto::Command{t, 0.1, 0}));
    }
    auto answer = [](proto::Client& c, const proto::Slot& s, uint32_t pending, uint8_t head) {
        proto::SlotDone d;
        d.slot_number = s.slot_number;
        d.phase = s.phase;
        d.attempt = s.attempt;
        d.pending_tx_count = pending;
        d.head_hash.bytes[31] = head;
        ASSERT_TRUE(c.send(d));
    };
    // Slot 1 at tick 5: the mempools differ at first, so the simulator asks again.
    auto sa = expect_next<proto::Slot>(a);
    auto sb = expect_next<proto::Slot>(b);
    EXPECT_EQ(sa, (proto::Slot{1, 500, 5, proto::SlotPhase::kSync, 0}));
    EXPECT_EQ(sb, sa);
    answer(a, sa, 1, 0);
    auto held = r.receive(200);
    ASSERT_FALSE(held);  // one answer out of two: tick 5 does not start
    EXPECT_EQ(held.error(), proto::ProtocolError::kTimeout);
    answer(b, sb, 2, 0);
    sa = expect_next<proto::Slot>(a);
    sb = expect_next<proto::Slot>(b);
    EXPECT_EQ(sa.phase, proto::SlotPhase::kSync);
    EXPECT_EQ(sa.attempt, 1u);
    answer(a, sa, 2, 0);
    answer(b, sb, 2, 0);
    sa = expect_next<proto::Slot>(a);
    sb = expect_next<proto::Slot>(b);
    EXPECT_EQ(sa.phase, proto::SlotPhase::kSeal);
    answer(a, sa, 0, 9);
    answer(b, sb, 0, 9);
    ASSERT_EQ(expect_next<proto::SensorFrame>(r).tick, 5u);
    const auto report = expect_next<proto::SlotReport>(control);
    EXPECT_EQ(report.slot_number, 1u);
    EXPECT_EQ(report.sync_attempts, 2u);
    EXPECT_EQ(report.pending_agreed, 1);
    EXPECT_EQ(report.heads_agree, 1);
    EXPECT_EQ(report.head_hash.bytes[31], 9);
    ASSERT_TRUE(r.send(proto::Command{5, 0.1, 0}));
    for (uint64_t t = 6; t < 10; ++t) {
        ASSERT_EQ(expect_next<proto::SensorFrame>(r).tick, t);
        ASSERT_TRUE(r.send(proto::Command{t, 0.1, 0}));
    }
    // Slot 2 at tick 10: different heads are reported, not fatal.
    for (auto phase : {proto::SlotPhase::kSync, proto::SlotPhase::kSeal}) {
        sa = expect_next<proto::Slot>(a);
        sb = expect_next<proto::Slot>(b);
        EXPECT_EQ(sa.phase, phase);
        EXPECT_EQ(sa.slot_number, 2u);
        answer(a, sa, 0, 1);
        answer(b, sb, 0, 2);
    }
    const auto report2 = expect_next<proto::SlotReport>(control);
    EXPECT_EQ(report2.heads_agree, 0);
    const auto end = drive_to_end(r);
    EXPECT_EQ(end.reason, proto::EndReason::kCompleted);
    const RunSummary sum = srv.join();
    EXPECT_EQ(sum.slots, 2u);
    EXPECT_EQ(sum.slot_disagreements, 1u);
}

TEST(ServerTest, ControlConfirmsQueriesAndStops) {
    Scenario s = small(1, 1000);
    RunningServer srv(s);
    proto::Client control = connect(srv.port());
    ASSERT_TRUE(control.handshake(proto::Role::kControl, 0, proto::kHelloFlagSlotBarrier));
    ASSERT_TRUE(control.send(proto::QueryLandmarks{}));
    const auto list = expect_next<proto::LandmarkList>(control);
    ASSERT_EQ(list.landmarks.size(), 2u);
    EXPECT_EQ(list.landmarks[1], (proto::LandmarkInfo{1, 1, 0.7, 0.7, 0, 0}));
    proto::Client r = robot(srv.port(), 0);
    for (uint64_t t = 0; t < 5; ++t) {
        ASSERT_EQ(expect_next<proto::SensorFrame>(r).tick, t);
        ASSERT_TRUE(r.send(proto::Command{t, 0.0, 0}));
    }
    // At the barrier of slot 1 (tick 5) confirm landmark 1: it moves at tick 5, before the frame of tick 5.
    for (auto phase : {proto::SlotPhase::kSync, proto::SlotPhase::kSeal}) {
        const auto slot = expect_next<proto::Slot>(control);
        EXPECT_EQ(slot.phase, phase);
        if (phase == proto::SlotPhase::kSeal) {
            ASSERT_TRUE(control.send(proto::ConfirmLandmark{1}));
        }
        proto::SlotDone d;
        d.slot_number = slot.slot_number;
        d.phase = slot.phase;
        ASSERT_TRUE(control.send(d));
    }
    const auto confirmed = expect_next<proto::LandmarkEvent>(control);
    EXPECT_EQ(confirmed.kind, proto::LandmarkEventKind::kConfirmed);
    EXPECT_EQ(confirmed.landmark_id, 1u);
    EXPECT_EQ(confirmed.tick, 5u);
    const auto removed = expect_next<proto::LandmarkEvent>(control);
    EXPECT_EQ(removed.kind, proto::LandmarkEventKind::kRemoved);
    const auto placed = expect_next<proto::LandmarkEvent>(control);
    EXPECT_EQ(placed.kind, proto::LandmarkEventKind::kPlaced);
    EXPECT_EQ(placed.landmark_id, 2u);
    EXPECT_EQ(placed.index, 1u);
    ASSERT_EQ(expect_next<proto::SensorFrame>(r).tick, 5u);
    // A stale id is rejected, visibly.
    ASSERT_TRUE(control.send(proto::ConfirmLandmark{1}));
    ASSERT_TRUE(r.send(proto::Command{5, 0.0, 0}));
    const auto rejected = expect_next<proto::LandmarkEvent>(control);
    EXPECT_EQ(rejected.kind, proto::LandmarkEventKind::kRejected);
    EXPECT_EQ(rejected.landmark_id, 1u);
    ASSERT_TRUE(control.send(proto::QueryLandmarks{}));
    const auto after = expect_next<proto::LandmarkList>(control);
    EXPECT_EQ(after.landmarks[1].landmark_id, 2u);
    EXPECT_DOUBLE_EQ(after.landmarks[1].x_m, placed.x_m);
    ASSERT_TRUE(control.send(proto::Stop{}));
    const auto end = expect_next<proto::RunEnded>(r);
    EXPECT_EQ(end.reason, proto::EndReason::kStopped);
    EXPECT_EQ(expect_next<proto::RunEnded>(control).reason, proto::EndReason::kStopped);
    EXPECT_EQ(srv.join().reason, proto::EndReason::kStopped);
}

TEST(ServerTest, SilentRobotTimesOut) {
    Scenario s = small(1, 100);
    s.clock.tick_timeout_ms = 300;
    RunningServer srv(s);
    proto::Client r = robot(srv.port(), 0);
    const auto t0 = std::chrono::steady_clock::now();
    expect_next<proto::SensorFrame>(r);
    const auto notice = expect_closed_with(r);
    EXPECT_EQ(notice.code, proto::ErrorCode::kTimeout);
    EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(290));
    EXPECT_EQ(srv.join().reason, proto::EndReason::kClientLost);
}

TEST(ServerTest, ConnectTimeoutEndsTheRun) {
    Scenario s = small(2, 100);
    s.clock.connect_timeout_ms = 200;
    RunningServer srv(s);
    proto::Client r = robot(srv.port(), 0);
    EXPECT_EQ(expect_next<proto::RunEnded>(r).reason, proto::EndReason::kConnectTimeout);
    EXPECT_EQ(srv.join().reason, proto::EndReason::kConnectTimeout);
}

TEST(ServerTest, RealtimeKeepsTheClockWithoutWaiting) {
    Scenario s = small(1, 40);
    s.clock.mode = ClockMode::kRealtime;
    s.time.tick_rate_hz = 200;  // 5 ms ticks: the run takes 200 ms
    s.time.block_period_ms = 100;
    RunningServer srv(s);
    proto::Client r = robot(srv.port(), 0);
    const auto t0 = std::chrono::steady_clock::now();
    uint64_t frames = 0;
    uint64_t last = 0;
    for (;;) {
        auto m = r.receive(5000);
        ASSERT_TRUE(m);
        if (std::holds_alternative<proto::RunEnded>(*m)) break;
        const auto& f = std::get<proto::SensorFrame>(*m);
        if (frames > 0) {
            EXPECT_EQ(f.tick, last + 1);
        }
        last = f.tick;
        ++frames;
        if (f.tick % 2 == 0) {  // answers only every other frame
            ASSERT_TRUE(r.send(proto::Command{f.tick, 0.1, 0.0}));
        }
    }
    const auto elapsed = std::chrono::steady_clock::now() - t0;
    EXPECT_EQ(frames, 40u);
    EXPECT_GE(elapsed, std::chrono::milliseconds(190));
    const RunSummary sum = srv.join();
    EXPECT_EQ(sum.reason, proto::EndReason::kCompleted);
    EXPECT_EQ(sum.ticks, 40u);
}

}  // namespace
}  // namespace swarm::sim
