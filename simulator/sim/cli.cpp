#include "simulator/sim/cli.hpp"

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "simulator/scenario/scenario.hpp"
#include "simulator/sim/server.hpp"
#include "simulator/sim/truth.hpp"

namespace swarm::sim {

namespace {

int code(ExitCode c) {
    return static_cast<int>(c);
}

int run_cli(int argc, char** argv, std::ostream& out, std::ostream& err) {
    CLI::App app{
        "swarm-sim: the headless world of a swarmchain run. Robots, landmarks, noisy sensors and ground truth; "
        "robot controllers, node clock feeds and the launcher connect over loopback TCP "
        "(simulator/protocol/PROTOCOL.md)."};
    std::string scenario_path;
    std::optional<uint64_t> seed;
    std::string host = "127.0.0.1";
    uint16_t port = 0;
    std::string truth_out;
    std::optional<uint64_t> sample_every;
    std::optional<std::string> mode;
    std::optional<uint32_t> clock_clients;
    std::optional<uint64_t> duration_ticks;
    bool validate_only = false;
    bool print_scenario = false;
    bool quiet = false;

    app.add_option("--scenario", scenario_path,
                   "scenario JSON file (scenarios/README.md); without it the built-in defaults, i.e. the small arena");
    app.add_option("--seed", seed, "override the scenario's seed");
    app.add_option("--host", host, "listen address (default 127.0.0.1)");
    app.add_option("--port", port, "listen port; 0 (default) picks a free one, printed as 'listening HOST:PORT'");
    app.add_option("--truth-out", truth_out, "write ground truth to FILE (.csv or .jsonl)");
    app.add_option("--sample-every", sample_every,
                   "ground-truth pose sample period in ticks (overrides truth.sample_every)");
    app.add_option("--mode", mode, "clock mode (overrides clock.mode)")->check(CLI::IsMember({"lockstep", "realtime"}));
    app.add_option("--clock-clients", clock_clients,
                   "barrier clients (nodes) to wait for before tick 0 (overrides clock.clock_clients)");
    app.add_option("--duration-ticks", duration_ticks, "override time.duration_ticks");
    app.add_flag("--validate", validate_only, "only check the scenario (and overrides), then exit");
    app.add_flag("--print-scenario", print_scenario, "print the normalized scenario JSON (all defaults filled in)");
    app.add_flag("--quiet", quiet, "no log lines on stderr");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e, out, err);
        return rc == 0 ? code(ExitCode::kOk) : code(ExitCode::kBadInput);
    }

    Scenario scenario;
    if (!scenario_path.empty()) {
        auto loaded = load_scenario(scenario_path);
        if (!loaded) {
            err << "swarm-sim: " << loaded.error().message << '\n';
            return code(ExitCode::kBadInput);
        }
        scenario = std::move(*loaded);
    }
    if (seed) scenario.seed = *seed;
    if (sample_every) scenario.truth.sample_every = *sample_every;
    if (mode) scenario.clock.mode = *mode == "realtime" ? ClockMode::kRealtime : ClockMode::kLockstep;
    if (clock_clients) scenario.clock.clock_clients = *clock_clients;
    if (duration_ticks) scenario.time.duration_ticks = *duration_ticks;
    const std::string where = scenario_path.empty() ? "scenario" : scenario_path;
    if (auto v = validate(scenario); !v) {
        err << "swarm-sim: " << where << " (with command-line overrides): " << v.error().message << '\n';
        return code(ExitCode::kBadInput);
    }
    // Placement can still fail (too many robots for the start area): check it before declaring the file valid.
    if (auto w = make_world_config(scenario); !w) {
        err << "swarm-sim: " << where << ": " << w.error().message << '\n';
        return code(ExitCode::kBadInput);
    }
    if (!truth_out.empty() && !truth_format_for_path(truth_out)) {
        err << "swarm-sim: --truth-out " << truth_out << ": the file name must end in .csv or .jsonl\n";
        return code(ExitCode::kBadInput);
    }
    if (print_scenario) out << to_json(scenario) << '\n' << std::flush;
    if (validate_only) {
        if (!quiet)
            err << "swarm-sim: " << where << ": ok (" << scenario.robot_count() << " robots, "
                << scenario.landmarks.count << " landmarks, " << scenario.time.duration_ticks << " ticks)\n";
        return code(ExitCode::kOk);
    }

    ServerOptions opts;
    opts.host = host;
    opts.port = port;
    opts.truth_path = truth_out;
    opts.handle_signals = true;
    opts.log = quiet ? nullptr : &err;
    auto server = Server::create(scenario, opts);
    if (!server) {
        err << "swarm-sim: " << server.error().message << '\n';
        return code(ExitCode::kRuntimeError);
    }
    out << "listening " << host << ":" << (*server)->port() << '\n' << std::flush;
    const RunSummary summary = (*server)->run();
    out << "ended " << protocol::to_string(summary.reason) << " tick=" << summary.ticks << '\n' << std::flush;
    if (!summary.truth_ok) return code(ExitCode::kRuntimeError);
    switch (summary.reason) {
        case protocol::EndReason::kCompleted:
        case protocol::EndReason::kStopped:
        case protocol::EndReason::kInterrupted:
            return code(ExitCode::kOk);
        case protocol::EndReason::kClientLost:
            return code(ExitCode::kClientLost);
        case protocol::EndReason::kConnectTimeout:
            return code(ExitCode::kConnectTimeout);
    }
    return code(ExitCode::kRuntimeError);
}

}  // namespace

int sim_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
    try {
        return run_cli(argc, argv, out, err);
    } catch (const std::exception& e) {
        err << "swarm-sim: fatal: " << e.what() << '\n';
        return code(ExitCode::kRuntimeError);
    }
}

}  // namespace swarm::sim
