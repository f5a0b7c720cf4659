// The external (lockstep) clock: a real swarm-sim (scenarios/tiny.json with one robot, 19 block slots) drives
// three swarm-node processes started with `--clock external --sim HOST:PORT`. The test is the robot: between
// slots it submits signed transfers through different nodes' JSON-RPC before answering the frame, as a
// controller does. After the run all nodes hold the same head, every slot produced one block, every transfer is
// included once, and a second run from fresh datadirs gives exactly the same block hashes. Also with one of
// the three signers missing.
#include <gtest/gtest.h>

#include <iostream>

#include "simulator/protocol/client.hpp"
#include "tests/integration/node/devnet.hpp"

namespace swarm::test {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
namespace proto = sim::protocol;

constexpr uint64_t kTicks = 400;
constexpr uint64_t kTicksPerSlot = 20;
constexpr uint64_t kSlots = (kTicks - 1) / kTicksPerSlot;

struct RunResult {
    std::vector<std::string> block_hashes;  // blocks 1..head of node 0
    std::vector<std::string> heads;         // per node
    size_t txs = 0;
};

void write_scenario(const fs::path& path) {
    std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/tiny.json");
    json s = json::parse(in);
    s["robots"] = {{"low_drift", 1}, {"high_drift", 0}, {"malicious", 0}};
    s["time"] = {{"tick_rate_hz", 20}, {"duration_ticks", kTicks}, {"block_period_ms", 1000}};
    s["clock"] = {{"mode", "lockstep"},      {"connect_timeout_ms", 30000}, {"tick_timeout_ms", 20000},
                  {"on_disconnect", "stop"}, {"max_sync_attempts", 2000},   {"sync_retry_ms", 2}};
    std::ofstream(path) << s.dump(2);
}

void run_once(RunResult& out, size_t nodes = 3) {
    Devnet net({.signers = 3, .senders = 3, .period_s = 1, .interval_ms = 0, .genesis_timestamp = 1'700'000'000});
    write_scenario(net.dir.path() / "scenario.json");
    // Authenticated: the robot signs with signer 0's key (it is robot 0), each node with its signer key.
    json addresses = json::array();
    for (const auto& k : net.signer_keys) addresses.push_back(k.address().hex());
    std::ofstream(net.dir.path() / "robot-addresses.json") << addresses.dump();
    Process sim({SWARM_SIM_BINARY, "--scenario", (net.dir.path() / "scenario.json").string(), "--port", "0", "--mode",
                 "lockstep", "--clock-clients", std::to_string(nodes), "--robot-addresses",
                 (net.dir.path() / "robot-addresses.json").string()},
                net.dir.path() / "sim.log");
    auto listening = sim.wait_line("listening ", after(seconds(10)));
    ASSERT_TRUE(listening) << sim.stderr_text();
    const std::string address = *listening;
    const uint16_t sim_port = static_cast<uint16_t>(std::stoul(address.substr(address.rfind(':') + 1)));

    const std::vector<std::string> external = {"--clock", "external", "--sim", address, "--slot-timeout-ms", "1000"};
    std::vector<size_t> all;
    for (size_t i = 0; i < nodes; ++i) {
        ASSERT_TRUE(net.start(i, all, external));
        all.push_back(i);
    }
    ASSERT_TRUE(eventually(
        [&] {
            for (size_t i : all)
                if (net.peer_count(i) < nodes - 1) return false;
            return true;
        },
        after(seconds(10))))
        << net.logs();
    // No wall-clock sealing in this mode: nothing happens before the simulator runs.
    for (size_t i : all) EXPECT_EQ(net.head(i), 0u);

    auto robot = proto::Client::connect("127.0.0.1", sim_port);
    ASSERT_TRUE(robot);
    auto welcome = robot->handshake(proto::Role::kRobot, 0, 0, net.signer_keys[0]);
    ASSERT_TRUE(welcome) << robot->error_text() << "\n" << sim.stderr_text();
    ASSERT_EQ(welcome->ticks_per_slot, kTicksPerSlot);

    const Address sink = key_from_index(0x77, 0).address();
    std::vector<uint64_t> nonces(3, 0);
    std::vector<std::string> sent;
    bool ended = false;
    while (!ended) {
        auto m = robot->receive(20000);
        ASSERT_TRUE(m) << "simulator: " << robot->error_text() << "\n" << sim.stderr_text() << net.logs();
        if (auto* frame = std::get_if<proto::SensorFrame>(&*m)) {
            // Mid-slot: a few transfers, each through another node, answered before the Command.
            // (None after the last slot: nothing would seal them.)
            if (frame->tick % kTicksPerSlot == kTicksPerSlot / 2 && frame->tick / kTicksPerSlot < kSlots) {
                const uint64_t slot = frame->tick / kTicksPerSlot;
                for (size_t k = 0; k < 1 + slot % 3; ++k) {
                    const size_t s = (slot + k) % 3;
                    std::string error;
                    std::string h =
                        net.send((slot + 2 * k) % nodes, transfer(net.sender_keys[s], nonces[s]++, sink, slot), &error);
                    ASSERT_FALSE(h.empty()) << error;
                    sent.push_back(h);
                }
            }
            ASSERT_TRUE(robot->send(proto::Command{frame->tick, 0.0, 0.0}));
        } else if (std::holds_alternative<proto::RunEnded>(*m)) {
            ended = true;
        }
    }
    for (size_t i : all) EXPECT_EQ(net.head(i), kSlots) << "node " << i << "\n" << net.log(i);
    for (size_t i : all) {
        out.heads.push_back(net.block_hash(i, net.head(i)));
        EXPECT_EQ(out.heads[i], out.heads[0]) << "node " << i;
    }
    for (uint64_t n = 1; n <= net.head(0); ++n) out.block_hashes.push_back(net.block_hash(0, n));
    for (size_t i : all) EXPECT_TRUE(included_exactly_once(sent, net.tx_hashes(i, net.head(i)))) << "node " << i;
    out.txs = sent.size();
    EXPECT_NE(net.log(0).find("clock: connected to the simulator"), std::string::npos);
    EXPECT_NE(sim.stderr_text().find("robot 1's node) connected"), std::string::npos) << sim.stderr_text();
    EXPECT_EQ(sim.terminate(seconds(5)), 0) << sim.stderr_text();
    for (size_t i : all) EXPECT_EQ(net.stop(i), 0) << net.log(i);
}

TEST(NodeLockstepTest, ExternalClockGivesIdenticalChainsAcrossNodesAndRuns) {
    const auto t0 = Clock::now();
    RunResult first, second;
    run_once(first);
    if (HasFatalFailure()) return;
    const auto t1 = Clock::now();
    run_once(second);
    if (HasFatalFailure()) return;
    ASSERT_EQ(first.block_hashes.size(), kSlots);
    EXPECT_EQ(first.block_hashes, second.block_hashes);
    EXPECT_EQ(first.heads, second.heads);
    EXPECT_GT(first.txs, 20u);
    std::cout << "two lockstep runs: " << kSlots << " blocks, " << first.txs << " transactions, head " << first.heads[0]
              << "; " << std::chrono::duration_cast<milliseconds>(t1 - t0).count() << " ms and "
              << std::chrono::duration_cast<milliseconds>(Clock::now() - t1).count() << " ms\n";
}

// Signer 2 of 3 never runs: the blocks it is in turn for are sealed out of turn by the next signer after a step
// of the slot timeout, so the chain still gets one block per slot, and still the same one in every run.
TEST(NodeLockstepTest, MissingInTurnSignerIsReplacedDeterministically) {
    RunResult first, second;
    run_once(first, 2);
    if (HasFatalFailure()) return;
    run_once(second, 2);
    if (HasFatalFailure()) return;
    ASSERT_EQ(first.block_hashes.size(), kSlots);
    EXPECT_EQ(first.block_hashes, second.block_hashes);
}

}  // namespace
}  // namespace swarm::test
