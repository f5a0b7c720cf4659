#pragma once
/// Turns a goal point into a unicycle velocity command for the robot's estimated pose, within speed limits.

#include "robots/common/geometry.hpp"

namespace swarm::robots {

/// Controller parameters (e-puck-like defaults: DESIGN.md speeds 7-18 cm/s).
struct GoalControllerConfig {
    double max_speed_mps = 0.1;
    double max_turn_radps = 2.0;
    double turn_gain = 3.0;          ///< omega = turn_gain * heading error, then clamped
    double arrival_radius_m = 0.01;  ///< closer than this: stop
    double slow_radius_m = 0.05;     ///< speed scales down linearly inside this radius
    double turn_in_place_rad = 1.2;  ///< heading errors above this: turn without driving
};

/// Proportional heading controller with speed limits. Stateless; thread-safe.
class GoalController {
  public:
    explicit GoalController(const GoalControllerConfig& config = {}) noexcept : config_(config) {}

    /// The command that drives from `pose` toward `goal`: v in [0, max_speed], |omega| <= max_turn. Zero when
    /// within arrival_radius_m or when an input is not finite.
    [[nodiscard]] VelocityCommand steer(const Pose2& pose, Point2 goal) const noexcept;

    [[nodiscard]] const GoalControllerConfig& config() const noexcept { return config_; }

  private:
    GoalControllerConfig config_;
};

}  // namespace swarm::robots
