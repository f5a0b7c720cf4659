#pragma once
/// A tiny stand-in for the simulator and the chain, for closed-loop tests and the benchmark of the robot
/// core: unicycle kinematics in a rectangular arena, uniform sensor noise, and a chain that includes every
/// report on the next tick and rewards it by a simple rule against the ground truth.

#include <cstdint>
#include <optional>
#include <vector>

#include "robots/common/geometry.hpp"
#include "robots/common/rng.hpp"
#include "robots/controller/robot_core.hpp"

namespace swarm::robots::testing {

struct MiniWorldConfig {
    Arena arena;
    std::vector<Point2> landmarks;
    double visible_range_m = 0.4;
    double scrutable_range_m = 0.15;
    SensorNoise noise;
    double dt_s = 0.1;
};

/// The simulator's default noise (scenarios/README.md): high drift, and low drift derived by the paper's ratios.
SensorNoise high_drift_noise();
SensorNoise low_drift_noise();

/// The true robot and its sensors.
class MiniWorld {
  public:
    MiniWorld(const MiniWorldConfig& config, uint64_t seed, const Pose2& start);

    /// Applies `cmd` for one tick; the sensors then read the new state (landmarks in the robot frame, with the
    /// simulator's ids and in/out-of-scrutable-range flags, as the real protocol sends them).
    void step(const VelocityCommand& cmd);

    [[nodiscard]] const Pose2& truth() const noexcept { return truth_; }
    [[nodiscard]] const OdometryInput& odometry() const noexcept { return odometry_; }
    [[nodiscard]] const PositionReading& position() const noexcept { return position_; }
    [[nodiscard]] const std::vector<LandmarkObservation>& landmarks() const noexcept { return observations_; }
    [[nodiscard]] const MiniWorldConfig& config() const noexcept { return config_; }

    /// The sensor input for the robot core.
    [[nodiscard]] SensorInput sensors() const;

  private:
    void sense();
    MiniWorldConfig config_;
    Rng rng_;
    Pose2 truth_;
    OdometryInput odometry_;
    PositionReading position_;
    std::vector<LandmarkObservation> observations_;
};

/// A chain that includes every report one tick after it is sent. Rewards: a landmark report within
/// `good_radius_m` of a true landmark earns +10, any other landmark report -5; a free-space report farther
/// than `good_radius_m` from every landmark earns +2, one near a landmark -5. Free-space reports go into the
/// GRF points.
class MiniChain {
  public:
    MiniChain(std::vector<Point2> landmarks, double good_radius_m);

    /// Takes this tick's report (if any) for inclusion on the next tick.
    void submit(const std::optional<ReportRequest>& report);

    /// The chain input for the next tick (outcomes, rewards, new GRF points) and clears them after.
    ChainInput next();

    [[nodiscard]] const std::vector<ReportRequest>& history() const noexcept { return history_; }
    [[nodiscard]] double balance() const noexcept { return balance_; }

  private:
    std::vector<Point2> landmarks_;
    double good_radius_m_;
    std::vector<ReportRequest> queued_;
    std::vector<ReportRequest> history_;
    std::vector<ReportOutcome> outcomes_;
    std::vector<RewardEvent> rewards_;
    std::vector<Point2> grf_points_;
    uint64_t next_report_id_ = 1;
    double balance_ = 100.0;
};

/// Converts micrometres to a world point.
inline Point2 from_um(int64_t x_um, int64_t y_um) {
    return {static_cast<double>(x_um) * 1e-6, static_cast<double>(y_um) * 1e-6};
}

/// Distance from p to the nearest of `points` (infinity if empty).
double nearest_distance(Point2 p, const std::vector<Point2>& points);

/// A RobotCoreConfig matched to `world` for a robot of `kind`.
RobotCoreConfig core_config_for(const MiniWorldConfig& world, RobotKind kind);

}  // namespace swarm::robots::testing
