#pragma once
/// The decision-making core of one robot, without I/O: each tick it runs the EKF on the sensor input, folds
/// the chain view into the navigation GRF, steps the FSM and the navigator, and returns the velocity command,
/// the report to submit (if any) and the metric records. The networked controller wraps it: it converts the
/// simulator's frames and the node's logs into these inputs and signs the reports.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <vector>

#include "robots/behaviour/task_fsm.hpp"
#include "robots/controller/metrics.hpp"
#include "robots/controller/robot_profile.hpp"
#include "robots/navigation/navigation_grf.hpp"
#include "robots/navigation/navigator.hpp"
#include "robots/slam/ekf_slam.hpp"

namespace swarm::robots {

/// Everything that configures one robot's core.
struct RobotCoreConfig {
    RobotKind kind = RobotKind::kLowDrift;  ///< kMalicious forces fsm.misreport
    EkfConfig ekf;
    FsmConfig fsm;
    GrfConfig grf;
    NavigatorConfig navigator;
    /// Paper V-C: once a landmark is in the consensus set, robots freeze its location in their EKF. An EKF
    /// landmark within freeze_radius_m of a consensus entry is pinned there with variance freeze_variance_m2.
    bool freeze_confirmed_landmarks = false;
    double freeze_radius_m = 0.1;
    double freeze_variance_m2 = 1e-6;
    /// Known landmarks count as explored in the navigation GRF: every open landmark proposal (once, at the
    /// centre it first shows) and every landmark of the own EKF map with at least
    /// fsm.min_landmark_observations updates (once, where it then is) becomes a GRF point. Free-space
    /// reports are never made within fsm.free_space_clearance_m of a landmark, so without these points the
    /// variance peaks exactly at the landmarks and the gradient ascent leads every explorer into them.
    bool grf_known_landmarks = true;
    /// Bounded map memory: a landmark of the EKF map (not frozen) that no landmark update has matched for
    /// landmark_memory_ticks ticks is removed, so the robot's next visit estimates it afresh from that visit's
    /// readings. 0: every landmark is kept for the whole run (scenarios/README.md, controller.landmark_memory_ticks).
    uint32_t landmark_memory_ticks = 0;
    /// One report, one visit's estimate: a landmark of the EKF map (not frozen) is removed as soon as the robot
    /// reports it, so its next report of that landmark rests only on readings taken after this one. Without it
    /// a robot that stays at a landmark (it chooses Landmark Localization again and again, and never stops
    /// seeing it, so the map memory never runs out) averages every reading of its stay into each report: a
    /// high-drift robot parked for 300 s reported 0.3-1.1 mm from the landmark, as well as a low-drift one
    /// (scenarios/README.md, controller.fresh_landmark_reports).
    bool fresh_landmark_reports = false;
};

/// The sensor part of one tick.
struct SensorInput {
    OdometryInput odometry;                          ///< motion since the previous tick
    std::optional<PositionReading> position;         ///< when the position sensor reported
    std::span<const LandmarkObservation> landmarks;  ///< this tick's landmark readings (possibly none)
    bool landmark_sensor_ran = true;  ///< false: skip the landmark update (and its miss counting) this tick
};

/// The chain part of one tick (what the node's logs and calls told the client since the previous tick).
struct ChainInput {
    std::span<const ProposalView> proposals;  ///< open proposals now
    std::span<const Point2> consensus;        ///< the consensus set now
    std::span<const Point2> new_grf_points;   ///< free-space report locations and newly confirmed landmarks
    std::span<const ReportOutcome> outcomes;  ///< own report outcomes since the previous tick
    std::span<const RewardEvent> rewards;     ///< own Reward events since the previous tick
    double balance = 0.0;                     ///< own token balance (NaN if unknown)
};

/// The result of one tick.
struct TickResult {
    VelocityCommand command;
    Point2 goal;                          ///< where the navigator steered
    std::optional<ReportRequest> report;  ///< to sign and submit
    FsmOutput fsm;
    LandmarkUpdateStats slam;
    std::optional<SlamError> slam_error;  ///< an input the EKF refused this tick (the tick still ran)
    TickRecord record;
    std::vector<RewardRecord> rewards;  ///< one per reward event of this tick
};

/// One robot's core. Deterministic given the seed and the inputs. Not thread-safe.
class RobotCore {
  public:
    RobotCore(const RobotCoreConfig& config, uint64_t seed, const Pose2& initial, const Eigen::Matrix3d& initial_cov);

    /// Runs one tick. Never fails: input the EKF refuses is skipped and reported in slam_error. `truth` is
    /// used only for the metric record.
    TickResult tick(const SensorInput& sensors, const ChainInput& chain, const std::optional<Pose2>& truth = {});

    [[nodiscard]] const EkfSlam& slam() const noexcept { return ekf_; }
    [[nodiscard]] const TaskFsm& fsm() const noexcept { return fsm_; }
    [[nodiscard]] TaskFsm& fsm() noexcept { return fsm_; }
    [[nodiscard]] const NavigationGrf& grf() const noexcept { return grf_; }
    [[nodiscard]] const RobotCoreConfig& config() const noexcept { return config_; }
    [[nodiscard]] uint64_t ticks() const noexcept { return tick_; }

  private:
    void freeze_confirmed(std::span<const Point2> consensus);
    void add_known_landmarks(std::span<const ProposalView> proposals);
    void forget_unseen();
    void forget_reported(uint32_t id);

    RobotCoreConfig config_;
    EkfSlam ekf_;
    TaskFsm fsm_;
    NavigationGrf grf_;
    Navigator navigator_;
    uint64_t tick_ = 0;
    std::vector<LandmarkEstimate> landmarks_;  ///< scratch, reused every tick
    std::vector<LandmarkView> views_;          ///< scratch, reused every tick
    std::set<uint64_t> grf_proposals_;         ///< proposal ids already in the GRF
    std::set<uint32_t> grf_landmarks_;         ///< EKF landmark ids already in the GRF
    std::map<uint32_t, uint64_t> last_seen_;   ///< EKF landmark id -> tick of its last match (map memory)
};

}  // namespace swarm::robots
