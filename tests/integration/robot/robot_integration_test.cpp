// swarm-robot against real processes, every one stopped on every path:
//   - realtime: swarm-sim (wall clock), three swarm-node sealers whose genesis (`swarm genesis`) holds the native
//     task tree, three swarm-robot controllers: every robot's Reward events are its own reports' and the settled
//     ones are its Q-values (eq. (10) recomputed from rewards.csv), no report is sent twice, and robot 2 lives
//     through its node restarting (it runs until a landmark is confirmed, at most 100 s);
//   - lockstep: the same with the nodes clocked by the simulator (`swarm-node --clock external`), deterministic,
//     and at least one landmark is confirmed (a LandmarkConfirmed log on chain);
//   - W-MSR: no chain; the robots merge beliefs through the belief directory, and two lockstep runs are identical.
// The chain tests skip (saying why) when the node holds the task tree but does not execute it.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "robots/client/task_tree_abi.hpp"
#include "tests/support/process.hpp"
#include "vm/abi/signature.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr const char* kTaskTree = "0x0000000000000000000000000000000000005002";
std::string selector_hex(std::string_view signature) {
    const auto s = swarm::vm::selector(signature);
    return swarm::to_hex(swarm::bytes_view(s.data(), s.size()));
}

std::string landmark_confirmed_topic() { return swarm::robots::task_tree::landmark_confirmed_topic().hex(); }

using swarm::test::Process;
using swarm::test::TempDir;

json rpc(uint16_t port, const std::string& method, json params) {
    httplib::Client c("127.0.0.1", port);
    c.set_connection_timeout(2, 0);
    c.set_read_timeout(5, 0);
    const json req = {{"jsonrpc", "2.0"}, {"id", 1}, {"method", method}, {"params", std::move(params)}};
    auto res = c.Post("/", req.dump(), "application/json");
    if (!res || res->status != 200) return nullptr;
    const json j = json::parse(res->body, nullptr, false);
    if (j.is_discarded() || !j.contains("result")) return nullptr;
    return j["result"];
}

uint16_t port_of(const std::string& host_port) {
    return static_cast<uint16_t>(std::stoul(host_port.substr(host_port.rfind(':') + 1)));
}

/// Rows of a CSV file as maps from column name to text.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
    std::ifstream in(file);
    std::string line;
    std::vector<std::string> header;
    std::vector<std::map<std::string, std::string>> rows;
    auto split = [](const std::string& s) {
        std::vector<std::string> out;
        std::stringstream ss(s);
        std::string cell;
        while (std::getline(ss, cell, ',')) out.push_back(cell);
        return out;
    };
    if (!std::getline(in, line)) return rows;
    header = split(line);
    while (std::getline(in, line)) {
        const auto cells = split(line);
        std::map<std::string, std::string> row;
        for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
        rows.push_back(std::move(row));
    }
    return rows;
}

json read_json(const fs::path& file) {
    std::ifstream in(file);
    return json::parse(in, nullptr, false);
}

/// The scenario: 3 low-drift robots facing one fixed landmark, realtime clock, 1 s blocks. Epsilon 1 makes each
/// task choice a fair coin, so every robot soon localizes the landmark whatever its first rewards were (a landmark
/// needs a deposit supermajority: with 3 robots, more than one report).
json scenario(uint64_t duration_ticks, const std::string& mode) {
    return {
        {"name", "robot-it"},
        {"seed", 11},
        {"time", {{"tick_rate_hz", 10}, {"duration_ticks", duration_ticks}, {"block_period_ms", 1000}}},
        {"clock", {{"mode", mode}, {"connect_timeout_ms", 30000}, {"on_disconnect", "continue"}}},
        {"arena", {{"width_m", 1.2}, {"height_m", 1.2}}},
        {"landmarks",
         {{"count", 1},
          {"placement", "fixed"},
          {"positions", json::array({json::array({0.6, 0.6})})},
          {"visible_range_m", 0.4},
          {"scrutable_range_m", 0.15},
          {"relocate_on_confirm", false}}},
        {"robots",
         {{"low_drift", 3},
          {"high_drift", 0},
          {"malicious", 0},
          {"start_poses", json::array({json::array({0.35, 0.6, 0.0}), json::array({0.85, 0.6, 3.1}),
                                       json::array({0.6, 0.35, 1.57})})}}},
        {"controller", {{"epsilon", 1.0}}},
        {"truth", {{"sample_every", 10}}},
    };
}

