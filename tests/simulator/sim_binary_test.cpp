// Runs the real swarm-sim binary on ephemeral loopback ports. Every process started here is stopped (SimProcess).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "simulator/protocol/client.hpp"
#include "simulator/protocol/codec.hpp"
#include "tests/simulator/sim_process.hpp"
#include "tests/simulator/test_controller.hpp"

namespace swarm::sim {
namespace {

namespace proto = protocol;
using testing_support::SimProcess;
using testing_support::TestController;

const std::string kBinary = SWARM_SIM_BINARY;

std::string scenario(const char* name) {
    return std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name;
}

std::filesystem::path temp_dir() {
    return std::filesystem::temp_directory_path() / ("swarm-sim-test-" + std::to_string(::getpid()));
}

std::string temp_path(const std::string& name) {
    std::filesystem::create_directories(temp_dir());
    return (temp_dir() / name).string();
}

// Removes this process's scratch directory (truth files, logs) after the last test.
class ScratchCleanup : public ::testing::Environment {
  public:
    void TearDown() override {
        std::error_code ignored;
        std::filesystem::remove_all(temp_dir(), ignored);
    }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void digest(uint64_t& h, const proto::Message& m) {
    const bytes b = proto::encode(m);
    testing_support::fnv1a(h, b.data(), b.size());
}

struct DriveResult {
    uint64_t digest = 0xcbf29ce484222325ULL;
    uint64_t frames = 0;
    uint64_t landmark_events = 0;
    uint64_t slot_reports = 0;
    uint64_t confirmations_sent = 0;
    bool all_ended = false;
    proto::EndReason reason = proto::EndReason::kCompleted;
    uint64_t final_tick = 0;
    std::string failure;
};

// Handles the barrier control client at slot `slot`: answers sync and seal; every 10th slot it first asks for the
// true landmarks and confirms one of them (so relocations happen at deterministic ticks). Returns false when the
// run ended instead.
bool serve_slot(proto::Client& control, uint64_t slot, DriveResult& r) {
    for (;;) {
        auto m = control.receive(10000);
        if (!m) {
            r.failure = "control receive: " + std::string(proto::to_string(m.error()));
            return false;
        }
        digest(r.digest, *m);
        if (std::holds_alternative<proto::RunEnded>(*m)) return false;
        if (std::holds_alternative<proto::LandmarkEvent>(*m)) ++r.landmark_events;
        if (std::holds_alternative<proto::SlotReport>(*m)) ++r.slot_reports;
        const auto* s = std::get_if<proto::Slot>(&*m);
        if (!s) continue;
        if (s->slot_number != slot) {
            r.failure = "unexpected slot " + std::to_string(s->slot_number);
            return false;
        }
        if (s->phase == proto::SlotPhase::kSeal && slot % 10 == 0) {
            (void)control.send(proto::QueryLandmarks{});
            for (;;) {
                auto l = control.receive(10000);
                if (!l) return false;
                digest(r.digest, *l);
                if (std::holds_alternative<proto::LandmarkEvent>(*l)) ++r.landmark_events;
                if (const auto* list = std::get_if<proto::LandmarkList>(&*l)) {
                    const auto& pick = list->landmarks[slot / 10 % list->landmarks.size()];
                    (void)control.send(proto::ConfirmLandmark{pick.landmark_id});
                    ++r.confirmations_sent;
                    break;
                }
            }
        }
        proto::SlotDone d;
        d.slot_number = s->slot_number;
        d.phase = s->phase;
        d.attempt = s->attempt;
        d.head_hash.bytes[0] = static_cast<uint8_t>(slot);
        (void)control.send(d);
        if (s->phase == proto::SlotPhase::kSeal) return true;
    }
}

// One robot connection driven by its own thread (as a controller process would), until RunEnded.
struct RobotRun {
    uint64_t digest = 0xcbf29ce484222325ULL;
    uint64_t frames = 0;
    bool ended = false;
    proto::EndReason reason = proto::EndReason::kCompleted;
    uint64_t final_tick = 0;
    std::string failure;
};

void run_robot(proto::Client& c, uint32_t id, RobotRun& r) {
    TestController controller(id);
    for (uint64_t t = 0;; ++t) {
        auto m = c.receive(10000);
        if (!m) {
            r.failure = "robot " + std::to_string(id) + " receive: " + std::string(proto::to_string(m.error()));
            return;
        }
        digest(r.digest, *m);
        if (const auto* e = std::get_if<proto::RunEnded>(&*m)) {
            r.ended = true;
            r.reason = e->reason;
            r.final_tick = e->tick;
            return;
        }
        const auto* f = std::get_if<proto::SensorFrame>(&*m);
        if (!f || f->tick != t) {
            r.failure = "robot " + std::to_string(id) + ": expected the frame of tick " + std::to_string(t);
            return;
        }
        ++r.frames;
        if (!c.send(controller.decide(*f))) {
            r.failure = "robot send";
            return;
        }
    }
}

// Connects one barrier control client and `robots` robots (in id order, so the control client's event stream is
// deterministic), drives every robot from its own thread and serves the slot barrier from this one.
DriveResult drive(uint16_t port, uint32_t robots) {
    DriveResult r;
    auto control = proto::Client::connect("127.0.0.1", port);
    if (!control) return r.failure = "control connect", r;
    auto cw = control->handshake(proto::Role::kControl, 0, proto::kHelloFlagSlotBarrier);
    if (!cw) return r.failure = "control handshake", r;
    std::vector<proto::Client> clients;
    for (uint32_t id = 0; id < robots; ++id) {
        auto c = proto::Client::connect("127.0.0.1", port);
        if (!c) return r.failure = "robot connect", r;
        auto w = c->handshake(proto::Role::kRobot, id);
        if (!w) return r.failure = "robot handshake: " + c->error_text(), r;
        digest(r.digest, *w);
        clients.push_back(std::move(*c));
    }
    std::vector<RobotRun> runs(robots);
    std::vector<std::thread> threads;
    for (uint32_t id = 0; id < robots; ++id)
        threads.emplace_back(run_robot, std::ref(clients[id]), id, std::ref(runs[id]));
    for (uint64_t slot = 1; serve_slot(*control, slot, r); ++slot) {
    }
    for (auto& t : threads) t.join();
    for (const RobotRun& run : runs) {
        if (r.failure.empty() && !run.failure.empty()) r.failure = run.failure;
        testing_support::fnv1a(r.digest, reinterpret_cast<const uint8_t*>(&run.digest), sizeof run.digest);
        r.frames += run.frames;
        r.final_tick = run.final_tick;
        r.reason = run.reason;
    }
    r.all_ended = std::all_of(runs.begin(), runs.end(), [](const RobotRun& run) { return run.ended; });
    return r;
}

TEST(SimBinaryTest, FifteenRobotsTenThousandTicksTwiceGiveIdenticalOutput) {
    // The small arena with landmarks that move on confirmation (the bundled file keeps them in place).
    std::string text = read_file(scenario("small-arena.json"));
    const std::string off = "\"relocate_on_confirm\": false";
    const size_t at = text.find(off);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, off.size(), "\"relocate_on_confirm\": true");
    const std::string relocating = temp_path("small-arena-relocating.json");
    std::ofstream(relocating) << text;
    std::string truth[2];
    DriveResult results[2];
    for (int run = 0; run < 2; ++run) {
        truth[run] = temp_path("truth-" + std::to_string(run) + ".csv");
        auto sim = SimProcess::start(kBinary,
                                     {"--scenario", relocating, "--no-auth", "--port", "0", "--duration-ticks", "10000",
                                      "--sample-every", "1", "--clock-clients", "1", "--truth-out", truth[run]},
                                     temp_path("stderr-" + std::to_string(run) + ".log"));
        ASSERT_TRUE(sim);
        const uint16_t port = sim->read_port();
        ASSERT_NE(port, 0) << sim->stderr_text();
        results[run] = drive(port, 15);
        ASSERT_EQ(results[run].failure, "") << sim->stderr_text();
        EXPECT_EQ(sim->wait(20000), 0) << sim->stderr_text();
        EXPECT_EQ(sim->read_line(1000), "ended completed tick=10000");
    }
    for (const auto& r : results) {
        EXPECT_TRUE(r.all_ended);
        EXPECT_EQ(r.reason, proto::EndReason::kCompleted);
        EXPECT_EQ(r.final_tick, 10000u);
        EXPECT_EQ(r.frames, 15u * 10000u);
        EXPECT_EQ(r.slot_reports, 499u);  // slots 1..499 (tick 10000 ends the run instead)
        EXPECT_EQ(r.confirmations_sent, 49u);
        EXPECT_GE(r.landmark_events, 3u * 49u);  // confirmed, removed, placed per confirmation
    }
    EXPECT_EQ(results[0].digest, results[1].digest);
    const std::string a = read_file(truth[0]);
    const std::string b = read_file(truth[1]);
    ASSERT_GT(a.size(), 1000000u);
    EXPECT_TRUE(a == b) << "ground truth files differ";
    EXPECT_NE(a.find(",landmark_removed,"), std::string::npos);
    EXPECT_TRUE(a.ends_with("\n10000,1000000,end,,,,,\n"));
}

TEST(SimBinaryTest, ValidateNamesTheBadField) {
    const std::string bad = temp_path("bad.json");
    std::ofstream(bad) << R"({"landmarks": {"visible_range_m": 0.4, "scrutable_rnage_m": 0.1}})";
    auto sim = SimProcess::start(kBinary, {"--scenario", bad, "--validate"}, temp_path("validate.log"));
    ASSERT_TRUE(sim);
    EXPECT_EQ(sim->wait(10000), 2);
    EXPECT_NE(sim->stderr_text().find("landmarks.scrutable_rnage_m: unknown field"), std::string::npos)
        << sim->stderr_text();

    auto ok = SimProcess::start(kBinary, {"--scenario", scenario("tiny.json"), "--validate", "--print-scenario"},
                                temp_path("validate-ok.log"));
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->read_line(5000), "{");
    EXPECT_EQ(ok->wait(10000), 0);

