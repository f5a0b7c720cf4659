#pragma once
/// The robot's four-state controller (paper V-A, Fig. 4) as a pure state machine: each tick it takes the
/// robot's own estimates and its view of the chain, and returns a motion command and at most one report to
/// submit. It owns the two-arm bandit (bandit.hpp) and learns from the rewards of its own reports.
///
///   Scout:                   random walk; after scout_ticks, choose the next task (epsilon-greedy).
///   Landmark Localization:   drive to a visible landmark, else to the nearest open landmark proposal, else
///                            search by gradient ascent on the navigation GRF; report the landmark once inside
///                            the scrutable range by its own estimate.
///   Free Space Exploration:  gradient-ascent walk (or, within the clearance of a known landmark, a straight
///                            drive out of it); after free_space_walk_ticks, report the current position
///                            estimate once it is far enough from every known landmark.
///   Report:                  random walk until the report's transaction is included or dropped; on a drop,
///                            resubmit up to max_resubmits times, then give up.
///
/// A malicious robot (paper V-B) runs the same machine but swaps the task of every report it sends: a
/// landmark it localized is reported as free space at the landmark, and a free-space position is reported as
/// a landmark.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string_view>
#include <vector>

#include "robots/behaviour/bandit.hpp"
#include "robots/common/geometry.hpp"
#include "robots/common/rng.hpp"