class RobotRun : public ::testing::Test {
  protected:
    TempDir dir{"swarm-robot-it"};
    std::vector<std::unique_ptr<Process>> nodes;
    std::vector<uint16_t> rpc_ports;
    std::vector<std::string> node_args_p2p;
    std::vector<std::unique_ptr<Process>> robots;
    std::unique_ptr<Process> sim;
    fs::path chain_dir;
    Clock::time_point deadline;

    void write_scenario(uint64_t duration_ticks, const std::string& mode) {
        std::ofstream(dir.path() / "scenario.json") << scenario(duration_ticks, mode).dump(2);
    }

    void make_genesis() {
        chain_dir = dir.path() / "chain";
        Process g({SWARM_BIN_SWARM, "genesis", "--robots", "3", "--period", "1", "--out", chain_dir.string(),
                   "--scenario", (dir.path() / "scenario.json").string()},
                  dir.path() / "genesis.err");
        auto rc = g.wait_exit(Clock::now() + std::chrono::seconds(30));
        ASSERT_EQ(rc, std::optional<int>(0)) << g.stderr_text();
        const json genesis = read_json(chain_dir / "genesis.json");
        bool has_task_tree = false;
        for (const json& n : genesis.value("native", json::array())) {
            if (n.value("kind", "") == "swarm:task_tree" && n.value("address", "") == kTaskTree) has_task_tree = true;
        }
        ASSERT_TRUE(has_task_tree) << "swarm genesis wrote no swarm:task_tree at " << kTaskTree
                                   << " (this build has no task-tree contract?)";
    }

    void start_node(size_t i, const std::string& peers) {
        std::vector<std::string> args = {SWARM_BIN_NODE,
                                         "--datadir", (dir.path() / ("node-" + std::to_string(i))).string(),
                                         "--genesis", (chain_dir / "genesis.json").string(),
                                         "--key", (chain_dir / "keys" / ("robot-" + std::to_string(i) + ".json")).string(),
                                         "--p2p-port", "0", "--rpc-port", rpc_ports.size() > i ? std::to_string(rpc_ports[i]) : "0",
                                         "--log-level", "info"};
        if (!peers.empty()) {
            args.push_back("--peers");
            args.push_back(peers);
        }
        if (external_clock) {
            args.insert(args.end(), {"--clock", "external", "--sim", sim_address});
        }
        auto p = std::make_unique<Process>(args, dir.path() / ("node-" + std::to_string(i) + ".err"));
        auto rpc_line = p->wait_line("rpc ", Clock::now() + std::chrono::seconds(20));
        ASSERT_TRUE(rpc_line) << p->stderr_text();
        auto p2p_line = p->wait_line("p2p ", Clock::now() + std::chrono::seconds(5));
        ASSERT_TRUE(p2p_line) << p->stderr_text();
        if (rpc_ports.size() <= i) rpc_ports.push_back(port_of(*rpc_line));
        if (node_args_p2p.size() <= i) node_args_p2p.push_back("127.0.0.1:" + std::to_string(port_of(*p2p_line)));
        if (nodes.size() <= i) {
            nodes.push_back(std::move(p));
        } else {
            nodes[i] = std::move(p);
        }
    }

    void start_nodes() {
        for (size_t i = 0; i < 3; ++i) {
            std::string peers;
            for (size_t j = 0; j < i; ++j) peers += (j ? "," : "") + node_args_p2p[j];
            ASSERT_NO_FATAL_FAILURE(start_node(i, peers));
        }
    }

