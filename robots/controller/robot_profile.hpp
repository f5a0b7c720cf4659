#pragma once
/// Robot types of the scenario (paper V-B): low-drift, high-drift, and malicious (a low-drift robot that
/// always misreports), their sensor noise, and the EKF configuration that models it.

#include <cstdint>
#include <optional>
#include <string_view>

#include "robots/slam/ekf_slam.hpp"

namespace swarm::robots {

/// The robot types of the experiments, numbered as the simulator's Welcome.robot_type.
enum class RobotKind : uint8_t {
    kLowDrift = 0,
    kHighDrift = 1,
    kMalicious = 2,
};

/// "low_drift", "high_drift" or "malicious".
std::string_view to_string(RobotKind k) noexcept;

/// Parses the names of to_string(RobotKind); nullopt for anything else.
std::optional<RobotKind> robot_kind_from_string(std::string_view name) noexcept;

/// The kind for the simulator's Welcome.robot_type byte (0, 1, 2); nullopt for any other value.
std::optional<RobotKind> robot_kind_from_wire(uint8_t robot_type) noexcept;

/// Uniform-noise amplitudes of one robot's sensors: each is the a of U[-a, a]. The fields are those of the
/// scenario's robots.noise_low_drift / noise_high_drift / noise_malicious; the defaults are its high-drift
/// defaults (the scenario states each kind's values, low-drift ones derived by the paper's ratios).
struct SensorNoise {
    double position_m = 0.10;              ///< position sensor, per axis
    double heading_rad = 0.20;             ///< position sensor's heading
    double odometry_linear_mps = 0.03;     ///< measured forward speed
    double odometry_angular_radps = 0.30;  ///< measured yaw rate
    double landmark_visible_m = 0.10;      ///< landmark sensor, per axis, outside the scrutable range
    double landmark_scrutable_m = 0.10;    ///< landmark sensor, per axis, inside the scrutable range
};

/// Landmark sensor ranges (scenario landmarks.visible_range_m and scrutable_range_m).
struct SensorRanges {
    double visible_range_m = 0.4;
    double scrutable_range_m = 0.15;
};

/// The EKF configuration that models `noise` exactly (variance a^2/3 per amplitude), in the simulator's robot
/// frame, with landmark pruning tied to the visible range. Association stays Mahalanobis gating; set
/// AssociationMode::kSensorId to trust the simulator's landmark ids instead.
EkfConfig ekf_config_for(const SensorNoise& noise, const SensorRanges& ranges) noexcept;

}  // namespace swarm::robots
