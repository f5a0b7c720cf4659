// swarm-robot: one robot controller of a swarmchain run (robots/README.md, "The swarm-robot process"). Connects to
// swarm-sim as robot --id and to its node's JSON-RPC, runs EKF-SLAM, the Fig. 4 FSM and the eq. (10) bandit, signs
// its reports for the task-tree contract and writes its outputs to --out. Logs to stderr; SIGINT/SIGTERM stop it
// cleanly (exit 0); errors print "error: ..." naming the problem (exit 1); bad flags exit with CLI11's codes.
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <iostream>
#include <string>

#include "robots/runtime/runner.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
    using swarm::robots::RobotOptions;
    RobotOptions o;
    std::string sim, task_tree = "0x0000000000000000000000000000000000005002", log_level = "info";
    std::optional<uint32_t> max_resubmits, report_timeout, scout_ticks, free_space_walk_ticks,
        task_timeout;

    CLI::App app{"swarm-robot: one robot controller (EKF-SLAM, task FSM, bandit, chain client) of a swarmchain run"};
    app.add_option("--sim", sim, "simulator HOST:PORT (swarm-sim's 'listening' line)")->required();
    app.add_option("--id", o.id, "robot id (0-based; low-drift first, then high-drift, then malicious)")->required();
    app.add_option("--rpc", o.rpc_url, "the node's JSON-RPC URL, http://127.0.0.1:PORT (required with the chain)");
    app.add_option("--key", o.key_file, "key file: {\"privateKey\": \"0x..\"} or 64 hex digits (required with the chain)");
    app.add_option("--task-tree", task_tree, "task-tree contract address")->capture_default_str();
    app.add_option("--scenario", o.scenario_file, "scenario JSON; checked against the simulator's robot type for --id");
    app.add_option("--seed", o.seed, "the run's seed; the controller's random choices use it with --id")->capture_default_str();
    app.add_option("--out", o.out_dir, "output directory (ticks.csv, reports.csv, rewards.csv, ...)")->required();
    app.add_option("--log-level", log_level, "debug, info, warn or error")->capture_default_str();
    app.add_option("--peer-dir", o.peer_dir, "W-MSR belief directory shared by the robots (default OUT/../wmsr-beliefs)");
    app.add_option("--chain-poll-ticks", o.chain_poll_ticks, "realtime: poll the node every N ticks (lockstep polls at each slot)")->capture_default_str();
    app.add_option("--wmsr-every-ticks", o.wmsr_every_ticks, "W-MSR exchange period in ticks")->capture_default_str();
    app.add_option("--max-resubmits", max_resubmits, "resubmissions of a dropped report before giving up (default 2)");
    app.add_option("--report-timeout-ticks", report_timeout,
                   "Report state: ticks to wait for inclusion before treating the report as dropped (0 = forever)");
    app.add_option("--scout-ticks", scout_ticks, "Scout: ticks of random walk before choosing a task (default 10)");
    app.add_option("--free-space-walk-ticks", free_space_walk_ticks,
                   "Free Space Exploration: ticks of exploration before a report may be sent (default 50)");
    app.add_option("--task-timeout-ticks", task_timeout,
                   "Landmark Localization / Free Space Exploration without a report this long: back to Scout (default 600)");
    app.add_flag("--legacy-tx", o.legacy_transactions, "sign EIP-155 legacy transactions instead of EIP-1559");
    app.add_flag("--sensor-ids", o.overrides.sensor_id_association,
                 "associate landmark observations by the simulator's ids instead of Mahalanobis gating");
    app.add_option("--connect-timeout-ms", o.connect_timeout_ms, "keep trying to reach the simulator this long")
        ->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    const size_t colon = sim.rfind(':');
    unsigned long port = 0;
    try {
        if (colon == std::string::npos) throw std::invalid_argument("no port");
        port = std::stoul(sim.substr(colon + 1));
    } catch (const std::exception&) {
        std::cerr << "error: --sim '" << sim << "': expected HOST:PORT\n";
        return 1;
    }
    if (port == 0 || port > 65535) {
        std::cerr << "error: --sim '" << sim << "': port must be 1..65535\n";
        return 1;
    }
    o.sim_host = sim.substr(0, colon);
    o.sim_port = static_cast<uint16_t>(port);
    auto addr = swarm::Address::from_hex(task_tree);
    if (!addr || task_tree.size() != 42) {
        std::cerr << "error: --task-tree '" << task_tree << "': expected a 0x-prefixed 20-byte address\n";
        return 1;
    }
    o.task_tree = *addr;
    auto level = swarm::robots::log_level_from_string(log_level);
    if (!level) {
        std::cerr << "error: --log-level '" << log_level << "': expected debug, info, warn or error\n";
        return 1;
    }
    o.log_level = *level;
    o.overrides.max_resubmits = max_resubmits;
    o.overrides.report_timeout_ticks = report_timeout;
    o.overrides.scout_ticks = scout_ticks;
    o.overrides.free_space_walk_ticks = free_space_walk_ticks;
    o.overrides.task_timeout_ticks = task_timeout;

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGPIPE, SIG_IGN);
    return swarm::robots::run_robot(o, g_stop, std::cerr);
}
