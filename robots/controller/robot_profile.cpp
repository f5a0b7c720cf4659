#include "robots/controller/robot_profile.hpp"

namespace swarm::robots {

std::string_view to_string(RobotKind k) noexcept {
    switch (k) {
        case RobotKind::kLowDrift:
            return "low_drift";
        case RobotKind::kHighDrift:
            return "high_drift";
        case RobotKind::kMalicious:
            return "malicious";
    }
    return "unknown";
}

std::optional<RobotKind> robot_kind_from_string(std::string_view name) noexcept {
    if (name == "low_drift") return RobotKind::kLowDrift;
    if (name == "high_drift") return RobotKind::kHighDrift;
    if (name == "malicious") return RobotKind::kMalicious;
    return std::nullopt;
}

std::optional<RobotKind> robot_kind_from_wire(uint8_t robot_type) noexcept {
    if (robot_type > static_cast<uint8_t>(RobotKind::kMalicious)) return std::nullopt;
    return static_cast<RobotKind>(robot_type);
}

EkfConfig ekf_config_for(const SensorNoise& noise, const SensorRanges& ranges) noexcept {
    EkfConfig c;
    c.odom_v_amplitude_mps = noise.odometry_linear_mps;
    c.odom_omega_amplitude_radps = noise.odometry_angular_radps;
    c.position_amplitude_m = noise.position_m;
    c.heading_amplitude_rad = noise.heading_rad;
    c.landmark_noise = {noise.landmark_visible_m, noise.landmark_scrutable_m, ranges.scrutable_range_m};
    c.frame = ObservationFrame::kRobot;
    c.visible_range_m = ranges.visible_range_m;
    // About two seconds at 10 ticks/s without seeing a landmark that should be in view: it moved (paper V-B,
    // confirmed landmarks are relocated) or it was spurious.
    c.miss_limit = 20;
    return c;
}

}  // namespace swarm::robots
