// `swarm run` end to end: the real swarm-sim, swarm-node and swarm-robot processes on loopback with ephemeral
// ports. Lockstep runs of scenarios/tiny.json: the same seed twice gives the same head hash on every node and an
// identical summary.json; another seed gives another head. A realtime run completes with every node on one head.
// Every run is bounded (the launcher is killed after a deadline) and must leave no process behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "chain/launcher/process.hpp"

namespace swarm::chain::launcher {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RunResult {
    int exit_code = -1;
    json summary;
    json run;
    std::string dir;
};

std::string read_file(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

bool alive(pid_t pid) {
    return ::kill(pid, 0) == 0;
}

/// The binary built with the test, unless the environment names another (SWARM_NODE_BIN=..., for trying a local
/// build of one component).
std::string bin(const char* env, const char* built) {
    const char* e = std::getenv(env);
    return e != nullptr && *e != 0 ? std::string(e) : std::string(built);
}

RunResult swarm_run(const std::string& name, const std::vector<std::string>& extra, int timeout_s = 90) {
    RunResult r;
    r.dir = (fs::path(SWARM_RUN_TEST_DIR) / name).string();
    fs::remove_all(r.dir);
    fs::create_directories(fs::path(r.dir).parent_path());
    std::vector<std::string> argv{SWARM_BIN,   "run",         std::string(SWARM_SOURCE_DIR) + "/scenarios/tiny.json",
                                  "--out",     r.dir,         "--sim-bin",
                                  bin("SWARM_SIM_BIN", SWARM_SIM_BIN), "--node-bin", bin("SWARM_NODE_BIN", SWARM_NODE_BIN),
                                  "--robot-bin", bin("SWARM_ROBOT_BIN", SWARM_ROBOT_BIN), "--quiet"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto p = Process::start("swarm run " + name, argv, r.dir + ".log");
    EXPECT_TRUE(p) << (p ? "" : p.error().message);
    if (!p) return r;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
    std::optional<ExitStatus> st;
    while (!(st = p->poll()) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!st) {
        ADD_FAILURE() << name << ": swarm run did not finish within " << timeout_s << " s; log " << r.dir << ".log";
        st = p->stop(std::chrono::milliseconds(3000));
    }
    r.exit_code = st->code;
    EXPECT_EQ(st->code, 0) << name << ": " << st->describe() << "\n" << read_file(r.dir + ".log");
    try {
        r.summary = json::parse(read_file(r.dir + "/summary.json"));
        r.run = json::parse(read_file(r.dir + "/run.json"));
    } catch (const std::exception& e) {
        ADD_FAILURE() << name << ": no summary.json/run.json: " << e.what() << "\n" << read_file(r.dir + ".log");
    }
    // Every process the launcher started is gone once it has exited.
    if (r.run.contains("pids")) {
        for (const auto& pid : r.run["pids"]) {
            EXPECT_FALSE(alive(pid.get<pid_t>())) << name << ": pid " << pid;
        }
    }
    return r;
}

std::string head_of(const json& summary, size_t node) {
    if (!summary.contains("heads") || summary["heads"].size() <= node) return "";
    return summary["heads"][node].value("hash", "");
}

TEST(SwarmRunTest, LockstepIsAPureFunctionOfTheSeed) {
    const RunResult a = swarm_run("lockstep-a", {"--mode", "lockstep", "--seed", "7"});
    const RunResult b = swarm_run("lockstep-b", {"--mode", "lockstep", "--seed", "7"});
    const RunResult c = swarm_run("lockstep-c", {"--mode", "lockstep", "--seed", "8"});
    ASSERT_EQ(a.exit_code, 0);
    ASSERT_EQ(b.exit_code, 0);
    ASSERT_EQ(c.exit_code, 0);
    EXPECT_EQ(a.summary["endReason"], "completed");
    EXPECT_EQ(a.summary["finalTick"], 200);
    ASSERT_EQ(a.summary["heads"].size(), 3u);
    EXPECT_TRUE(a.summary["headsAgree"].get<bool>()) << a.summary["heads"].dump();
    EXPECT_EQ(a.summary["slotHeadDisagreements"], 0);
    // 200 ticks at 10 ticks/s with 1 s blocks: 19 slot barriers (ticks 10..190), one block each.
    EXPECT_EQ(a.summary["slots"], 19);
    EXPECT_EQ(a.summary["heads"][0]["number"], "0x13");
    for (size_t i = 0; i < 3; ++i) EXPECT_EQ(head_of(a.summary, i), head_of(b.summary, i));
    EXPECT_EQ(a.summary.dump(2), b.summary.dump(2));
    EXPECT_NE(head_of(a.summary, 0), head_of(c.summary, 0));
    EXPECT_NE(a.summary["genesisHash"], c.summary["genesisHash"]);  // other seed, other keys
    // The robots reported: some token balance moved away from the initial 100 tokens.
    bool moved = false;
    for (const auto& bal : a.summary["finalBalances"]) {
        ASSERT_TRUE(bal.contains("tokens")) << "balanceOf failed: " << a.summary["finalBalances"].dump();
        moved |= bal["tokens"] != "100000000000000000000";
    }
    EXPECT_TRUE(moved) << a.summary["finalBalances"].dump();
    // Files the run leaves behind.
    for (const char* f : {"genesis.json", "keys/robot-0.json", "progress.csv", "balances.csv", "landmarks.csv",
                          "truth.csv", "sim.log", "node-0.log", "robot-2.log"})
        EXPECT_TRUE(fs::exists(a.dir + "/" + f)) << f;
    EXPECT_TRUE(fs::is_directory(a.dir + "/node-1/data"));
}

TEST(SwarmRunTest, RealtimeRunCompletes) {
    const RunResult r = swarm_run("realtime", {"--mode", "realtime", "--duration-ticks", "40"});
    ASSERT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.summary["endReason"], "completed");
    EXPECT_EQ(r.summary["mode"], "realtime");
    ASSERT_EQ(r.summary["heads"].size(), 3u);
    const double rtf = r.run["realtimeFactor"].get<double>();
    EXPECT_GT(rtf, 0.3);
    EXPECT_LT(rtf, 1.5);
}

TEST(SwarmRunTest, BadScenarioExitsTwoNamingTheField) {
    const std::string dir = (fs::path(SWARM_RUN_TEST_DIR) / "bad").string();
    fs::create_directories(dir);
    std::ofstream(dir + "/bad.json") << R"({"robots": {"low_drif": 2}})";
    auto p = Process::start("swarm run bad", {SWARM_BIN, "run", dir + "/bad.json", "--out", dir + "/out"},
                            dir + "/bad.log");
    ASSERT_TRUE(p);
    std::optional<ExitStatus> st;
    for (int i = 0; i < 400 && !(st = p->poll()); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
    ASSERT_TRUE(st);
    EXPECT_EQ(st->code, 2);
    EXPECT_NE(read_file(dir + "/bad.log").find("low_drif"), std::string::npos) << read_file(dir + "/bad.log");
}

TEST(SwarmRunTest, DeadNodeStopsTheRunNamingItsLog) {
    // A node binary that dies at once: the launcher must fail, name the node and its log, and stop the rest.
    const std::string dir = (fs::path(SWARM_RUN_TEST_DIR) / "dead").string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string fake = dir + "/fake-node";
    std::ofstream(fake) << "#!/bin/sh\necho 'error: this node gives up' >&2\nexit 4\n";
    fs::permissions(fake, fs::perms::owner_all);
    auto p = Process::start("swarm run dead",
                            {SWARM_BIN, "run", std::string(SWARM_SOURCE_DIR) + "/scenarios/tiny.json", "--out",
                             dir + "/out", "--sim-bin", SWARM_SIM_BIN, "--node-bin", fake, "--robot-bin",
                             SWARM_ROBOT_BIN, "--quiet"},
                            dir + "/dead.log");
    ASSERT_TRUE(p);
    std::optional<ExitStatus> st;
    for (int i = 0; i < 800 && !(st = p->poll()); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
    ASSERT_TRUE(st);
    EXPECT_EQ(st->code, 1);
    const std::string log = read_file(dir + "/dead.log");
    EXPECT_NE(log.find("node 0 (exit status 4), log " + dir + "/out/node-0.log"), std::string::npos) << log;
    EXPECT_NE(log.find("this node gives up"), std::string::npos) << log;
}

}  // namespace
}  // namespace swarm::chain::launcher
