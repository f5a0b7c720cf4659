#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "chain/blockchain/blockchain.hpp"
#include "chain/launcher/genesis_writer.hpp"
#include "chain/launcher/nodes.hpp"
#include "chain/launcher/process.hpp"
#include "chain/natives/natives.hpp"

namespace swarm::chain::launcher {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string temp_dir(const std::string& name) {
    const fs::path p = fs::temp_directory_path() / ("swarm-launcher-test-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
}

std::string write_scenario(const std::string& dir, const std::string& text) {
    const std::string path = dir + "/scenario.json";
    std::ofstream(path) << text;
    return path;
}

TEST(GenesisWriterTest, SameSeedSameGenesisOtherSeedOther) {
    GenesisOptions o;
    o.robots = 4;
    o.seed = 9;
    auto a = make_genesis(o);
    auto b = make_genesis(o);
    ASSERT_TRUE(a) << a.error().message;
    ASSERT_TRUE(b);
    EXPECT_EQ(a->genesis.dump(), b->genesis.dump());
    o.seed = 10;
    auto c = make_genesis(o);
    ASSERT_TRUE(c);
    EXPECT_NE(a->robots[0].address, c->robots[0].address);
    EXPECT_NE(*genesis_hash(a->genesis), *genesis_hash(c->genesis));
    EXPECT_EQ(robot_key(9, 2).address(), a->robots[2].address);
}

TEST(GenesisWriterTest, SignersFundedAndNativesInstalled) {
    GenesisOptions o;
    o.robots = 3;
    o.period_s = 1;
    o.chain_id = 4242;
    auto plan = make_genesis(o);
    ASSERT_TRUE(plan) << plan.error().message;
    const json& g = plan->genesis;
    EXPECT_EQ(g["config"]["chainId"], 4242);
    EXPECT_EQ(g["config"]["clique"]["period"], 1);
    ASSERT_EQ(g["signers"].size(), 3u);
    std::set<std::string> signers;
    for (const auto& s : g["signers"]) signers.insert(s.get<std::string>());
    for (const auto& r : plan->robots) {
        EXPECT_TRUE(signers.contains(r.address.hex()));
        EXPECT_TRUE(g["alloc"].contains(r.address.hex()));
    }
    const json& token = g["native"][0];
    EXPECT_EQ(token["kind"], "swarm:token");
    EXPECT_EQ(token["address"], "0x0000000000000000000000000000000000005001");
    EXPECT_EQ(token["params"]["minter"], "0x0000000000000000000000000000000000005002");
    EXPECT_EQ(token["params"]["balances"].size(), 3u);
    if (natives::is_known_kind(natives::kTaskTreeKind)) {
        ASSERT_EQ(g["native"].size(), 2u);
        EXPECT_EQ(g["native"][1]["kind"], "swarm:task_tree");
        EXPECT_EQ(g["native"][1]["params"]["swarm_size"], 3);
        EXPECT_EQ(g["native"][1]["params"]["mode"], "H");
    }

    // The node computes the same genesis hash and sees the token's supply.
    auto parsed = parse_genesis(g.dump());
    ASSERT_TRUE(parsed) << parsed.error().message;
    auto chain = Blockchain::open(*parsed);
    ASSERT_TRUE(chain) << chain.error().message;
    EXPECT_EQ((*chain)->genesis_hash(), *genesis_hash(g));
    const uint256 per_robot = uint256{100} * uint256{1'000'000'000'000'000'000u};
    EXPECT_EQ((*chain)->storage(natives::token_address(), uint256{2}), per_robot * uint256{3});
}

TEST(GenesisWriterTest, ScenarioGivesRobotsPeriodAndMode) {
    const std::string dir = temp_dir("scenario");
    const std::string path = write_scenario(
        dir, R"({"seed":5,"time":{"block_period_ms":3000},"robots":{"low_drift":2,"high_drift":1,"malicious":1},
                 "chain":{"contract":"M","link_tolerance_m":0.05,"distance_scale_m":0.02,
                          "free_length_scale_m":0.1,"consensus_removal_blocks":3}})");
    GenesisOptions o;
    o.scenario_path = path;
    auto plan = make_genesis(o);
    ASSERT_TRUE(plan) << plan.error().message;
    EXPECT_EQ(plan->robots.size(), 4u);
    EXPECT_EQ(plan->period_s, 3u);
    EXPECT_EQ(plan->mode, "M");
    EXPECT_EQ(plan->robots[0].address, robot_key(5, 0).address());  // the scenario's seed
    if (plan->has_task_tree) {
        EXPECT_EQ(plan->genesis["native"][1]["params"]["mode"], "M");
        EXPECT_EQ(plan->genesis["native"][1]["params"]["root_tolerance_um"], 50000);
        EXPECT_EQ(plan->genesis["native"][1]["params"]["landmark_tolerance_um"], 50000);
        EXPECT_EQ(plan->genesis["native"][1]["params"]["distance_scale_um"], 20000);
        EXPECT_EQ(plan->genesis["native"][1]["params"]["free_length_scale_um"], 100000);
        EXPECT_EQ(plan->genesis["native"][1]["params"]["removal_delay_blocks"], 3);
    }
    o.mode = "H";  // the flag wins over the scenario
    auto h = make_genesis(o);
    ASSERT_TRUE(h);
    EXPECT_EQ(h->mode, "H");
    fs::remove_all(dir);
}

TEST(GenesisWriterTest, ClearErrors) {
    const std::string dir = temp_dir("errors");
    GenesisOptions o;
    o.scenario_path = write_scenario(dir, R"({"time":{"block_period_ms":1500,"tick_rate_hz":10}})");
    auto r = make_genesis(o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message,
              "scenario time.block_period_ms: the chain's Clique period is whole seconds (got 1500 ms)");
    o.scenario_path = write_scenario(dir, R"({"robots":{"low_drift":2,"high_drift":0}})");
    o.robots = 5;
    r = make_genesis(o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, "--robots 5 differs from the scenario's 2 robots");
    o.scenario_path = write_scenario(dir, R"({"robots":{"low_drif":2}})");
    r = make_genesis(o);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("low_drif"), std::string::npos) << r.error().message;
    o = GenesisOptions{};
    o.mode = "X";
    r = make_genesis(o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, "--mode: must be H or M (got \"X\")");
    fs::remove_all(dir);
}

