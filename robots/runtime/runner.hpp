#pragma once
/// One swarm-robot process: connects to the simulator as robot `id` (simulator/protocol, role robot), builds its
/// configuration from the Welcome's normalized scenario, and per SensorFrame runs the chain client (receipts,
/// rewards, views), the decision core (EKF, FSM, bandit, navigation), signs and sends the report it asks for
/// before answering the frame (so a lockstep slot sees it), answers with the Command and writes its outputs
/// (outputs.hpp). Without the chain (scenario chain.enabled = false) it runs the W-MSR baseline over the belief
/// directory (belief_board.hpp).

#include <atomic>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "robots/runtime/setup.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::robots {

enum class LogLevel : uint8_t { kDebug, kInfo, kWarn, kError };

/// "debug", "info", "warn", "error"; nullopt otherwise.
std::optional<LogLevel> log_level_from_string(std::string_view s) noexcept;

/// The command line of swarm-robot.
struct RobotOptions {
    std::string sim_host = "127.0.0.1";
    uint16_t sim_port = 0;
    uint32_t id = 0;
    std::string rpc_url;        ///< required when the scenario uses the chain
    std::string key_file;       ///< required when the scenario uses the chain
    Address task_tree;          ///< the task-tree contract
    std::string scenario_file;  ///< optional: checked against the simulator's robot type for this id
    uint64_t seed = 1;
    std::string out_dir;
    std::string peer_dir;       ///< W-MSR belief directory; empty: <out_dir>/../wmsr-beliefs
    LogLevel log_level = LogLevel::kInfo;
    uint32_t chain_poll_ticks = 2;      ///< poll the node every this many ticks
    uint32_t wmsr_every_ticks = 10;     ///< W-MSR exchange period
    bool legacy_transactions = false;   ///< EIP-155 legacy instead of EIP-1559
    int connect_timeout_ms = 20000;     ///< keep trying to reach the simulator this long
    ControllerOverrides overrides;
};

/// Reads a key file in swarm-node's format: JSON {"privateKey": "0x..."} or bare 64 hex digits (0x optional).
/// Fails with a message naming the file and the problem.
Result<PrivateKey> load_key_file(const std::string& path);

/// Runs the robot until the run ends, the simulator closes, or `stop` becomes true (checked at least every
/// 200 ms). Returns the process exit code: 0 after RunEnded or a stop request, 1 on an error (printed to `log`
/// as "error: ..." naming the problem).
int run_robot(const RobotOptions& options, const std::atomic<bool>& stop, std::ostream& log);

}  // namespace swarm::robots