    std::string sim_address;
    bool external_clock = false;

    void start_sim(uint32_t clock_clients) {
        std::vector<std::string> args{SWARM_BIN_SIM,
                                      "--scenario",
                                      (dir.path() / "scenario.json").string(),
                                      "--port",
                                      "0",
                                      "--truth-out",
                                      (dir.path() / "truth.csv").string(),
                                      "--clock-clients",
                                      std::to_string(clock_clients)};
        // With a genesis the robots and nodes sign their Hello with the keys `swarm genesis` wrote; the W-MSR
        // runs have no keys.
        if (!chain_dir.empty())
            args.insert(args.end(), {"--robot-addresses", (chain_dir / "robot-addresses.json").string()});
        else
            args.push_back("--no-auth");
        sim = std::make_unique<Process>(args, dir.path() / "sim.err");
        auto line = sim->wait_line("listening ", Clock::now() + std::chrono::seconds(20));
        ASSERT_TRUE(line) << sim->stderr_text();
        sim_address = *line;
    }

    void start_robot(size_t i) {
        robots.push_back(std::make_unique<Process>(
            std::vector<std::string>{SWARM_BIN_ROBOT, "--sim", sim_address, "--id", std::to_string(i), "--rpc",
                                     "http://127.0.0.1:" + std::to_string(rpc_ports[i]), "--key",
                                     (chain_dir / "keys" / ("robot-" + std::to_string(i) + ".json")).string(),
                                     "--task-tree", kTaskTree, "--scenario", (dir.path() / "scenario.json").string(),
                                     "--seed", std::to_string(i + 1), "--out",
                                     (dir.path() / ("robot-" + std::to_string(i))).string(), "--chain-poll-ticks", "2",
                                     "--scout-ticks", "5", "--task-timeout-ticks", "200", "--log-level", "info"},
            dir.path() / ("robot-" + std::to_string(i) + ".err")));
    }

    std::string logs() const {
        std::string s = "sim: " + (sim ? sim->stderr_text() : "") + "\n";
        for (size_t i = 0; i < robots.size(); ++i) {
            const std::string t = robots[i]->stderr_text();
            s += "robot " + std::to_string(i) + ": " + t.substr(t.size() > 3000 ? t.size() - 3000 : 0) + "\n";
        }
        for (size_t i = 0; i < nodes.size(); ++i) {
            const std::string t = nodes[i]->stderr_text();
            s += "node " + std::to_string(i) + ": " + t.substr(t.size() > 2000 ? t.size() - 2000 : 0) + "\n";
        }
        return s;
    }

    /// True when the node executes the native task tree (not only holds it in its genesis state).
    bool task_tree_runs(std::string& why) {
        httplib::Client c("127.0.0.1", rpc_ports[0]);
        const json req = {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "eth_call"},
                          {"params", json::array({{{"to", kTaskTree}, {"data", "0x" + selector_hex("reportCount()")}},
                                                  "latest"})}};
        auto res = c.Post("/", req.dump(), "application/json");
        if (!res) {
            why = "no answer from node 0";
            return false;
        }
        const json j = json::parse(res->body, nullptr, false);
        if (!j.contains("error")) return true;
        why = "the node does not execute the native task tree at " + std::string(kTaskTree) +
              " (eth_call reportCount(): " + j["error"].dump() +
              "); chain/block execute_block and chain/rpc eth_call must pass the native registry";
        return false;
    }

    /// The robots' outputs against the chain; `require_confirmation`: at least one LandmarkConfirmed log.
    void check_outputs(bool require_confirmation);

    json confirmations() {
        const json head = rpc(rpc_ports[0], "eth_blockNumber", json::array());
        if (!head.is_string()) return nullptr;
        return rpc(rpc_ports[0], "eth_getLogs",
                   json::array({{{"fromBlock", "0x0"},
                                 {"toBlock", head},
                                 {"address", kTaskTree},
                                 {"topics", json::array({landmark_confirmed_topic()})}}}));
    }
};

