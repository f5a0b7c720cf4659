#pragma once
/// The task-tree contract of the paper (§III-IV, Definitions 1-3, eqs. 2-8, Figs. 2-3) as a native contract:
/// robots submit reports (Definition 1) with a deposit of q_r of their token balance; the contract keeps the
/// task tree N0 (mission) -> {N1 landmark localization, N2 free-space exploration} (Definition 2, Fig. 2),
/// clusters every node's reports by descent on its GRF variance field (eqs. 7-8), verifies root clusters by
/// the 2/3 q_r T deposit supermajority, runs the asset-superiority weighted voting game (C_L vs C_E), adds the
/// centres of winning landmark coalitions to the consensus set G (Definition 3), and pays the rewards of
/// eqs. (2)-(6) top-down (Fig. 3) through the token (contracts/token), of which it is the minter: inflation is
/// minted, penalties are burned, deposits are held in the task tree's own token balance. Every change of a
/// report's reward or deposit emits Reward(reportId, robot, amount), amount being the change of the robot's
/// wallet caused by that report (negative for the deposit taken at submission), so that
/// wallet changes = sum of Reward amounts and supply changes = sum of Reward amounts + change of deposits.
///
/// How the paper is read where it is vague is documented in contracts/task_tree/README.md.
///
/// ABI (Solidity signatures; positions in micrometres; task 1 = landmark localization, 2 = free space):
///   submitReport(int256 x, int256 y, uint8 task) returns (uint256 reportId)
///   balanceOf(address) returns (uint256)              token balance (a view through the token)
///   totalSupply() returns (uint256)                   token supply (T in the supermajority)
///   reportCount() returns (uint256)
///   getReport(uint256 id) returns (address robot, int256 x, int256 y, uint8 task, uint256 deposit,
///                                  int256 reward, uint8 status, uint64 blockNumber)
///   reportsOf(address robot) returns (uint256[] ids)
///   depositsOf(address robot) returns (uint256)       outstanding deposits of a robot
///   outstandingDeposits() returns (uint256)           all outstanding deposits (the task tree's token balance)
///   proposals() returns (uint256[] ids, int256[] xs, int256[] ys, uint256[] deposits)  open root clusters
///   consensusSet() returns (uint256[] landmarkIds, int256[] xs, int256[] ys)
///   landmarkCount() returns (uint256)
///   getLandmark(uint256 id) returns (int256 x, int256 y, uint64 confirmedBlock, bool active)
///   clusters(uint8 node) returns (uint256[] ids, int256[] xs, int256[] ys, uint256[] sizes, uint256[] deposits)
///       node 0 (N0), 1 (N1) or 2 (N2); each cluster of live reports (settled ones have left N0 and N1) named
///       by its smallest report id, centred by eq. 5 (plain mean when it holds no deposit), its size and the
///       sum of its deposits
///   clusterOf(uint8 node, uint256 reportId) returns (uint256[] members)   report ids of its cluster at the
///       node (empty when the report is not in that node; just itself once settled)
///   params() returns (...)                           see TaskTreeParams
///   events Reward(uint256 indexed reportId, address indexed robot, int256 amount),
///          LandmarkConfirmed(uint256 indexed landmarkId, int256 x, int256 y), LandmarkRemoved(uint256 indexed)
///
/// Report status (getReport): 1 pending (deposit held), 2 refunded (free-space report of a landmark-free
/// cluster, deposit returned, eq. 3 second branch), 3 won (settled in the winning coalition), 4 lost
/// (settled in the losing coalition).

#include <cstdint>
#include <map>
#include <memory>
#include <string_view>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/native/contract.hpp"
#include "vm/native/registry.hpp"