namespace swarm::robots {

/// The states of Fig. 4.
enum class FsmState : uint8_t {
    kScout,
    kLandmarkLocalization,
    kFreeSpaceExploration,
    kReport,
};

/// "scout", "landmark_localization", "free_space_exploration" or "report".
std::string_view to_string(FsmState s) noexcept;

/// FSM parameters; defaults suit the scenario's small arena (2 m x 2 m, 10 ticks/s, visible range 0.4 m,
/// scrutable range 0.15 m).
struct FsmConfig {
    BanditConfig bandit;
    /// Malicious: swap the task of every report (paper V-B).
    bool misreport = false;
    /// A landmark is reported only when the robot believes it is inside the landmark's scrutable range:
    /// estimated distance + report_confidence_sigmas * (relative position sigma) <= scrutable_range_m.
    double scrutable_range_m = 0.15;
    double report_confidence_sigmas = 0.0;
    /// ... and the landmark has had at least this many EKF updates.
    uint32_t min_landmark_observations = 5;
    /// A free-space report needs at least this distance from every known landmark (EKF map, consensus set,
    /// open landmark proposals).
    double free_space_clearance_m = 0.3;
    /// Free Space Exploration inside that clearance does not climb the GRF: it drives straight out of it
    /// (away from the landmarks that block a report, to a point clearance + free_space_escape_margin_m from
    /// them, inside `arena` by free_space_escape_wall_margin_m), so an explorer never lingers at a landmark.
    double free_space_escape_margin_m = 0.05;
    double free_space_escape_wall_margin_m = 0.1;
    /// The arena, for the escape goal (RobotCore sets it from the navigator's).
    Arena arena;
    /// Ticks of random walk in Scout before choosing a task.
    uint32_t scout_ticks = 10;
    /// Ticks of exploration in Free Space Exploration before the first moment a report may be sent.
    uint32_t free_space_walk_ticks = 50;
    /// Landmark Localization or Free Space Exploration without a report for this many ticks: back to Scout.
    uint32_t task_timeout_ticks = 600;
    /// Report waits at most this many ticks for an outcome, then acts as if the transaction was dropped.
    /// 0: wait for the client's outcome however long it takes.
    uint32_t report_timeout_ticks = 0;
    /// Resubmissions of a dropped report before giving up.
    uint32_t max_resubmits = 2;
    /// Reaching an open landmark proposal's centre (by estimate) within this radius without localizing a
    /// landmark marks the proposal visited; it is not navigated to again for proposal_revisit_ticks.
    double proposal_arrival_radius_m = 0.05;
    /// Verification (paper §III: "robots submit reports that contain information on whether existing proposals
    /// should be part of the consensus set"): a robot that reaches a proposal and has no landmark of its map
    /// within proposal_vote_radius_m of the centre reports free space at the centre, a vote against it in the
    /// weighted voting game. Without these votes a wrong proposal keeps its deposits forever, and floor(1/q_r)
    /// of them block every new proposal.
    bool vote_on_proposals = true;
    double proposal_vote_radius_m = 0.15;
    /// A visited proposal still open proposal_revisit_ticks later may be navigated to, and voted on, again: one
    /// vote per robot need not reach the 2/3 q_r T of deposits that settle a wrong proposal, whose deposits
    /// grow with every confirmation's inflation. 0: never again.
    uint32_t proposal_revisit_ticks = 600;
    /// floor(1/q_r) of the task tree (q_r = 1/4): with this many proposals open, a landmark report that would
    /// open another is rejected ("TaskTree: too many open proposals"). A robot that sees them all open does not
    /// localize a landmark farther than proposal_join_radius_m from every open proposal; it verifies the open
    /// ones instead, the only way to free a slot, oldest first (lowest id) rather than nearest first, so that
    /// votes gather on one proposal until it settles. 0: no limit.
    uint32_t max_open_proposals = 4;
    double proposal_join_radius_m = 0.05;
    /// Landmarks within this distance of a consensus-set entry are known: not reported again.
    double consensus_exclusion_radius_m = 0.1;
    /// Landmarks within this distance of one of the robot's own landmark reports of the last
    /// own_report_memory_ticks ticks are not reported again, and proposals there are not navigated to. The
    /// default 0 lets a robot report a landmark again at each visit (paper Fig. 4: each Landmark Localization
    /// ends in a report), which is how a few robots verify a proposal and the small arena confirms its three
    /// landmarks again and again (a cluster needs 2/3 q_r T of deposits, about ten reports at the start). An own
    /// report is forgotten earlier once a consensus-set entry lies within this distance of it (it was settled),
    /// so that after the small arena's removal from the consensus set the landmark is localized again.
    double own_report_exclusion_radius_m = 0.1;
    uint32_t own_report_memory_ticks = 0;
};

/// One landmark of the robot's EKF map.
struct LandmarkView {
    uint32_t id = 0;            ///< the EKF's stable landmark id
    Point2 position;            ///< world-frame estimate
    double sigma_m = 0.0;       ///< its position standard deviation (e.g. sqrt of half the covariance trace)
    uint32_t observations = 0;  ///< EKF updates it has received
    bool visible = false;       ///< observed this tick
};

/// An open proposal of the task-tree contract (a root-node cluster centre).
struct ProposalView {
    uint64_t id = 0;
    Point2 centre;
    bool landmark = false;  ///< the cluster holds landmark-localization reports
};

/// What became of one submitted report, as the chain client saw it.
enum class ReportStatus : uint8_t {
    kIncluded,  ///< its transaction is in the chain; report_id is the contract's id
    kDropped,   ///< its transaction will never be included (rejected, evicted, expired)
};

/// The outcome of the report with request id `request_id` (ReportRequest::request_id).
struct ReportOutcome {
    uint64_t request_id = 0;
    ReportStatus status = ReportStatus::kDropped;
    uint64_t report_id = 0;  ///< valid when status == kIncluded
};

/// A Reward(reportId, robot, amount) event of the robot's own report, amount in tokens (may be negative).
struct RewardEvent {
    uint64_t report_id = 0;
    double amount = 0.0;
};

/// Everything the FSM sees in one tick. Spans are borrowed for the call only.
struct FsmInput {
    Pose2 pose;                               ///< the EKF pose estimate
    double position_sigma_m = 0.0;            ///< its position standard deviation
    std::span<const LandmarkView> landmarks;  ///< the whole EKF map
    std::span<const ProposalView> proposals;  ///< open proposals on chain
    std::span<const Point2> consensus;        ///< the consensus set G
    std::span<const ReportOutcome> outcomes;  ///< outcomes that arrived since the last tick
    std::span<const RewardEvent> rewards;     ///< own Reward events since the last tick
};

/// A report to sign and submit: r.o in micrometres (rounded to nearest) and r.t.
struct ReportRequest {
    uint64_t request_id = 0;  ///< unique per FSM, increasing; echoed back in ReportOutcome
    int64_t x_um = 0;
    int64_t y_um = 0;
    Task task = Task::kLandmark;         ///< the task written into the report (swapped when misreporting)
    Task chosen_task = Task::kLandmark;  ///< the arm the robot chose (rewards are attributed to it)
    uint32_t attempt = 0;                ///< 0 for the first submission, k for the k-th resubmission
};

/// The FSM's decision for one tick.
struct FsmOutput {
    FsmState state = FsmState::kScout;  ///< the state after this tick
    Task task = Task::kLandmark;        ///< the task last chosen
    MotionCommand motion;
    std::optional<ReportRequest> report;
    std::optional<uint32_t> reported_landmark;  ///< EKF id of the landmark a new landmark report (`report`) is of
    uint32_t rewards_applied = 0;       ///< reward events attributed to an arm this tick
    uint32_t rewards_unattributed = 0;  ///< reward events for unknown report ids (ignored)
};

/// The state machine. A value type, deterministic given its seed; not thread-safe.
class TaskFsm {
  public:
    TaskFsm(const FsmConfig& config, uint64_t seed);

