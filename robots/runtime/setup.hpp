#pragma once
/// The robot's configuration from the simulator's normalized scenario (scenarios/README.md): its type, sensor
/// noise and ranges (which the EKF models exactly), the arena, the controller options (navigation GRF or random
/// walk, epsilon, cruise speeds, W-MSR range and discard count) and whether the chain is used at all.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "robots/controller/robot_core.hpp"
#include "robots/controller/robot_profile.hpp"
#include "vm/base/result.hpp"

namespace swarm::robots {

/// Options of the controller that the scenario does not carry (command-line flags).
struct ControllerOverrides {
    std::optional<uint32_t> max_resubmits;         ///< FsmConfig::max_resubmits
    std::optional<uint32_t> report_timeout_ticks;  ///< FsmConfig::report_timeout_ticks
    std::optional<uint32_t> scout_ticks;           ///< FsmConfig::scout_ticks
    std::optional<uint32_t> free_space_walk_ticks; ///< FsmConfig::free_space_walk_ticks
    std::optional<uint32_t> task_timeout_ticks;    ///< FsmConfig::task_timeout_ticks
    bool sensor_id_association = false;            ///< trust the simulator's landmark ids (default: gating)
};

/// Everything the runner needs to know about this robot.
struct RobotSetup {
    RobotKind kind = RobotKind::kLowDrift;
    SensorNoise noise;
    RobotCoreConfig core;
    uint32_t tick_rate_hz = 10;
    bool chain_enabled = true;
    std::string contract = "H";
    double communication_range_m = 0.3;
    uint32_t wmsr_discard = 5;
    std::string scenario_name;
};

/// Builds the setup for robot `id` of `kind` from the normalized scenario JSON. The cruise speed is drawn from
/// [speed_min_mps, speed_max_mps] with `seed`. Fails with a message naming the field when the JSON lacks a
/// field or has a wrong type.
Result<RobotSetup> setup_from_scenario(std::string_view scenario_json, RobotKind kind, uint64_t seed,
                                       const ControllerOverrides& overrides = {});

/// The kind of robot `id` by the scenario's robot counts (ids: low-drift first, then high-drift, then
/// malicious), applying the documented defaults (10, 5, 0) to absent fields. Fails when the id is out of range
/// or the JSON is malformed.
Result<RobotKind> kind_from_scenario(std::string_view scenario_json, uint32_t id);

}  // namespace swarm::robots
