#pragma once
/// Starting swarm-node processes and the files every launch writes beside them (ABI files).
///
/// A node is started with ephemeral ports; once both servers are bound it prints `rpc 127.0.0.1:PORT` and
/// `p2p 127.0.0.1:PORT` on stdout (chain/node/README.md), which land in its log file, where start_node() reads
/// them. Not thread-safe (the launcher's main thread owns every Process).

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "chain/launcher/process.hpp"
#include "vm/base/result.hpp"

namespace swarm::chain::launcher {

/// One node to start.
struct NodeLaunch {
    /// Position in the launch (messages say "node <index>").
    uint32_t index = 0;
    std::string node_bin;
    std::string datadir;
    std::string genesis_path;
    /// Empty: a non-sealing node.
    std::string key_path;
    std::string log_path;
    /// "127.0.0.1:PORT" gossip addresses to dial.
    std::vector<std::string> peers;
    /// More flags (e.g. "--clock", "external", "--sim", "127.0.0.1:PORT").
    std::vector<std::string> extra_args;
    /// How long to wait for the two port lines.
    std::chrono::milliseconds ready_timeout{20000};
};

/// A started node and its bound ports.
struct RunningNode {
    Process process;
    uint16_t rpc_port = 0;
    uint16_t p2p_port = 0;
    std::string rpc_url() const { return "http://127.0.0.1:" + std::to_string(rpc_port); }
    std::string p2p_address() const { return "127.0.0.1:" + std::to_string(p2p_port); }
};

/// The port of an announcement line such as "rpc 127.0.0.1:8545" (prefix "rpc "), 0 when `line` holds none.
/// stdout and stderr share a log file and an unbuffered stderr line may be written in pieces, so the announcement
/// can follow a partial stderr line ("info: p2p: listening on port 35183rpc 127.0.0.1:37943"): it is looked for at
/// the end of the line, as "<prefix><dotted IPv4>:<port>".
uint16_t port_line(const std::string& line, std::string_view prefix);

/// The earlier nodes node `index` dials when a cluster is started one node at a time: index - 1, index - 2,
/// index - 4, ... (powers of two). Every node then has at most about 2 log2(N) peers, well inside a node's peer
/// limit (16) up to N = 128, and any two nodes are O(log N) hops apart. (Dialing every earlier node fills the
/// first nodes' peer slots, and the last nodes of a large swarm end up without a peer.) Ascending order.
std::vector<size_t> dial_targets(size_t index);

/// Starts the node and waits for its port lines. Fails naming the node and its log (with its last lines) when
/// the process exits first, the lines do not come within the timeout (the node is then stopped), or a stop was
/// requested meanwhile.
Result<RunningNode> start_node(const NodeLaunch& launch);

/// "node 2 (exit status 1), log /x/node-2.log:\n  <last lines>": a death notice for messages.
std::string death_notice(Process& process, const ExitStatus& status, size_t tail = 8);

/// Finds a sibling binary: `explicit_path` when given (must be executable), else `<dir of swarm>/<relative>` for
/// each relative path in `candidates` (e.g. "swarm-node", "../node/swarm-node"). Fails listing what was tried.
Result<std::string> find_binary(const std::string& explicit_path, const std::string& name,
                                const std::vector<std::string>& candidates);

/// Writes the ABI files of the native contracts into DIR/abi (Token.abi.json always; TaskTree.abi.json when the
/// kind exists and no prebuilt file was found) and returns {"token": path, "taskTree": path} (the task tree's
/// prebuilt ABI from the build or source tree is preferred). Fails naming the file.
Result<nlohmann::json> write_abi_files(const std::string& dir);

/// The "contracts" object of devnet.json / summary.json: addresses, kinds, ABI paths.
nlohmann::json contracts_json(const nlohmann::json& abi_paths);

/// Writes `doc` to `path` atomically (a temporary file renamed over it), so readers never see half a file.
Result<void> write_json_atomic(const std::string& path, const nlohmann::json& doc);

}  // namespace swarm::chain::launcher
