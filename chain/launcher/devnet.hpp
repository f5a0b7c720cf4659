#pragma once
/// `swarm devnet`: N sealing swarm-node processes on loopback with the native contracts pre-deployed, as anvil or
/// geth --dev give one node. Writes DIR/genesis.json, DIR/keys/, DIR/node-<i>/ (data directories),
/// DIR/node-<i>.log, DIR/abi/ and, once every node is up, DIR/devnet.json:
///
///     { "chainId": 1337, "period": 1, "genesis": "DIR/genesis.json", "genesisHash": "0x..",
///       "nodes": [ { "index": 0, "rpc": "http://127.0.0.1:PORT", "p2p": "127.0.0.1:PORT",
///                    "signer": "0x..", "keyFile": "DIR/keys/robot-0.json", "log": "DIR/node-0.log",
///                    "datadir": "DIR/node-0/data", "pid": 1234 } ],
///       "contracts": { "token": { "kind": "swarm:token", "address": "0x..5001", "abi": "path" },
///                      "taskTree": { "kind": "swarm:task_tree", "address": "0x..5002", "abi": "path" } } }
///
/// Node i dials every node before it, so the nodes form a full mesh. The devnet runs until SIGINT/SIGTERM (exit 0
/// after stopping every node) or until a node dies (every other node is stopped; exit 1 naming the node and its
/// log). Not thread-safe: run from the main thread.

#include <cstdint>
#include <string>

#include "vm/base/result.hpp"

namespace swarm::chain::launcher {

/// `swarm devnet` flags; every field has a documented default.
struct DevnetOptions {
    /// Sealing nodes (each a Clique signer). Default 3.
    uint32_t nodes = 3;
    /// Output directory; empty = a fresh /tmp/swarm-devnet-XXXXXX.
    std::string out;
    /// Clique period in seconds. Default 1.
    uint64_t period_s = 1;
    /// Chain id. Default 1337.
    uint64_t chain_id = 1337;
    /// Key seed. Default 1.
    uint64_t seed = 1;
    /// swarm-node binary; empty = next to `swarm` (or ../node/swarm-node in a build tree).
    std::string node_bin;
    /// Passed to every node's --log-level. Default "info".
    std::string log_level = "info";
};

/// Runs the devnet until stopped (see the file comment). Returns the process exit status: 0 after a stop signal,
/// 1 when a node died or could not start (the message is printed on stderr).
int run_devnet(const DevnetOptions& options);

}  // namespace swarm::chain::launcher