namespace swarm::contracts::task_tree {

/// The native kind name; the account code is vm::native::native_code(kKind).
inline constexpr std::string_view kKind = "swarm:task_tree";

/// The account code of a task-tree account.
bytes code();

/// The fixed cross-team addresses (BRIEF item 13).
inline constexpr uint64_t kDefaultTaskTreeAddressLow = 0x5002;
inline constexpr uint64_t kDefaultTokenAddressLow = 0x5001;
/// 0x0000000000000000000000000000000000005002.
Address default_task_tree_address() noexcept;
/// 0x0000000000000000000000000000000000005001.
Address default_token_address() noexcept;

/// The contract mode (paper §V): H = the task tree (mission and task rewards), M = the baseline of
/// reference [12] (the mission rewards of eqs. 2 and 3 only; eqs. 4 and 6 add nothing).
enum class Mode : uint8_t { h = 0, m = 1 };

/// Report tasks (Definition 1's t).
inline constexpr uint8_t kTaskLandmark = 1;
inline constexpr uint8_t kTaskFreeSpace = 2;

/// Report status values (getReport's status).
inline constexpr uint8_t kStatusPending = 1;
inline constexpr uint8_t kStatusRefunded = 2;
inline constexpr uint8_t kStatusWon = 3;
inline constexpr uint8_t kStatusLost = 4;

/// Part of the contract's definition (not a parameter): an insert into a node's clustering re-runs the
/// descents of the new report and of at most this many of the most recent reports within three length
/// scales of it (GrfClustering's redescent cap).
inline constexpr uint32_t kRedescentCap = 2;

/// Task-tree nodes for the cluster views.
inline constexpr uint8_t kNodeRoot = 0;
inline constexpr uint8_t kNodeLandmark = 1;
inline constexpr uint8_t kNodeFreeSpace = 2;

/// Everything fixed at genesis. Integers only. The genesis JSON "params" object uses the snake_case names
/// given in each comment ("JSON: name"); a missing field keeps the default shown. Amounts are token base
/// units (the token has 18 decimals: 1 token = 10^18).
struct TaskTreeParams {
    /// JSON: "mode", the string "H" or "M". Default H.
    Mode mode = Mode::h;
    /// JSON: "token", hex address of the token the task tree mints. Default 0x…5001.
    Address token = default_token_address();
    /// JSON: "swarm_size", |S|, the number of robots (eq. 6's I_E). Default 15. Must be >= 1.
    uint64_t swarm_size = 15;
    /// JSON: "per_robot_balance", each robot's genesis token balance (decimal string or number). The task
    /// tree does not hold balances; the genesis installer gives every robot this much through TokenGenesis.
    /// Default 100 tokens (10^20).
    uint256 per_robot_balance = uint256{100} * uint256{1'000'000'000'000'000'000u};
    /// JSON: "initial_supply", T0 (eq. 4's I_L = T0 / 15). 0 (the default) means swarm_size *
    /// per_robot_balance.
    uint256 initial_supply;
    /// JSON: "q_r_num" / "q_r_den": the relative asset quota q_r = num / den (§III; 1/4 in the paper). The
    /// deposit is floor(balance * num / den); at most floor(den / num) open proposals. 1 <= num <= den <= 2^32.
    uint64_t q_r_num = 1;
    uint64_t q_r_den = 4;
    /// JSON: "landmark_inflation", I_L of eq. 4 in base units. 0 (the default) means T0 / 15 (the paper).
    uint256 landmark_inflation;
    /// JSON: "exploration_factor_num" / "exploration_factor_den": I_E = num / (den * |S|) * I_L (eq. 6:
    /// I_E = 3 / (2 |S|) I_L). Defaults 3 and 2. den >= 1.
    uint64_t exploration_factor_num = 3;
    uint64_t exploration_factor_den = 2;
    /// JSON: "root_length_scale_um", "landmark_length_scale_um", "free_length_scale_um": the GRF length
    /// scale sigma = sqrt(l) of eq. 8 at N0, N1 and N2, in micrometres (l = sigma^2). Default 50,000 um
    /// (5 cm) for each. 1 <= sigma <= 2^30.
    int64_t root_length_scale_um = 50'000;
    int64_t landmark_length_scale_um = 50'000;
    int64_t free_length_scale_um = 50'000;
    /// JSON: "grf_noise_shift": the diagonal jitter of every GRF's covariance matrix is 2^-shift.
    /// Default 10 (about 1e-3). 0..30.
    uint32_t grf_noise_shift = 10;
    /// JSON: "root_tolerance_um", "landmark_tolerance_um": two reports of a node are in one cluster when
    /// their descents end within this distance (single linkage). 0 means one length scale. Default
    /// 12,500 um (a quarter of the default length scale): descents into one minimum end within a few
    /// millimetres, and a link radius well below the spacing of dense free-space reports keeps single
    /// linkage from chaining a whole arena into one cluster.
    int64_t root_tolerance_um = 12'500;
    int64_t landmark_tolerance_um = 12'500;
    /// JSON: "max_descent_steps": cap on the field evaluations of one descent. Default 24. 1..256.
    uint32_t max_descent_steps = 24;
    /// JSON: "neighbour_cap": the local GP of a point uses at most this many reports (the most recent ones
    /// of its 3 x 3 cell block). Default 32. 1..256.
    uint32_t neighbour_cap = 32;
    /// JSON: "distance_scale_um": d(.,.) of eq. 4 is the Euclidean distance divided by this, capped at 1.
    /// Default 100,000 um (10 cm). >= 1.
    int64_t distance_scale_um = 100'000;
    /// JSON: "distance_penalty": eq. 4 with d uncapped, so that a landmark report farther than
    /// distance_scale_um from its cluster's centre has a negative (1 - d) and is penalized ("penalizing
    /// inaccurate reports (4)", paper §V-D): the reports with (1 - d) > 0 share I_L in proportion to it, and
    /// a report with (1 - d) < 0 loses I_L (d - 1) / (sum of the positive terms) of its payout m0, at most m0.
    /// Default false: d capped at 1, an inaccurate report is merely not rewarded.
    bool distance_penalty = false;
    /// JSON: "removal_delay_blocks": a confirmed landmark leaves the consensus set this many blocks after
    /// its confirmation (the small-arena rule, §V-B). 0 (the default) keeps landmarks for good.
    uint64_t removal_delay_blocks = 0;
};

/// Why genesis parameters are refused.
enum class [[nodiscard]] TaskTreeError : uint8_t{
    invalid_quota,         ///< q_r_num / q_r_den out of range
    invalid_swarm_size,    ///< swarm_size == 0
    invalid_length_scale,  ///< a length scale out of range
    invalid_noise,         ///< grf_noise_shift > 30
    invalid_tolerance,     ///< a negative tolerance
    invalid_steps,         ///< max_descent_steps or neighbour_cap out of range
    invalid_distance,      ///< distance_scale_um < 1
    invalid_exploration,   ///< exploration_factor_den == 0
    zero_token,            ///< token is the zero address
    supply_overflow,       ///< swarm_size * per_robot_balance overflows
};

/// A short English description.
const char* to_string(TaskTreeError e) noexcept;

/// T0: params.initial_supply, or swarm_size * per_robot_balance when that is 0 (wraps on overflow, which
/// genesis_storage refuses).
uint256 initial_supply(const TaskTreeParams& params) noexcept;
/// I_L: params.landmark_inflation, or T0 / 15 when that is 0.
uint256 landmark_inflation(const TaskTreeParams& params) noexcept;

/// Checks the parameters. Returns the first problem found.
Result<void, TaskTreeError> validate(const TaskTreeParams& params) noexcept;

/// The storage slots (non-zero only, in slot order) of a task-tree account at genesis: the parameters,
/// no reports. The chain's genesis installer writes them into the account together with code(); the token
/// account's own genesis (robot balances, minter = the task tree's address) is the installer's, via
/// contracts/token's TokenGenesis. Returns the validation error for bad parameters.
Result<std::map<uint256, uint256>, TaskTreeError> genesis_storage(const TaskTreeParams& params);

/// A new task-tree definition. The definition holds a cache of the GRFs and clusterings of every task-tree
/// account it serves, a pure function of the account's storage (checked against a digest of the report
/// sequence and rebuilt from storage when it differs), so results never depend on it. Thread-safe.
std::unique_ptr<vm::native::NativeContract> make_task_tree();

/// Registers the task tree in `registry` (call once at start-up, e.g. with vm::native::default_registry()).
Result<const vm::native::NativeContract*, vm::native::RegistryError> register_task_tree(
    vm::native::NativeRegistry& registry);

}  // namespace swarm::contracts::task_tree