TEST(GenesisWriterTest, WritesGenesisAndKeyFiles) {
    const std::string dir = temp_dir("write");
    GenesisOptions o;
    o.robots = 2;
    auto plan = make_genesis(o);
    ASSERT_TRUE(plan);
    ASSERT_TRUE(write_genesis(*plan, dir));
    std::ifstream g(dir + "/genesis.json");
    const json doc = json::parse(g);
    EXPECT_EQ(doc, plan->genesis);
    for (uint32_t i = 0; i < 2; ++i) {
        const std::string path = key_file_path(dir, i);
        EXPECT_EQ(path, dir + "/keys/robot-" + std::to_string(i) + ".json");
        std::ifstream k(path);
        const json key = json::parse(k);
        auto secret = from_hex(key["privateKey"].get<std::string>());
        ASSERT_TRUE(secret);
        auto pk = PrivateKey::from_bytes(*secret);
        ASSERT_TRUE(pk);
        EXPECT_EQ(pk->address().hex(), key["address"].get<std::string>());
        EXPECT_EQ(pk->address(), plan->robots[i].address);
        EXPECT_EQ(fs::status(path).permissions() & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
    }
    // The simulator's --robot-addresses list: robot i's address at index i.
    std::ifstream a(robot_addresses_path(dir));
    const json addresses = json::parse(a);
    ASSERT_EQ(addresses.size(), 2u);
    for (uint32_t i = 0; i < 2; ++i) EXPECT_EQ(addresses[i].get<std::string>(), plan->robots[i].address.hex());
    // Rewriting narrows a key file that had become readable by others before a byte of it is written.
    fs::permissions(key_file_path(dir, 0), fs::perms::others_read, fs::perm_options::add);
    ASSERT_TRUE(write_genesis(*plan, dir));
    EXPECT_EQ(fs::status(key_file_path(dir, 0)).permissions() & fs::perms::others_all, fs::perms::none);
    EXPECT_NE(describe(*plan, dir).find("robot 1"), std::string::npos);
    fs::remove_all(dir);
}

TEST(ProcessTest, ExitStatusAndLog) {
    const std::string dir = temp_dir("process");
    auto p = Process::start("echo", {"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, dir + "/echo.log");
    ASSERT_TRUE(p) << p.error().message;
    const ExitStatus st = p->stop(std::chrono::milliseconds(5000));  // waits for the exit (it may already be done)
    EXPECT_TRUE(st.code == 3 || st.signal == SIGTERM) << st.describe();
    auto again = Process::start("exit3", {"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, dir + "/exit3.log");
    ASSERT_TRUE(again);
    std::optional<ExitStatus> done;
    for (int i = 0; i < 500 && !done; ++i) {
        done = again->poll();
        if (!done) usleep(10'000);
    }
    ASSERT_TRUE(done);
    EXPECT_EQ(done->code, 3);
    EXPECT_EQ(done->describe(), "exit status 3");
    size_t offset = 0;
    const auto lines = read_new_lines(dir + "/exit3.log", offset);
    EXPECT_EQ(lines, (std::vector<std::string>{"out", "err"}));
    EXPECT_TRUE(read_new_lines(dir + "/exit3.log", offset).empty());
    fs::remove_all(dir);
}

TEST(ProcessTest, StopKillsTheGroupAfterTheGrace) {
    const std::string dir = temp_dir("stop");
    // The shell ignores SIGTERM and so does its child: only SIGKILL (to the whole group) ends them.
    auto p = Process::start("stubborn", {"/bin/sh", "-c", "trap '' TERM; sleep 30 & wait"}, dir + "/s.log");
    ASSERT_TRUE(p);
    usleep(100'000);
    const auto t0 = std::chrono::steady_clock::now();
    const ExitStatus st = p->stop(std::chrono::milliseconds(200));
    EXPECT_EQ(st.signal, SIGKILL) << st.describe();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
    // No process of the group is left (the orphaned sleep may take a moment to be reaped by init).
    bool gone = false;
    for (int i = 0; i < 200 && !gone; ++i) {
        gone = ::kill(-p->pid(), 0) != 0;
        if (!gone) usleep(10'000);
    }
    EXPECT_TRUE(gone);
    fs::remove_all(dir);
}

TEST(ProcessTest, MissingExecutableExits127) {
    const std::string dir = temp_dir("missing");
    auto p = Process::start("ghost", {"/nonexistent/binary"}, dir + "/g.log");
    ASSERT_TRUE(p);
    std::optional<ExitStatus> done;
    for (int i = 0; i < 500 && !done; ++i) {
        done = p->poll();
        if (!done) usleep(10'000);
    }
    ASSERT_TRUE(done);
    EXPECT_EQ(done->code, 127);
    EXPECT_EQ(tail_lines(dir + "/g.log", 1), std::vector<std::string>{"exec failed"});
    fs::remove_all(dir);
}

TEST(ProcessTest, ReadNewLinesKeepsPartialLines) {
    const std::string dir = temp_dir("lines");
    const std::string path = dir + "/l.log";
    std::ofstream(path) << "rpc 127.0.0.1:1\npartial";
    size_t offset = 0;
    EXPECT_EQ(read_new_lines(path, offset), std::vector<std::string>{"rpc 127.0.0.1:1"});
    std::ofstream(path, std::ios::app) << " line\n";
    EXPECT_EQ(read_new_lines(path, offset), std::vector<std::string>{"partial line"});
    fs::remove_all(dir);
}

TEST(NodesTest, PortLinesEvenAfterAPartialLogLine) {
    EXPECT_EQ(port_line("rpc 127.0.0.1:8545", "rpc "), 8545);
    EXPECT_EQ(port_line("p2p 127.0.0.1:30303\r", "p2p "), 30303);
    EXPECT_EQ(port_line("info: p2p: listening on port 35183rpc 127.0.0.1:37943", "rpc "), 37943);
    EXPECT_EQ(port_line("info: p2p: listening on port 35183", "p2p "), 0);
    EXPECT_EQ(port_line("info: p2p: peer 1 127.0.0.1:34603 connected", "p2p "), 0);
    EXPECT_EQ(port_line("rpc 127.0.0.1:0", "rpc "), 0);
    EXPECT_EQ(port_line("rpc 127.0.0.1:70000", "rpc "), 0);
    EXPECT_EQ(port_line("rpc localhost:1", "rpc "), 0);
}

TEST(NodesTest, FindBinaryNamesWhatItTried) {
    auto r = find_binary("", "ghost", {"no-such-binary"});
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("cannot find ghost (tried "), std::string::npos);
    EXPECT_NE(r.error().message.find("--ghost-bin"), std::string::npos);
    auto sh = find_binary("/bin/sh", "sh", {});
    ASSERT_TRUE(sh);
    const std::string dir = temp_dir("find");
    std::ofstream(dir + "/plain") << "not a program";
    fs::permissions(dir + "/plain", fs::perms::owner_read | fs::perms::owner_write);
    auto bad = find_binary(dir + "/plain", "x", {});
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().message, "x: " + dir + "/plain is not an executable file");
    fs::remove_all(dir);
}

TEST(NodesTest, AbiFilesAreSolcShaped) {
    const std::string dir = temp_dir("abi");
    auto paths = write_abi_files(dir);
    ASSERT_TRUE(paths) << paths.error().message;
    std::ifstream in((*paths)["token"].get<std::string>());
    const json abi = json::parse(in);
    ASSERT_TRUE(abi.is_array());
    bool balance_of = false;
    for (const auto& e : abi) balance_of |= e.value("name", "") == "balanceOf";
    EXPECT_TRUE(balance_of);
    const json c = contracts_json(*paths);
    EXPECT_EQ(c["token"]["address"], "0x0000000000000000000000000000000000005001");
    fs::remove_all(dir);
}

}  // namespace
}  // namespace swarm::chain::launcher

namespace swarm::chain::launcher {
namespace {

TEST(DialTargetsTest, PowersOfTwoBackKeepAHundredNodesConnectedUnderThePeerLimit) {
    EXPECT_TRUE(dial_targets(0).empty());
    EXPECT_EQ(dial_targets(1), (std::vector<size_t>{0}));
    EXPECT_EQ(dial_targets(5), (std::vector<size_t>{1, 3, 4}));
    for (size_t n : {15u, 100u, 128u}) {
        std::vector<std::vector<size_t>> adj(n);
        for (size_t i = 0; i < n; ++i)
            for (size_t t : dial_targets(i)) {
                adj[i].push_back(t);
                adj[t].push_back(i);
            }
        size_t widest = 0;
        for (const auto& a : adj) widest = std::max(widest, a.size());
        EXPECT_LE(widest, 16u) << n << " nodes";  // swarm-node's peer limit
        std::vector<bool> seen(n, false);
        std::vector<size_t> stack{0};
        seen[0] = true;
        while (!stack.empty()) {
            const size_t v = stack.back();
            stack.pop_back();
            for (size_t w : adj[v])
                if (!seen[w]) {
                    seen[w] = true;
                    stack.push_back(w);
                }
        }
        EXPECT_EQ(std::count(seen.begin(), seen.end(), true), static_cast<long>(n)) << n << " nodes";
    }
}

}  // namespace
}  // namespace swarm::chain::launcher