    auto override_bad = SimProcess::start(kBinary, {"--scenario", scenario("tiny.json"), "--sample-every", "0"},
                                          temp_path("validate-override.log"));
    ASSERT_TRUE(override_bad);
    EXPECT_EQ(override_bad->wait(10000), 2);
    EXPECT_NE(override_bad->stderr_text().find("truth.sample_every: must be >= 1"), std::string::npos);

    auto bad_ext = SimProcess::start(kBinary, {"--truth-out", temp_path("truth.txt")}, temp_path("ext.log"));
    ASSERT_TRUE(bad_ext);
    EXPECT_EQ(bad_ext->wait(10000), 2);

    auto help = SimProcess::start(kBinary, {"--help"}, temp_path("help.log"));
    ASSERT_TRUE(help);
    auto first = help->read_line(5000);
    ASSERT_TRUE(first);
    EXPECT_NE(first->find("swarm-sim"), std::string::npos);
    EXPECT_EQ(help->wait(10000), 0);
}

TEST(SimBinaryTest, SigtermWhileWaitingShutsDownCleanly) {
    const std::string truth = temp_path("sigterm.jsonl");
    auto sim = SimProcess::start(kBinary, {"--scenario", scenario("tiny.json"), "--no-auth", "--truth-out", truth},
                                 temp_path("sigterm.log"));
    ASSERT_TRUE(sim);
    ASSERT_NE(sim->read_port(), 0);
    sim->signal(SIGTERM);
    EXPECT_EQ(sim->wait(10000), 0) << sim->stderr_text();
    EXPECT_EQ(sim->read_line(1000), "ended interrupted tick=0");
    const std::string t = read_file(truth);
    EXPECT_NE(t.find("{\"record\":\"end\",\"tick\":0,\"time_ms\":0,\"reason\":\"interrupted\"}"), std::string::npos)
        << t;
}

TEST(SimBinaryTest, SigintWhileRunningEndsEveryConnection) {
    auto sim =
        SimProcess::start(kBinary, {"--scenario", scenario("tiny.json"), "--no-auth", "--duration-ticks", "1000000"},
                          temp_path("sigint.log"));
    ASSERT_TRUE(sim);
    const uint16_t port = sim->read_port();
    ASSERT_NE(port, 0);
    std::vector<proto::Client> robots;
    for (uint32_t id = 0; id < 3; ++id) {
        auto c = proto::Client::connect("127.0.0.1", port);
        ASSERT_TRUE(c);
        ASSERT_TRUE(c->handshake(proto::Role::kRobot, id));
        robots.push_back(std::move(*c));
    }
    for (uint64_t t = 0; t < 20; ++t)
        for (auto& c : robots) {
            auto m = c.receive(5000);
            ASSERT_TRUE(m && std::holds_alternative<proto::SensorFrame>(*m));
            ASSERT_TRUE(c.send(proto::Command{t, 0.1, 0.0}));
        }
    sim->signal(SIGINT);
    for (auto& c : robots) {
        for (;;) {
            auto m = c.receive(5000);
            ASSERT_TRUE(m) << proto::to_string(m.error());
            if (const auto* e = std::get_if<proto::RunEnded>(&*m)) {
                EXPECT_EQ(e->reason, proto::EndReason::kInterrupted);
                EXPECT_EQ(e->tick, 20u);
                break;
            }
        }
        auto closed = c.receive(5000);
        ASSERT_FALSE(closed);
        EXPECT_EQ(closed.error(), proto::ProtocolError::kConnectionClosed);
    }
    EXPECT_EQ(sim->wait(10000), 0) << sim->stderr_text();
}

}  // namespace
}  // namespace swarm::sim
