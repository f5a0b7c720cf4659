#include "chain/launcher/devnet.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include "chain/launcher/genesis_writer.hpp"
#include "chain/launcher/nodes.hpp"
#include "chain/launcher/process.hpp"

namespace swarm::chain::launcher {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Result<std::string> make_out_dir(const std::string& out) {
    if (!out.empty()) {
        std::error_code ec;
        fs::create_directories(out, ec);
        if (ec) return fail_msg("--out: cannot create " + out + ": " + ec.message());
        return fs::absolute(out).string();
    }
    std::string templ = (fs::temp_directory_path() / "swarm-devnet-XXXXXX").string();
    if (::mkdtemp(templ.data()) == nullptr) return fail_msg("cannot create a directory under /tmp");
    return templ;
}

std::vector<Process*> processes_of(std::vector<RunningNode>& nodes) {
    std::vector<Process*> ps;
    for (auto& n : nodes) ps.push_back(&n.process);
    return ps;
}

}  // namespace

int run_devnet(const DevnetOptions& o) {
    if (o.nodes == 0) {
        std::cerr << "error: --nodes: at least one node is needed\n";
        return 1;
    }
    if (o.period_s == 0) {
        std::cerr << "error: --period: must be at least 1 second\n";
        return 1;
    }
    auto node_bin = find_binary(o.node_bin, "node", {"swarm-node", "../node/swarm-node"});
    if (!node_bin) {
        std::cerr << "error: " << node_bin.error().message << "\n";
        return 1;
    }
    auto dir = make_out_dir(o.out);
    if (!dir) {
        std::cerr << "error: " << dir.error().message << "\n";
        return 1;
    }
    GenesisOptions g;
    g.robots = o.nodes;
    g.period_s = o.period_s;
    g.chain_id = o.chain_id;
    g.seed = o.seed;
    auto plan = make_genesis(g);
    if (!plan) {
        std::cerr << "error: " << plan.error().message << "\n";
        return 1;
    }
    if (auto w = write_genesis(*plan, *dir); !w) {
        std::cerr << "error: " << w.error().message << "\n";
        return 1;
    }
    auto abi = write_abi_files(*dir);
    if (!abi) {
        std::cerr << "error: " << abi.error().message << "\n";
        return 1;
    }
    const std::string genesis_path = (fs::path(*dir) / "genesis.json").string();
    const std::string devnet_json = (fs::path(*dir) / "devnet.json").string();
    fs::remove(devnet_json);

    std::vector<RunningNode> nodes;
    nodes.reserve(o.nodes);
    for (uint32_t i = 0; i < o.nodes; ++i) {
        NodeLaunch l;
        l.index = i;
        l.node_bin = *node_bin;
        l.datadir = (fs::path(*dir) / ("node-" + std::to_string(i)) / "data").string();
        l.genesis_path = genesis_path;
        l.key_path = key_file_path(*dir, i);
        l.log_path = (fs::path(*dir) / ("node-" + std::to_string(i) + ".log")).string();
        for (size_t t : dial_targets(nodes.size())) l.peers.push_back(nodes[t].p2p_address());
        l.extra_args = {"--log-level", o.log_level};
        auto node = start_node(l);
        if (!node) {
            std::cerr << "error: " << node.error().message << "\n";
            stop_all(processes_of(nodes));
            return 1;
        }
        nodes.push_back(std::move(*node));
    }

    auto hash = genesis_hash(plan->genesis);
    json info = {{"chainId", plan->chain_id},
                 {"period", plan->period_s},
                 {"genesis", genesis_path},
                 {"genesisHash", hash ? to_hex_0x(hash->view()) : std::string()},
                 {"nodes", json::array()},
                 {"contracts", contracts_json(*abi)}};
    for (uint32_t i = 0; i < o.nodes; ++i) {
        info["nodes"].push_back({{"index", i},
                                 {"rpc", nodes[i].rpc_url()},
                                 {"p2p", nodes[i].p2p_address()},
                                 {"signer", plan->robots[i].address.hex()},
                                 {"keyFile", key_file_path(*dir, i)},
                                 {"log", nodes[i].process.log_path()},
                                 {"datadir", (fs::path(*dir) / ("node-" + std::to_string(i)) / "data").string()},
                                 {"pid", nodes[i].process.pid()}});
    }
    if (auto w = write_json_atomic(devnet_json, info); !w) {
        std::cerr << "error: " << w.error().message << "\n";
        stop_all(processes_of(nodes));
        return 1;
    }
    std::cout << "devnet: " << o.nodes << " nodes, chain id " << plan->chain_id << ", block period "
              << plan->period_s << " s, directory " << *dir << "\n";
    for (uint32_t i = 0; i < o.nodes; ++i)
        std::cout << "  node " << i << "  " << nodes[i].rpc_url() << "  signer " << plan->robots[i].address.hex()
                  << "  key " << key_file_path(*dir, i) << "\n";
    std::cout << "  token      " << info["contracts"]["token"]["address"].get<std::string>() << "\n";
    if (info["contracts"].contains("taskTree"))
        std::cout << "  task tree  " << info["contracts"]["taskTree"]["address"].get<std::string>() << "\n";
    std::cout << "ready " << devnet_json << std::endl;

    int status = 0;
    while (!stop_requested()) {
        for (auto& n : nodes) {
            if (auto st = n.process.poll()) {
                std::cerr << "error: " << death_notice(n.process, *st) << "\n";
                status = 1;
                break;
            }
        }
        if (status != 0) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (status == 0) std::cerr << "devnet: stopping " << o.nodes << " nodes\n";
    stop_all(processes_of(nodes));
    return status;
}

}  // namespace swarm::chain::launcher
