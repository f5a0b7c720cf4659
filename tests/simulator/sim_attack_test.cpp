// Attacks on a real swarm-sim process started with authentication (PROTOCOL.md, "Authentication"). Each test runs
// a lockstep run of honest robots (each driven by its own thread, as a controller process would) and an honest
// barrier control client, attacks it from this process, and checks that the run still completes and that the
// attacker was refused with a logged reason. Every process started here is stopped (tests/support/process.hpp).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "simulator/protocol/auth.hpp"
#include "simulator/protocol/client.hpp"
#include "simulator/protocol/codec.hpp"
#include "tests/simulator/test_controller.hpp"
#include "tests/support/process.hpp"

namespace swarm::sim {
namespace {

namespace proto = protocol;
using namespace std::chrono_literals;
using swarm::test::after;
using swarm::test::Process;
using swarm::test::TempDir;

const std::string kBinary = SWARM_SIM_BINARY;
constexpr uint32_t kRobots = 3;
constexpr uint64_t kTicks = 60;  // 6 slots of 10 ticks
constexpr int kWaitMs = 15000;   // any single wait; a test takes a few seconds when nothing is wrong

PrivateKey robot_key(uint32_t i) {
    return PrivateKey::from_seed("sim-attack-test/robot/" + std::to_string(i));
}

std::string read_file(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// One honest robot: answers every frame until RunEnded.
struct RobotRun {
    bool ended = false;
    proto::EndReason reason = proto::EndReason::kCompleted;
    uint64_t final_tick = 0;
    uint64_t frames = 0;
    std::string failure;
};

void drive_robot(proto::Client& c, uint32_t id, RobotRun& r) {
    testing_support::TestController controller(id);
    for (;;) {
        auto m = c.receive(kWaitMs);
        if (!m) {
            r.failure = "robot " + std::to_string(id) + ": " + std::string(proto::to_string(m.error()));
            return;
        }
        if (const auto* e = std::get_if<proto::RunEnded>(&*m)) {
            r.ended = true;
            r.reason = e->reason;
            r.final_tick = e->tick;
            return;
        }
        if (const auto* f = std::get_if<proto::SensorFrame>(&*m)) {
            ++r.frames;
            if (!c.send(controller.decide(*f))) {
                r.failure = "robot " + std::to_string(id) + ": send failed";
                return;
            }
        }
    }
}

class SimAttackTest : public ::testing::Test {
  protected:
    void SetUp() override {
        std::ofstream addresses(dir_.path() / "robot-addresses.json");
        addresses << "[";
        for (uint32_t i = 0; i < kRobots; ++i)
            addresses << (i ? ", " : "") << '"' << robot_key(i).address().hex() << '"';
        addresses << "]\n";
        auto s = proto::generate_secret();
        ASSERT_TRUE(s);
        secret_ = *s;
        ASSERT_TRUE(proto::write_secret_file((dir_.path() / "control.secret").string(), secret_));
        std::ofstream(scenario_) << R"({"name": "attack", "seed": 5,
            "time": {"tick_rate_hz": 10, "duration_ticks": )"
                                 << kTicks << R"(, "block_period_ms": 1000},
            "clock": {"mode": "lockstep", "on_disconnect": "stop", "connect_timeout_ms": 30000,
                      "tick_timeout_ms": 15000},
            "arena": {"shape": "square", "width_m": 1.0, "height_m": 1.0},
            "landmarks": {"count": 2, "placement": "fixed", "positions": [[0.3, 0.3], [0.7, 0.7]],
                          "relocate_on_confirm": false},
            "robots": {"low_drift": )"
                                 << kRobots << R"(, "high_drift": 0, "malicious": 0}})";
    }

    // Starts swarm-sim with authentication. `barrier_clients` counts the control client and any clock clients.
    void start_sim(uint32_t barrier_clients = 1) {
        sim_ = std::make_unique<Process>(
            std::vector<std::string>{kBinary, "--scenario", scenario_.string(), "--port", "0", "--clock-clients",
                                     std::to_string(barrier_clients), "--truth-out",
                                     (dir_.path() / "truth.csv").string(), "--robot-addresses",
                                     (dir_.path() / "robot-addresses.json").string(), "--control-secret-file",
                                     (dir_.path() / "control.secret").string()},
            dir_.path() / "sim.log");
        auto line = sim_->wait_line("listening ", after(10s));
        ASSERT_TRUE(line) << sim_->stderr_text();
        port_ = static_cast<uint16_t>(std::stoi(line->substr(line->rfind(':') + 1)));
    }

    proto::Client join(proto::Role role, uint32_t id, uint8_t flags, const proto::Credential& cred) {
        auto j = proto::Client::join("127.0.0.1", port_, role, id, flags, cred, 10s);
        if (!j) throw std::runtime_error("an honest client could not join: " + j.error().text);
        return std::move(j->client);
    }

    void join_robots(uint32_t from = 0) {
        for (uint32_t i = from; i < kRobots; ++i) robots_.push_back(join(proto::Role::kRobot, i, 0, robot_key(i)));
    }

    void join_control() {
        control_ =
            std::make_unique<proto::Client>(join(proto::Role::kControl, 0, proto::kHelloFlagSlotBarrier, secret_));
    }

    void start_robot_threads() {
        runs_.resize(robots_.size());
        for (uint32_t i = 0; i < robots_.size(); ++i)
            threads_.emplace_back([this, i] { drive_robot(robots_[i], i, runs_[i]); });
    }

    // Serves the slot barrier for the control client and `extra` barrier members until the seal Slot of `slot`
    // arrives at the control client; that one is left unanswered, so the run waits (every robot has answered
    // its last frame) until release(). Returns false when the run ended first.
    bool hold_at_slot(uint64_t slot, std::vector<proto::Client*> extra = {}) {
        extra_ = std::move(extra);
        for (;;) {
            auto m = control_->receive(kWaitMs);
            if (!m) {
                ADD_FAILURE() << "control: " << proto::to_string(m.error());
                return false;
            }
            if (const auto* e = std::get_if<proto::RunEnded>(&*m)) {
                control_end_ = *e;
                return false;
            }
            if (const auto* ev = std::get_if<proto::LandmarkEvent>(&*m))
                if (ev->kind == proto::LandmarkEventKind::kConfirmed) ++confirmed_events_;
            const auto* s = std::get_if<proto::Slot>(&*m);
            if (!s) continue;
            held_ = *s;
            for (proto::Client* c : extra_) answer_next_slot(*c);
            if (s->phase == proto::SlotPhase::kSeal && s->slot_number == slot) return holding_ = true;
            answer(*control_, *s);
        }
    }

    void release() {
        if (holding_) answer(*control_, held_);
        holding_ = false;
    }

    // Serves the barrier to the end of the run and checks that it completed for every honest client.
    void finish_and_expect_completed() {
        release();
        while (hold_at_slot(~0ull, extra_)) {
        }
        for (auto& t : threads_) t.join();
        threads_.clear();
        EXPECT_EQ(control_end_.reason, proto::EndReason::kCompleted);
        EXPECT_EQ(control_end_.tick, kTicks);
        for (uint32_t i = 0; i < runs_.size(); ++i) {
            EXPECT_TRUE(runs_[i].ended) << runs_[i].failure;
            EXPECT_EQ(runs_[i].reason, proto::EndReason::kCompleted) << "robot " << i;
            EXPECT_EQ(runs_[i].final_tick, kTicks);
            EXPECT_EQ(runs_[i].frames, kTicks);
        }
        EXPECT_EQ(sim_->wait_exit(after(10s)), 0) << log();
    }

    std::string log() const { return sim_->stderr_text(); }

    static void answer(proto::Client& c, const proto::Slot& s) {
        proto::SlotDone d;
        d.slot_number = s.slot_number;
        d.phase = s.phase;
        d.attempt = s.attempt;
        ASSERT_TRUE(c.send(d));
    }
    static void answer_next_slot(proto::Client& c) {
        for (;;) {
            auto m = c.receive(kWaitMs);
            ASSERT_TRUE(m) << proto::to_string(m.error());
            if (const auto* s = std::get_if<proto::Slot>(&*m)) return answer(c, *s);
        }
    }

    // A connection whose Hello was refused: the handshake fails with kRejected and the notice says why.
    void expect_refused(proto::Role role, uint32_t id, uint8_t flags, const proto::Credential& cred,
                        const std::string& why) {
        auto c = proto::Client::connect("127.0.0.1", port_);
        if (!c) throw std::runtime_error("cannot connect to swarm-sim");
        auto w = c->handshake(role, id, flags, cred);
        ASSERT_FALSE(w);
        EXPECT_EQ(w.error(), proto::ProtocolError::kRejected);
        EXPECT_NE(c->error_text().find(why), std::string::npos) << c->error_text();
    }

    // Receives the Challenge on a fresh connection.
    std::pair<proto::Client, Hash> challenged() {
        auto c = proto::Client::connect("127.0.0.1", port_);
        if (!c) throw std::runtime_error("cannot connect to swarm-sim");
        auto m = c->receive(kWaitMs);
        if (!m || !std::holds_alternative<proto::Challenge>(*m)) throw std::runtime_error("no Challenge");
        return {std::move(*c), std::get<proto::Challenge>(*m).nonce};
    }

    static proto::ErrorNotice expect_notice(proto::Client& c) {
        for (;;) {
            auto m = c.receive(kWaitMs);
            if (!m) {
                ADD_FAILURE() << "no ErrorNotice: " << proto::to_string(m.error());
                return {};
            }
            if (auto* n = std::get_if<proto::ErrorNotice>(&*m)) return *n;
        }
    }

    TempDir dir_{"sim-attack"};
    std::filesystem::path scenario_ = dir_.path() / "scenario.json";
    proto::Secret secret_;
    std::unique_ptr<Process> sim_;
    uint16_t port_ = 0;
    std::vector<proto::Client> robots_;
    std::unique_ptr<proto::Client> control_;
    std::vector<RobotRun> runs_;
    std::vector<std::thread> threads_;
    std::vector<proto::Client*> extra_;
    proto::Slot held_;
    bool holding_ = false;
    proto::RunEnded control_end_;
    uint64_t confirmed_events_ = 0;

    void TearDown() override {
        // A failed assertion may leave robot threads waiting: closing the simulator ends their receives.
        if (sim_) sim_->kill_hard();
        for (auto& t : threads_) t.join();
    }
};

TEST_F(SimAttackTest, UnauthenticatedStopIsRefusedAndTheRunGoesOn) {
    start_sim();
    join_control();
    join_robots();
    start_robot_threads();
    ASSERT_TRUE(hold_at_slot(2));
    // A control Hello without a MAC, with a MAC of another secret, and one that sends Stop right behind its Hello
    // without waiting for the answer.
    expect_refused(proto::Role::kControl, 0, 0, {}, "no MAC of the control secret");
    auto other = proto::generate_secret();
    ASSERT_TRUE(other);
    expect_refused(proto::Role::kControl, 0, 0, *other, "wrong MAC");
    auto [c, nonce] = challenged();
    proto::Hello h{proto::kProtocolVersion, proto::Role::kControl, 0, 0, {}};
    proto::attach_proof(h, *other, nonce);
    bytes burst = proto::encode(h);
    burst += proto::encode(proto::Stop{});
    ASSERT_EQ(::send(c.fd(), burst.data(), burst.size(), MSG_NOSIGNAL), static_cast<ssize_t>(burst.size()));
    EXPECT_EQ(expect_notice(c).code, proto::ErrorCode::kAuthFailed);
    finish_and_expect_completed();
    EXPECT_NE(log().find("control client: the Hello carries no MAC of the control secret"), std::string::npos) << log();
    EXPECT_NE(log().find("control client: wrong MAC"), std::string::npos);
    EXPECT_EQ(log().find("asked to stop"), std::string::npos);
}

TEST_F(SimAttackTest, ForgedConfirmLandmarkIsRefused) {
    start_sim();
    join_control();
    join_robots();
    start_robot_threads();
    ASSERT_TRUE(hold_at_slot(1));
    // The attacker knows a real landmark id (the initial placement is the first ids) and tries to confirm it with a
    // forged control Hello, pipelined so that the confirmation is already in the simulator's buffer.
    for (uint32_t landmark = 0; landmark < 4; ++landmark) {
        auto [c, nonce] = challenged();
        proto::Hello h{proto::kProtocolVersion, proto::Role::kControl, proto::kHelloFlagSlotBarrier, 0, {}};
        proto::attach_proof(h, robot_key(0), nonce);  // a robot's signature is no control proof
        bytes burst = proto::encode(h);
        burst += proto::encode(proto::ConfirmLandmark{landmark});
        ASSERT_EQ(::send(c.fd(), burst.data(), burst.size(), MSG_NOSIGNAL), static_cast<ssize_t>(burst.size()));
        EXPECT_EQ(expect_notice(c).code, proto::ErrorCode::kAuthFailed);
    }
    finish_and_expect_completed();
    EXPECT_EQ(confirmed_events_, 0u);
    EXPECT_EQ(read_file(dir_.path() / "truth.csv").find("landmark_confirmed"), std::string::npos);
    EXPECT_NE(log().find("control client: the Hello carries no MAC"), std::string::npos) << log();
}

TEST_F(SimAttackTest, IdSquattingBeforeTheRealControllerIsRefused) {
    start_sim();
    join_control();
    // Robot 0's controller has not connected yet: squatters claim its id with no signature, with an outsider's
    // key, and with another robot's real key (a Byzantine robot 1 posing as robot 0).
    expect_refused(proto::Role::kRobot, 0, 0, {}, "robot 0: the Hello carries no signature");
    const PrivateKey outsider = PrivateKey::from_seed("sim-attack-test/outsider");
    expect_refused(proto::Role::kRobot, 0, 0, outsider, "signed by " + outsider.address().hex());
    expect_refused(proto::Role::kRobot, 0, 0, robot_key(1), "not by robot 0's key");
    // The refusals left robot 0 free: the real controller joins and the run completes.
    join_robots();
    start_robot_threads();
    finish_and_expect_completed();
    EXPECT_NE(log().find("closing client #"), std::string::npos);
    EXPECT_NE(log().find("robot 0: signed by " + robot_key(1).address().hex() + ", not by robot 0's key"),
              std::string::npos)
        << log();
}

TEST_F(SimAttackTest, RogueClockThatLeavesCannotEndTheRun) {
    start_sim(2);  // the control client and robot 2's node
    join_control();
    // Before the run: a rogue clock cannot stand in for the missing node (the run must not start with it).
    const PrivateKey outsider = PrivateKey::from_seed("sim-attack-test/outsider");
    expect_refused(proto::Role::kClock, 0, 0, outsider, "which is no robot's key");
    expect_refused(proto::Role::kClock, 0, 0, {}, "clock client: the Hello carries no signature");
    proto::Client node = join(proto::Role::kClock, 2, 0, robot_key(2));
    // A second clock connection with the same node key (a Byzantine node taking two barrier seats) is refused.
    expect_refused(proto::Role::kClock, 5, 0, robot_key(2), "robot 2's node");
    join_robots();
    start_robot_threads();
    ASSERT_TRUE(hold_at_slot(3, {&node}));
    // During the run: rogue clocks join and leave at once (on_disconnect is "stop": a member that leaves would end it).
    for (int i = 0; i < 3; ++i) {
        expect_refused(proto::Role::kClock, static_cast<uint32_t>(i), 0, outsider, "which is no robot's key");
        auto raw = proto::Client::connect("127.0.0.1", port_);
        ASSERT_TRUE(raw);
        raw->close();  // connects and leaves before its Hello
    }
    finish_and_expect_completed();
    EXPECT_NE(log().find("signed by " + outsider.address().hex() + ", which is no robot's key"), std::string::npos)
        << log();
    EXPECT_EQ(log().find("on_disconnect"), std::string::npos) << log();
}

TEST_F(SimAttackTest, FiveThousandIdleConnectionsAreEvictedAndTheRunGoesOn) {
    constexpr int kIdle = 5000;
    rlimit lim{};
    ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &lim), 0);
    ASSERT_GE(lim.rlim_max, static_cast<rlim_t>(kIdle + 200)) << "this test needs a descriptor limit of 5,200";
    lim.rlim_cur = std::max<rlim_t>(lim.rlim_cur, kIdle + 200);
    ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &lim), 0);

    start_sim();
    join_control();
    join_robots();
    start_robot_threads();
    ASSERT_TRUE(hold_at_slot(2));
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port_);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    std::vector<pollfd> idle;
    for (int i = 0; i < kIdle; ++i) {
        const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
        ASSERT_GE(fd, 0);
        const int rc = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
        ASSERT_TRUE(rc == 0 || errno == EINPROGRESS) << std::strerror(errno);
        idle.push_back({fd, POLLIN, 0});
    }
    // The simulator closes all but the newest 64 of them (each after its Challenge); count the closes.
    size_t closed = 0;
    std::vector<bool> done(idle.size(), false);
    const auto deadline = after(60s);
    while (closed < idle.size() - 64 && swarm::test::Clock::now() < deadline) {
        if (::poll(idle.data(), idle.size(), 200) <= 0) continue;
        for (size_t i = 0; i < idle.size(); ++i) {
            if (done[i] || !(idle[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            char buf[512];
            const ssize_t n = ::recv(idle[i].fd, buf, sizeof buf, 0);
            if (n > 0 || (n < 0 && errno == EAGAIN)) continue;
            done[i] = true;
            idle[i].events = 0;
            ++closed;
        }
    }
    EXPECT_GE(closed, idle.size() - 64);
    // What the simulator holds: its descriptors stay bounded while 5,000 sockets point at it.
    size_t sim_fds = 0;
    for ([[maybe_unused]] const auto& e :
         std::filesystem::directory_iterator("/proc/" + std::to_string(sim_->pid()) + "/fd"))
        ++sim_fds;
    EXPECT_LE(sim_fds, 64u + 2 * kRobots + 2 + 8 + 16);
    std::cout << "swarm-sim descriptors with " << kIdle << " idle sockets open: " << sim_fds << "\n";
    // An honest client still gets in while the idle sockets are held (it evicts the oldest of them).
    auto extra_control = proto::Client::join("127.0.0.1", port_, proto::Role::kControl, 0, 0, secret_, 10s);
    EXPECT_TRUE(extra_control) << extra_control.error().text;
    finish_and_expect_completed();
    for (const auto& p : idle) ::close(p.fd);
    EXPECT_NE(log().find("evicted: more than 64 connections are waiting for their Hello"), std::string::npos) << log();
    EXPECT_NE(log().find("more lines about unauthenticated clients left out"), std::string::npos);
}

TEST_F(SimAttackTest, ReplayedHelloIsRefused) {
    start_sim();
    join_control();
    // Robot 2's controller joins with a properly signed Hello, which an eavesdropper records, then leaves (before
    // the run starts, leaving is harmless).
    bytes recorded;
    {
        auto [c, nonce] = challenged();
        proto::Hello h{proto::kProtocolVersion, proto::Role::kRobot, 0, 2, {}};
        proto::attach_proof(h, robot_key(2), nonce);
        recorded = proto::encode(h);
        ASSERT_TRUE(c.send(h));
        auto w = c.receive(kWaitMs);
        ASSERT_TRUE(w && std::holds_alternative<proto::Welcome>(*w));
    }
    // The replay on a new connection (another nonce) is refused; so is a recorded control Hello.
    {
        auto [c, nonce] = challenged();
        ASSERT_EQ(::send(c.fd(), recorded.data(), recorded.size(), MSG_NOSIGNAL),
                  static_cast<ssize_t>(recorded.size()));
        const auto notice = expect_notice(c);
        EXPECT_EQ(notice.code, proto::ErrorCode::kAuthFailed);
        EXPECT_NE(notice.message.find("robot 2:"), std::string::npos) << notice.message;
    }
    {
        auto [a, nonce_a] = challenged();
        proto::Hello h{proto::kProtocolVersion, proto::Role::kControl, 0, 0, {}};
        proto::attach_proof(h, secret_, nonce_a);
        auto [b, nonce_b] = challenged();
        ASSERT_TRUE(b.send(h));
        EXPECT_EQ(expect_notice(b).code, proto::ErrorCode::kAuthFailed);
    }
    join_robots();
    start_robot_threads();
    finish_and_expect_completed();
    EXPECT_NE(log().find("robot 2 disconnected"), std::string::npos) << log();
    EXPECT_NE(log().find("closing client #"), std::string::npos);
    EXPECT_NE(log().find("control client: wrong MAC"), std::string::npos);
}

TEST_F(SimAttackTest, WithoutAKeyListOrNoAuthTheSimulatorRefusesToStart) {
    Process p({kBinary, "--port", "0"}, dir_.path() / "noauth.log");
    EXPECT_EQ(p.wait_exit(after(10s)), 2);
    EXPECT_NE(p.stderr_text().find("--no-auth"), std::string::npos) << p.stderr_text();
    std::filesystem::permissions(dir_.path() / "control.secret", std::filesystem::perms::group_read,
                                 std::filesystem::perm_options::add);
    Process q({kBinary, "--scenario", scenario_.string(), "--port", "0", "--robot-addresses",
               (dir_.path() / "robot-addresses.json").string(), "--control-secret-file",
               (dir_.path() / "control.secret").string(), "--duration-ticks", "1"},
              dir_.path() / "mode.log");
    EXPECT_EQ(q.wait_exit(after(10s)), 2);
    EXPECT_NE(q.stderr_text().find("chmod 600"), std::string::npos) << q.stderr_text();
}

}  // namespace
}  // namespace swarm::sim