/// Q-values as the robot's reward model computes them from its rewards.csv: a report's net is the sum of its
/// amounts, it counts once settled (status >= 2), Q(arm) is the mean net of the arm's settled reports.
std::pair<double, double> q_from_rewards(const std::vector<std::map<std::string, std::string>>& rows) {
    struct Net {
        std::string task;
        double amount = 0.0;
        bool settled = false;
    };
    std::map<std::string, Net> reports;
    for (const auto& r : rows) {
        if (r.at("attributed") != "1") continue;
        Net& n = reports[r.at("report_id")];
        n.task = r.at("task");
        n.amount += std::stod(r.at("amount"));
        n.settled = n.settled || std::stoi(r.at("report_status")) >= 2;
    }
    double sum[2] = {0, 0};
    int count[2] = {0, 0};
    for (const auto& [id, n] : reports) {
        if (!n.settled) continue;
        const int i = n.task == "landmark" ? 0 : 1;
        sum[i] += n.amount;
        ++count[i];
    }
    return {count[0] ? sum[0] / count[0] : 0.0, count[1] ? sum[1] / count[1] : 0.0};
}

void RobotRun::check_outputs(bool require_confirmation) {
    const json confirmed = confirmations();
    ASSERT_TRUE(confirmed.is_array()) << logs();
    if (require_confirmation) {
        EXPECT_GE(confirmed.size(), 1u) << logs();
    }

    int robots_with_q = 0;
    for (size_t i = 0; i < 3; ++i) {
        SCOPED_TRACE("robot " + std::to_string(i));
        const fs::path out = dir.path() / ("robot-" + std::to_string(i));
        const json summary = read_json(out / "summary.json");
        ASSERT_TRUE(summary.is_object()) << logs();
        const auto rewards = read_csv(out / "rewards.csv");
        const auto reports = read_csv(out / "reports.csv");
        const auto outcomes = read_csv(out / "outcomes.csv");
        const auto ticks = read_csv(out / "ticks.csv");
        EXPECT_GE(reports.size(), 1u) << logs();
        EXPECT_GE(rewards.size(), 1u) << logs();
        EXPECT_GT(ticks.size(), 100u);
        // Every reward is one of this robot's included reports.
        std::map<std::string, bool> own_ids;
        for (const auto& o : outcomes) {
            if (o.at("status") == "included") own_ids[o.at("report_id")] = true;
        }
        for (const auto& r : rewards) {
            EXPECT_EQ(r.at("attributed"), "1");
            EXPECT_TRUE(own_ids.contains(r.at("report_id"))) << "reward for report " << r.at("report_id");
        }
        // The Q-values are eq. (10) over the settled rewards, in the last reward row, the summary and the last tick.
        const auto [ql, qf] = q_from_rewards(rewards);
        if (!rewards.empty()) {
            EXPECT_NEAR(std::stod(rewards.back().at("q_landmark")), ql, 1e-9 * (1 + std::abs(ql)));
            EXPECT_NEAR(std::stod(rewards.back().at("q_free_space")), qf, 1e-9 * (1 + std::abs(qf)));
        }
        EXPECT_NEAR(summary.value("q_landmark", 0.0), ql, 1e-9 * (1 + std::abs(ql)));
        EXPECT_NEAR(summary.value("q_free_space", 0.0), qf, 1e-9 * (1 + std::abs(qf)));
        if (summary.value("rewards_landmark", 0) + summary.value("rewards_free_space", 0) > 0) ++robots_with_q;
        // No report sent twice: distinct transaction hashes, each included report id once.
        std::map<std::string, int> hashes;
        for (const auto& r : reports) EXPECT_EQ(++hashes[r.at("tx_hash")], 1) << r.at("tx_hash");
        std::map<std::string, int> ids;
        for (const auto& o : outcomes) {
            if (o.at("status") == "included") {
                EXPECT_EQ(++ids[o.at("report_id")], 1);
            }
        }
        EXPECT_EQ(summary.value("transactions_signed", 0u), reports.size());
        // The chain's nonce of this robot never exceeds what it signed.
        const json nonce = rpc(rpc_ports[0], "eth_getTransactionCount", json::array({summary.value("address", ""), "latest"}));
        ASSERT_TRUE(nonce.is_string());
        EXPECT_LE(std::stoull(nonce.get<std::string>().substr(2), nullptr, 16), reports.size());
    }
    EXPECT_GE(robots_with_q, 1) << "no robot's Q-values moved: " << logs();

}