    /// Advances one tick. Order: report outcomes, then rewards (eq. (10)), then the state's logic. Never fails:
    /// unknown request or report ids are ignored.
    FsmOutput step(const FsmInput& in);

    [[nodiscard]] FsmState state() const noexcept { return state_; }
    [[nodiscard]] Task task() const noexcept { return task_; }
    [[nodiscard]] const TaskBandit& bandit() const noexcept { return bandit_; }
    [[nodiscard]] TaskBandit& bandit() noexcept { return bandit_; }
    [[nodiscard]] const FsmConfig& config() const noexcept { return config_; }
    /// Steps taken so far.
    [[nodiscard]] uint64_t tick() const noexcept { return tick_; }
    /// Ticks spent in the current state before this tick.
    [[nodiscard]] uint64_t ticks_in_state() const noexcept { return ticks_in_state_; }
    /// The chosen task of included report `report_id` (the arm its rewards go to), or nullopt if the id is
    /// not one of this robot's included reports.
    [[nodiscard]] std::optional<Task> task_of_report(uint64_t report_id) const { return ledger_.task_of(report_id); }
    /// Reports emitted so far (resubmissions included).
    [[nodiscard]] uint64_t reports_sent() const noexcept { return reports_sent_; }

  private:
    struct OwnReport {
        Point2 position;
        uint64_t tick;
    };

    void enter(FsmState s);
    void apply_outcomes(const FsmInput& in, FsmOutput& out);
    void scout(FsmOutput& out);
    void localize(const FsmInput& in, FsmOutput& out);
    void explore(const FsmInput& in, FsmOutput& out);
    void report(FsmOutput& out);
    /// Sends a report of `observed` at `position` for the arm `chosen` (they differ for a proposal vote).
    void emit(Point2 position, Task chosen, Task observed, uint32_t attempt, FsmOutput& out);
    [[nodiscard]] bool landmark_known(Point2 p, std::span<const Point2> consensus) const;
    [[nodiscard]] bool far_from_landmarks(Point2 p, const FsmInput& in) const;
    /// A goal outside the free-space clearance of every known landmark near `p`, nullopt if none is found.
    [[nodiscard]] std::optional<Point2> clearance_goal(Point2 p, double yaw_rad, const FsmInput& in) const;

    FsmConfig config_;
    Rng rng_;
    TaskBandit bandit_;
    ReportLedger ledger_;
    FsmState state_ = FsmState::kScout;
    Task task_ = Task::kLandmark;
    uint64_t tick_ = 0;
    uint64_t ticks_in_state_ = 0;
    uint64_t next_request_id_ = 1;
    uint64_t reports_sent_ = 0;
    std::map<uint64_t, Task> outstanding_;         ///< request id -> chosen task, until an outcome arrives
    std::optional<ReportRequest> waiting_;         ///< the request the Report state waits for
    std::optional<ReportStatus> waiting_outcome_;  ///< its outcome, once it arrived
    bool transitioned_ = false;                    ///< enter() was called during this step
    std::optional<uint32_t> target_landmark_;
    std::optional<uint64_t> target_proposal_;
    std::map<uint64_t, uint64_t> visited_proposals_;  ///< proposal id -> tick of the last visit
    std::vector<OwnReport> own_landmark_reports_;
};

}  // namespace swarm::robots
