#pragma once
/// `swarm run SCENARIO`: one experiment run. Writes DIR/genesis.json and DIR/keys/ from the scenario (robot count,
/// block period, contract mode), starts swarm-sim (`--port 0 --clock-clients N` in lockstep), N swarm-node
/// processes (signers, peered in a full mesh; in lockstep with `--clock external --sim HOST:PORT`) and N
/// swarm-robot controllers (`--sim --id --rpc --key --task-tree --scenario --seed --out`), connects to the
/// simulator as a control client and to node 0's RPC, and prints a progress line: simulated time, blocks,
/// confirmed landmarks, the richest and the poorest robot's tokens, the real-time factor.
///
/// The launcher closes the paper's loop (PROTOCOL.md, control role): every LandmarkConfirmed event of the task tree
/// is matched to the nearest true landmark and sent to the simulator as ConfirmLandmark, so confirmed landmarks
/// move (small arena) and the consensus error can be measured.
///
/// The run ends when the simulator ends it (RunEnded), on SIGINT/SIGTERM, or when any process dies (then the exit
/// status is 1 and the message names the process and its log). Every process is stopped (SIGTERM to its process
/// group, SIGKILL after a grace period). DIR keeps: summary.json, progress.csv (one row per progress sample),
/// landmarks.csv (every landmark event with the consensus position and error), balances.csv (robot token balances
/// over time), truth.csv (the simulator's ground truth), sim.log, node-<i>.log, robot-<i>.log, node-<i>/data,
/// robot-<i>/ (the controllers' own output).
/// Not thread-safe: run from the main thread.

#include <cstdint>
#include <optional>
#include <string>

namespace swarm::chain::launcher {

/// `swarm run` flags; every field has a documented default.
struct RunOptions {
    /// Scenario JSON file. Required.
    std::string scenario_path;
    /// Overrides the scenario's seed. Default: the scenario's.
    std::optional<uint64_t> seed;
    /// Output directory. Default runs/<scenario name>-seed<seed>.
    std::string out;
    /// "lockstep" or "realtime". Default: the scenario's clock.mode.
    std::string mode;
    /// Overrides time.duration_ticks. Default: the scenario's.
    std::optional<uint64_t> duration_ticks;
    /// Binaries; empty = beside `swarm` or in the build tree.
    std::string sim_bin;
    std::string node_bin;
    std::string robot_bin;
    /// No progress line. Default false.
    bool quiet = false;
};

/// Runs the scenario (see the file comment). Returns the process exit status: 0 when the simulator completed the
/// run or a stop signal ended it cleanly, 1 when a process died or could not start, 2 for a bad scenario.
int run_scenario(const RunOptions& options);

}  // namespace swarm::chain::launcher
