#pragma once
/// `swarm genesis`: deterministic robot keys and the genesis file of a swarm chain.
///
/// Keys: robot i's key is PrivateKey::from_seed("swarmchain/robot/<seed>/<i>"), so a (seed, robot count) pair
/// always gives the same keys, addresses and genesis hash. Never use such keys for real funds.
///
/// Genesis: every robot is a Clique signer with a funded account (gas price may be zero, but wallets want a
/// balance); the token (swarm:token at 0x…5001, minter = the task tree) gives every robot the same initial token
/// balance; the task tree (swarm:task_tree at 0x…5002, when this build has it) gets its parameters from the
/// scenario (mode, swarm size, cluster radius). Timestamp 0, so two runs with one seed share the genesis hash.
///
/// Files: DIR/genesis.json, DIR/keys/robot-<i>.json ({"privateKey": "0x..", "address": "0x.."}, mode 0600) and
/// DIR/robot-addresses.json (a JSON array of the addresses, robot i at index i: swarm-sim's --robot-addresses).
/// Pure planning (make_genesis) is separate from writing (write_genesis) so tests need no files.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::chain::launcher {

/// What `swarm genesis` is asked for; every field has a documented default.
struct GenesisOptions {
    /// Robots (= signers = nodes). Default 0: taken from the scenario, else 15 (the small arena's 10 + 5).
    uint32_t robots = 0;
    /// Clique period in seconds. Default 0: from the scenario's time.block_period_ms, else 2.
    uint64_t period_s = 0;
    /// EIP-155 chain id. Default 1337.
    uint64_t chain_id = 1337;
    /// Scenario file (scenarios/README.md) for robot count, block period, contract mode and cluster radius.
    std::string scenario_path;
    /// Contract mode "H" (task tree) or "M" (baseline); empty = the scenario's chain.contract, else "H".
    std::string mode;
    /// Seeds the keys. Default: the scenario's seed, else 1.
    std::optional<uint64_t> seed;
    /// Each robot's initial token balance in base units. Default 100 tokens (100 * 10^18).
    uint256 tokens_per_robot = uint256{100} * uint256{1'000'000'000'000'000'000u};
    /// Each robot's ether balance in wei. Default 10^6 ether.
    uint256 wei_per_robot = uint256{1'000'000} * uint256{1'000'000'000'000'000'000u};
    /// Block gas limit. Default 30,000,000.
    uint64_t gas_limit = 30'000'000;
};

/// One robot's key.
struct RobotKey {
    uint32_t index = 0;
    PrivateKey key;
    Address address;
};

/// A planned genesis: the JSON document and the keys.
struct GenesisPlan {
    nlohmann::json genesis;
    std::vector<RobotKey> robots;
    uint64_t chain_id = 1337;
    uint64_t period_s = 2;
    std::string mode = "H";
    /// True when the task tree is in the genesis (this build has the swarm:task_tree kind).
    bool has_task_tree = false;
};

/// The key of robot `index` for `seed` (see the file comment).
PrivateKey robot_key(uint64_t seed, uint32_t index);

/// The keys of robots 0 .. count - 1 for `seed`.
std::vector<RobotKey> robot_keys(uint64_t seed, uint32_t count);

/// Plans the genesis. Fails naming the problem: an unreadable or invalid scenario (its own message), a block
/// period that is not whole seconds, zero robots, a bad mode. The plan's genesis is checked: it parses and its
/// native entries install (chain/natives).
Result<GenesisPlan> make_genesis(const GenesisOptions& options);

/// Writes DIR/keys/robot-<i>.json and DIR/robot-addresses.json (creating DIR and DIR/keys). Fails naming the file.
Result<void> write_robot_keys(const std::vector<RobotKey>& keys, const std::string& dir);

/// Writes DIR/genesis.json, the key files and the address list (write_robot_keys). Fails naming the file.
Result<void> write_genesis(const GenesisPlan& plan, const std::string& dir);

/// The path of robot i's key file under DIR.
std::string key_file_path(const std::string& dir, uint32_t index);

/// The path of the robot address list under DIR.
std::string robot_addresses_path(const std::string& dir);

/// The genesis hash of a genesis document (as every node computes it). Fails as parse_genesis/natives.
Result<Hash> genesis_hash(const nlohmann::json& genesis);

/// The summary `swarm genesis` prints: chain id, period, signers, contracts, files, genesis hash.
std::string describe(const GenesisPlan& plan, const std::string& dir);

}  // namespace swarm::chain::launcher
