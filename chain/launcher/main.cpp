// swarm: the launcher (chain/launcher/README.md). Subcommands: genesis, devnet, run, experiment.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "chain/launcher/devnet.hpp"
#include "chain/launcher/genesis_writer.hpp"
#include "chain/launcher/process.hpp"
#include "chain/launcher/run.hpp"

namespace {

namespace launcher = swarm::chain::launcher;

int do_genesis(const launcher::GenesisOptions& o, const std::string& out) {
    auto plan = launcher::make_genesis(o);
    if (!plan) {
        std::cerr << "error: " << plan.error().message << "\n";
        return 1;
    }
    if (auto w = launcher::write_genesis(*plan, out); !w) {
        std::cerr << "error: " << w.error().message << "\n";
        return 1;
    }
    std::cout << launcher::describe(*plan, out);
    return 0;
}

struct ExperimentArgs {
    std::string file;
    unsigned reps = 0;
    unsigned jobs = 2;
    std::string out;
    std::string mode = "lockstep";
    bool analyse_only = false;
    std::string variants;
};

/// `swarm experiment` is scripts/experiment.py (repetitions, aggregation, plots, the report) run by the system
/// interpreter, which has Debian's python3-matplotlib; this binary is passed as the one to run.
int do_experiment(const ExperimentArgs& a) {
    const std::string script = std::string(SWARM_SOURCE_DIR) + "/scripts/experiment.py";
    if (!std::filesystem::exists(script)) {
        std::cerr << "error: " << script << " not found (swarm experiment needs the source tree it was built from)\n";
        return 1;
    }
    std::error_code ec;
    const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    std::vector<std::string> args = {"/usr/bin/python3", script, a.file, "--jobs", std::to_string(a.jobs), "--mode",
                                     a.mode};
    if (a.reps > 0) args.insert(args.end(), {"--reps", std::to_string(a.reps)});
    if (!a.out.empty()) args.insert(args.end(), {"--out", a.out});
    if (!self.empty()) args.insert(args.end(), {"--swarm", self});
    if (a.analyse_only) args.emplace_back("--analyse-only");
    if (!a.variants.empty()) args.insert(args.end(), {"--variants", a.variants});
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::cerr << "error: cannot run " << argv[0] << ": " << std::strerror(errno)
              << " (scripts/setup installs python3 and python3-matplotlib)\n";
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"swarm: launch a swarmchain (genesis files, a local devnet, a full simulated run)"};
    app.require_subcommand(1);

    launcher::GenesisOptions gen;
    std::string gen_out;
    std::string gen_mode;
    auto* genesis = app.add_subcommand("genesis", "write DIR/genesis.json and DIR/keys/robot-<i>.json");
    genesis->add_option("--robots", gen.robots, "robots = Clique signers (default: the scenario's, else 15)")
        ->check(CLI::Range(1u, 10000u));
    genesis->add_option("--out", gen_out, "output directory")->required();
    genesis->add_option("--period", gen.period_s, "block period in seconds (default: the scenario's, else 2)")
        ->check(CLI::Range(uint64_t{1}, uint64_t{3600}));
    genesis->add_option("--chain-id", gen.chain_id, "EIP-155 chain id (default 1337)");
    genesis->add_option("--scenario", gen.scenario_path, "scenario file: robot count, block period, contract mode");
    genesis->add_option("--mode", gen_mode, "task-tree contract mode: H (task tree) or M (baseline)")
        ->check(CLI::IsMember({"H", "M"}));
    uint64_t gen_seed = 1;
    genesis->add_option("--seed", gen_seed, "seed of the robot keys (default: the scenario's seed, else 1)");

    launcher::DevnetOptions dev;
    auto* devnet = app.add_subcommand("devnet", "run N sealing nodes on loopback until Ctrl-C; writes DIR/devnet.json");
    devnet->add_option("--nodes", dev.nodes, "sealing nodes (default 3)")->check(CLI::Range(1u, 64u));
    devnet->add_option("--out", dev.out, "output directory (default: a new /tmp/swarm-devnet-XXXXXX)");
    devnet->add_option("--period", dev.period_s, "block period in seconds (default 1)")
        ->check(CLI::Range(uint64_t{1}, uint64_t{3600}));
    devnet->add_option("--chain-id", dev.chain_id, "EIP-155 chain id (default 1337)");
    devnet->add_option("--seed", dev.seed, "seed of the signer keys (default 1)");
    devnet->add_option("--node-bin", dev.node_bin, "swarm-node binary (default: beside swarm)");
    devnet->add_option("--log-level", dev.log_level, "the nodes' log level")
        ->check(CLI::IsMember({"debug", "info", "warn", "error"}));

    launcher::RunOptions run;
    auto* run_cmd = app.add_subcommand("run", "run a scenario: swarm-sim, N swarm-node and N swarm-robot processes");
    run_cmd->add_option("scenario", run.scenario_path, "scenario JSON file (scenarios/README.md)")->required();
    run_cmd->add_option("--seed", run.seed, "seed (overrides the scenario's)");
    run_cmd->add_option("--out", run.out, "output directory (default: runs/<scenario name>-<seed>)");
    run_cmd->add_option("--mode", run.mode, "clock mode: lockstep or realtime (default: the scenario's)")
        ->check(CLI::IsMember({"lockstep", "realtime"}));
    run_cmd->add_option("--duration-ticks", run.duration_ticks, "override the scenario's time.duration_ticks");
    run_cmd->add_option("--sim-bin", run.sim_bin, "swarm-sim binary (default: beside swarm, or in the build tree)");
    run_cmd->add_option("--node-bin", run.node_bin, "swarm-node binary");
    run_cmd->add_option("--robot-bin", run.robot_bin, "swarm-robot binary");
    run_cmd->add_flag("--quiet", run.quiet, "no progress line");

    ExperimentArgs exp;
    auto* exp_cmd = app.add_subcommand(
        "experiment", "repeat a scenario over seeds and variants in parallel; aggregate, plot, write a report");
    exp_cmd->add_option("experiment", exp.file, "experiment JSON (scenarios/experiments/*.json)")->required();
    exp_cmd->add_option("--reps", exp.reps, "repetitions per variant (default: the file's)")
        ->check(CLI::Range(1u, 1000u));
    exp_cmd->add_option("--jobs", exp.jobs, "runs in parallel (default 2)")->check(CLI::Range(1u, 64u));
    exp_cmd->add_option("--out", exp.out, "output directory (default out/experiments/<name>)");
    exp_cmd->add_option("--mode", exp.mode, "clock mode of every run (default lockstep)")
        ->check(CLI::IsMember({"lockstep", "realtime"}));
    exp_cmd->add_flag("--analyse-only", exp.analyse_only, "analyse the runs already in --out, run nothing");
    exp_cmd->add_option("--variants", exp.variants, "comma-separated variants to run and analyse (default: all)");

    CLI11_PARSE(app, argc, argv);
    if (exp_cmd->parsed()) return do_experiment(exp);
    launcher::install_stop_handler();
    if (genesis->parsed()) {
        gen.mode = gen_mode;
        if (genesis->count("--seed") > 0) gen.seed = gen_seed;
        return do_genesis(gen, gen_out);
    }
    if (devnet->parsed()) return launcher::run_devnet(dev);
    if (run_cmd->parsed()) return launcher::run_scenario(run);
    return 1;
}
