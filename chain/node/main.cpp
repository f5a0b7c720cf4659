// swarm-node: one chain node (see chain/node/README.md). Prints "rpc 127.0.0.1:PORT" and "p2p 127.0.0.1:PORT"
// on stdout once ready, logs to stderr, stops cleanly on SIGINT/SIGTERM (exit 0).
#include <pthread.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "chain/node/node.hpp"

namespace {

using swarm::chain::node::NodeOptions;

struct Flags {
    std::string datadir, genesis, key, peers, clock = "wall", config, log_level = "info", sim;
    uint16_t p2p_port = 0, rpc_port = 0;
    uint64_t block_interval_ms = 0, slot_timeout_ms = 10'000;
    bool admin_rpc = false;
};

/// Fills the flags not given on the command line from the JSON config file (same key names as the flags).
bool apply_config(const CLI::App& app, Flags& f) {
    std::ifstream in(f.config);
    if (!in) {
        std::cerr << "error: cannot read config file '" << f.config << "'\n";
        return false;
    }
    try {
        auto j = nlohmann::json::parse(in);
        if (!j.is_object()) throw std::runtime_error("not a JSON object");
        for (auto it = j.begin(); it != j.end(); ++it) {
            const std::string& k = it.key();
            static const char* const kKeys[] = {"datadir",         "genesis",  "key",   "clock", "log-level",
                                                "p2p-port",        "rpc-port", "peers", "sim",   "block-interval-ms",
                                                "slot-timeout-ms", "admin-rpc"};
            if (std::find(std::begin(kKeys), std::end(kKeys), k) == std::end(kKeys))
                throw std::runtime_error("unknown key \"" + k + "\"");
            bool given = app.count("--" + k) > 0;
            auto str = [&](std::string& out) {
                if (!given) out = it.value().is_string() ? it.value().get<std::string>() : it.value().dump();
            };
            auto port = [&](uint16_t& out) {
                if (given) return;
                uint64_t v =
                    it.value().is_string() ? std::stoull(it.value().get<std::string>()) : it.value().get<uint64_t>();
                if (v > 65535) throw std::runtime_error("\"" + k + "\" is not a port");
                out = static_cast<uint16_t>(v);
            };
            auto number = [&](uint64_t& out) {
                if (!given)
                    out = it.value().is_string() ? std::stoull(it.value().get<std::string>())
                                                 : it.value().get<uint64_t>();
            };
            if (k == "datadir")
                str(f.datadir);
            else if (k == "sim")
                str(f.sim);
            else if (k == "block-interval-ms")
                number(f.block_interval_ms);
            else if (k == "slot-timeout-ms")
                number(f.slot_timeout_ms);
            else if (k == "admin-rpc") {
                if (!given) f.admin_rpc = it.value().get<bool>();
            } else if (k == "genesis")
                str(f.genesis);
            else if (k == "key")
                str(f.key);
            else if (k == "clock")
                str(f.clock);
            else if (k == "log-level")
                str(f.log_level);
            else if (k == "p2p-port")
                port(f.p2p_port);
            else if (k == "rpc-port")
                port(f.rpc_port);
            else if (k == "peers") {
                if (given) continue;
                if (it.value().is_array()) {
                    f.peers.clear();
                    for (const auto& p : it.value()) f.peers += (f.peers.empty() ? "" : ",") + p.get<std::string>();
                } else {
                    f.peers = it.value().get<std::string>();
                }
            }
        }
    } catch (const std::exception& e) {
        std::cerr << "error: config file '" << f.config << "': " << e.what() << "\n";
        return false;
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"swarm-node: a Clique chain node with gossip and JSON-RPC"};
    Flags f;
    app.add_option("--datadir", f.datadir, "LevelDB directory (created when missing)");
    app.add_option("--genesis", f.genesis, "genesis JSON file");
    app.add_option("--key", f.key, "signer key file (JSON {\"privateKey\": \"0x..\"} or hex)");
    app.add_option("--p2p-port", f.p2p_port, "gossip port on 127.0.0.1 (0 = ephemeral)");
    app.add_option("--peers", f.peers, "peers to connect to: host:port,host:port");
    app.add_option("--rpc-port", f.rpc_port, "JSON-RPC port on 127.0.0.1 (0 = ephemeral)");
    app.add_option("--clock", f.clock, "wall | external")->check(CLI::IsMember({"wall", "external"}));
    app.add_option("--sim", f.sim, "external clock: the swarm-sim address host:port");
    app.add_option("--block-interval-ms", f.block_interval_ms,
                   "wall clock: ms between blocks (0 = the genesis period; sub-second needs period 0)");
    app.add_option("--slot-timeout-ms", f.slot_timeout_ms, "external clock: wait for a slot's block at most this long");
    app.add_flag("--admin-rpc", f.admin_rpc, "serve admin_peers, admin_addPeer, admin_removePeer");
    app.add_option("--config", f.config, "JSON file with the same keys as these flags (flags win)");
    app.add_option("--log-level", f.log_level, "debug | info | warn | error")
        ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
    CLI11_PARSE(app, argc, argv);

    if (!f.config.empty() && !apply_config(app, f)) return 1;
    if (f.clock != "wall" && f.clock != "external") {
        std::cerr << "error: --clock must be wall or external\n";
        return 1;
    }
    NodeOptions options;
    if (f.clock == "external") {
        auto sim = swarm::chain::node::parse_peers(f.sim);
        if (!sim || sim->size() != 1) {
            std::cerr << "error: --clock external needs --sim HOST:PORT (the swarm-sim address)\n";
            return 1;
        }
        options.sim = sim->front();
    } else if (!f.sim.empty()) {
        std::cerr << "error: --sim is only used with --clock external\n";
        return 1;
    }
    options.block_interval_ms = f.block_interval_ms;
    options.slot_timeout_ms = f.slot_timeout_ms;
    options.admin_rpc = f.admin_rpc;
    options.datadir = f.datadir;
    options.genesis_path = f.genesis;
    options.key_path = f.key;
    options.p2p_port = f.p2p_port;
    options.rpc_port = f.rpc_port;
    auto level = swarm::chain::node::parse_log_level(f.log_level);
    if (!level) {
        std::cerr << "error: bad --log-level '" << f.log_level << "'\n";
        return 1;
    }
    options.log_level = *level;
    auto peers = swarm::chain::node::parse_peers(f.peers);
    if (!peers) {
        std::cerr << "error: --peers: " << peers.error().message << "\n";
        return 1;
    }
    options.peers = *peers;

    // Block the stop signals in every thread (the node's threads inherit this mask) and wait for them here.
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
    std::signal(SIGPIPE, SIG_IGN);

    auto node = swarm::chain::node::Node::start(options);
    if (!node) {
        std::cerr << "error: " << node.error().message << "\n";
        return 1;
    }
    // Both lines in one write (see Node::log): the launcher parses them out of a log shared with stderr.
    const std::string ports = "rpc 127.0.0.1:" + std::to_string((*node)->rpc_port()) + "\np2p 127.0.0.1:" +
                              std::to_string((*node)->p2p_port()) + "\n";
    std::cout.write(ports.data(), static_cast<std::streamsize>(ports.size()));
    std::cout.flush();

    int sig = 0;
    sigwait(&stop_signals, &sig);
    std::cerr << "info: signal " << sig << ", stopping\n";
    (*node)->stop();
    return 0;
}