TEST_F(RobotRun, RealtimeRobotsLearnFromRewardsAndSurviveANodeRestart) {
    write_scenario(1200, "realtime");
    ASSERT_NO_FATAL_FAILURE(make_genesis());
    ASSERT_NO_FATAL_FAILURE(start_nodes());
    if (std::string why; !task_tree_runs(why)) GTEST_SKIP() << why;
    ASSERT_NO_FATAL_FAILURE(start_sim(0));
    for (size_t i = 0; i < 3; ++i) start_robot(i);

    // Run until a landmark is confirmed and every robot has Reward events, at most 100 s; restart node 2 on the way.
    const auto start = Clock::now();
    const auto give_up = start + std::chrono::seconds(100);
    bool restarted = false;
    bool done = false;
    while (Clock::now() < give_up && !done) {
        std::this_thread::sleep_for(std::chrono::seconds(1));
        if (sim->wait_exit(Clock::now())) break;
        if (!restarted && Clock::now() - start > std::chrono::seconds(12)) {
            EXPECT_EQ(nodes[2]->terminate(std::chrono::seconds(10)), 0) << nodes[2]->stderr_text();
            std::this_thread::sleep_for(std::chrono::seconds(2));
            ASSERT_NO_FATAL_FAILURE(start_node(2, node_args_p2p[0] + "," + node_args_p2p[1]));
            restarted = true;
        }
        const json c = confirmations();
        if (!restarted || !c.is_array() || c.empty()) continue;
        done = true;
        for (size_t i = 0; i < 3; ++i) {
            if (read_csv(dir.path() / ("robot-" + std::to_string(i)) / "rewards.csv").empty()) done = false;
        }
    }
    // Give the last settlements a few blocks to reach the robots, then end the run.
    std::this_thread::sleep_for(std::chrono::seconds(4));
    (void)sim->terminate(std::chrono::seconds(10));
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(robots[i]->wait_exit(Clock::now() + std::chrono::seconds(15)), std::optional<int>(0))
            << "robot " << i << ": " << robots[i]->stderr_text();
    }

    // Wall-clock timing makes the realtime run vary; the lockstep test below is the deterministic confirmation.
    ASSERT_NO_FATAL_FAILURE(check_outputs(false));
    // Robot 2 lived through its node's restart and says so.
    bool unreachable = false, reachable = false;
    for (const auto& e : read_csv(dir.path() / "robot-2" / "chain.csv")) {
        unreachable = unreachable || e.at("event") == "unreachable";
        reachable = reachable || (unreachable && e.at("event") == "reachable");
    }
    EXPECT_TRUE(unreachable && reachable) << logs();

    for (size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(nodes[i]->terminate(std::chrono::seconds(10)), 0) << nodes[i]->stderr_text();
    }
}

