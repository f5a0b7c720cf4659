#include "robots/navigation/goal_controller.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::robots {

VelocityCommand GoalController::steer(const Pose2& pose, Point2 goal) const noexcept {
    const double dx = goal.x_m - pose.x_m;
    const double dy = goal.y_m - pose.y_m;
    const double dist = std::hypot(dx, dy);
    if (!std::isfinite(dist) || !std::isfinite(pose.yaw_rad) || dist < config_.arrival_radius_m) return {};
    const double error = wrap_angle(std::atan2(dy, dx) - pose.yaw_rad);
    VelocityCommand cmd;
    cmd.omega_radps = std::clamp(config_.turn_gain * error, -config_.max_turn_radps, config_.max_turn_radps);
    if (std::abs(error) <= config_.turn_in_place_rad) {
        const double slow = config_.slow_radius_m > 0.0 ? std::min(1.0, dist / config_.slow_radius_m) : 1.0;
        cmd.v_mps = config_.max_speed_mps * std::max(0.0, std::cos(error)) * slow;
    }
    return cmd;
}

}  // namespace swarm::robots
