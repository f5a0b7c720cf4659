#include "simulator/sim/cli.hpp"

#include <CLI/CLI.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "simulator/scenario/scenario.hpp"
#include "simulator/sim/server.hpp"
#include "simulator/sim/truth.hpp"

namespace swarm::sim {

namespace {

int code(ExitCode c) {
    return static_cast<int>(c);
}

// --robot-addresses: a JSON array of "0x.." addresses, robot i's at index i (what `swarm genesis` writes as
// robot-addresses.json).
Result<std::vector<Address>> load_robot_addresses(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail_msg("--robot-addresses " + path + ": cannot read the file");
    std::ostringstream text;
    text << in.rdbuf();
    const auto doc = nlohmann::json::parse(text.str(), nullptr, false);
    if (doc.is_discarded() || !doc.is_array())
        return fail_msg("--robot-addresses " + path + ": not a JSON array of addresses");
    std::vector<Address> out;
    for (size_t i = 0; i < doc.size(); ++i) {
        const auto& v = doc[i];
        std::optional<Address> a;
        if (v.is_string()) a = Address::from_hex(v.get<std::string>());
        if (!a)
            return fail_msg("--robot-addresses " + path + ": entry " + std::to_string(i) +
                            " is not a 20-byte hex address");
        out.push_back(*a);
    }
    return out;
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
    std::string robot_addresses_path;
    std::string control_secret_path;
    bool no_auth = false;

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
    app.add_option("--robot-addresses", robot_addresses_path,
                   "JSON array of the robots' chain addresses (robot i at index i): robots and nodes must sign their "
                   "Hello with these keys");
    app.add_option("--control-secret-file", control_secret_path,
                   "file (mode 0600) with the 64-hex-digit control secret; without it no control client is accepted");
    app.add_flag("--no-auth", no_auth, "accept every client as what its Hello claims (no keys, no secret)");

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

    ClientAuth auth;
    if (no_auth) {
        if (!robot_addresses_path.empty() || !control_secret_path.empty()) {
            err << "swarm-sim: --no-auth excludes --robot-addresses and --control-secret-file\n";
            return code(ExitCode::kBadInput);
        }
    } else {
        if (robot_addresses_path.empty()) {
            err << "swarm-sim: clients must authenticate: give --robot-addresses FILE (and --control-secret-file "
                   "FILE for a control client), or --no-auth to accept any local client\n";
            return code(ExitCode::kBadInput);
        }
        auto list = load_robot_addresses(robot_addresses_path);
        if (!list) {
            err << "swarm-sim: " << list.error().message << '\n';
            return code(ExitCode::kBadInput);
        }
        if (list->size() < scenario.robot_count()) {
            err << "swarm-sim: --robot-addresses " << robot_addresses_path << " has " << list->size()
                << " addresses, fewer than the scenario's " << scenario.robot_count() << " robots\n";
            return code(ExitCode::kBadInput);
        }
        auth.required = true;
        auth.robot_addresses = std::move(*list);
        if (!control_secret_path.empty()) {
            auto secret = protocol::load_secret_file(control_secret_path);
            if (!secret) {
                err << "swarm-sim: --control-secret-file: " << secret.error().message << '\n';
                return code(ExitCode::kBadInput);
            }
            auth.control_secret = *secret;
        }
    }
    ServerOptions opts;
    opts.host = host;
    opts.port = port;
    opts.truth_path = truth_out;
    opts.handle_signals = true;
    opts.log = quiet ? nullptr : &err;
    opts.auth = std::move(auth);
    if (opts.log && !opts.auth.required)
        err << "swarm-sim: --no-auth: any local process may join as any robot, node or control client\n";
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