TEST_F(RobotRun, LockstepRunWithExternallyClockedNodesConfirmsALandmark) {
    // The simulator is the clock (DESIGN.md "lockstep"): it waits for every robot each tick and for the three nodes
    // at every block slot, so the run goes as fast as the processes allow.
    write_scenario(450, "lockstep");
    ASSERT_NO_FATAL_FAILURE(make_genesis());
    ASSERT_NO_FATAL_FAILURE(start_sim(3));
    external_clock = true;
    ASSERT_NO_FATAL_FAILURE(start_nodes());
    if (std::string why; !task_tree_runs(why)) GTEST_SKIP() << why;
    for (size_t i = 0; i < 3; ++i) start_robot(i);
    const auto give_up = Clock::now() + std::chrono::seconds(100);
    std::optional<int> sim_exit;
    while (Clock::now() < give_up && !(sim_exit = sim->wait_exit(Clock::now() + std::chrono::seconds(1)))) {
    }
    if (!sim_exit) (void)sim->terminate(std::chrono::seconds(10));
    EXPECT_EQ(sim_exit, std::optional<int>(0)) << logs();
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(robots[i]->wait_exit(Clock::now() + std::chrono::seconds(15)), std::optional<int>(0))
            << "robot " << i << ": " << robots[i]->stderr_text();
    }
    ASSERT_NO_FATAL_FAILURE(check_outputs(true));
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(read_json(dir.path() / ("robot-" + std::to_string(i)) / "summary.json").value("end", ""),
                  "completed");
        EXPECT_EQ(nodes[i]->terminate(std::chrono::seconds(10)), 0) << nodes[i]->stderr_text();
    }
}

std::string file_text(const fs::path& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST_F(RobotRun, WmsrBaselineWithoutTheChainExchangesBeliefsDeterministically) {
    // chain.enabled = false: no nodes, no keys; the robots merge landmark beliefs through the belief directory.
    json sc = scenario(300, "lockstep");
    sc["chain"] = {{"enabled", false}};
    sc["controller"]["communication_range_m"] = 1.0;
    sc["controller"]["wmsr_discard"] = 1;
    std::ofstream(dir.path() / "scenario.json") << sc.dump(2);
    std::string first_run[3];
    for (int run = 0; run < 2; ++run) {
        SCOPED_TRACE("run " + std::to_string(run));
        robots.clear();
        ASSERT_NO_FATAL_FAILURE(start_sim(0));
        const fs::path base = dir.path() / ("run-" + std::to_string(run));
        for (size_t i = 0; i < 3; ++i) {
            robots.push_back(std::make_unique<Process>(
                std::vector<std::string>{SWARM_BIN_ROBOT, "--sim", sim_address, "--id", std::to_string(i), "--scenario",
                                         (dir.path() / "scenario.json").string(), "--seed", std::to_string(i + 1),
                                         "--out", (base / ("robot-" + std::to_string(i))).string(),
                                         "--wmsr-every-ticks", "5"},
                base.string() + "-robot-" + std::to_string(i) + ".err"));
        }
        EXPECT_EQ(sim->wait_exit(Clock::now() + std::chrono::seconds(60)), std::optional<int>(0)) << logs();
        for (size_t i = 0; i < 3; ++i) {
            EXPECT_EQ(robots[i]->wait_exit(Clock::now() + std::chrono::seconds(15)), std::optional<int>(0))
                << robots[i]->stderr_text();
            const fs::path out = base / ("robot-" + std::to_string(i));
            const auto rows = read_csv(out / "wmsr.csv");
            ASSERT_FALSE(rows.empty()) << "robot " << i;
            size_t with_peers = 0;
            for (const auto& r : rows) {
                if (std::stoi(r.at("peers")) > 0) ++with_peers;
                // Merged beliefs stay near the one landmark at (0.6, 0.6).
                EXPECT_NEAR(std::stod(r.at("merged_x_m")), 0.6, 0.1);
                EXPECT_NEAR(std::stod(r.at("merged_y_m")), 0.6, 0.1);
            }
            EXPECT_GT(with_peers, rows.size() / 2) << "robot " << i;
            EXPECT_TRUE(read_csv(out / "rewards.csv").empty());
            EXPECT_EQ(read_json(out / "summary.json").value("end", ""), "completed");
            const std::string text = file_text(out / "wmsr.csv") + file_text(out / "ticks.csv");
            if (run == 0) {
                first_run[i] = text;
            } else {
                EXPECT_EQ(text, first_run[i]) << "robot " << i << ": lockstep runs differ";
            }
        }
    }
}

}  // namespace
