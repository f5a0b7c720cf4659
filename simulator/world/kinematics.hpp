#pragma once
/// Differential-drive kinematics of an e-puck-like robot: a disc with two wheels on one axle, driven by a linear and
/// an angular velocity command, with speed limits and wall collisions.

#include "simulator/world/geometry.hpp"

namespace swarm::sim {

/// The physical body shared by all robots of a run. Defaults are an e-puck-like robot (7 cm diameter, 5.3 cm axle)
/// whose speed range covers the 7-18 cm/s the authors' earlier experiments used (DESIGN.md).
struct BodyParams {
    double radius_m = 0.035;         ///< collision disc radius
    double wheel_base_m = 0.053;     ///< distance between the wheels
    double max_linear_mps = 0.20;    ///< |v| limit
    double max_angular_radps = 3.0;  ///< |omega| limit
    double max_wheel_mps = 0.20;     ///< |wheel speed| limit, applied after the two limits above
};

/// A velocity command or reading: linear speed along the heading and angular speed (counter-clockwise positive).
struct Velocity {
    double linear_mps = 0.0;
    double angular_radps = 0.0;
    friend constexpr bool operator==(const Velocity&, const Velocity&) = default;
};

/// The velocity the robot actually executes for `cmd`: |v| and |omega| clamped to their limits, then each wheel
/// speed v -/+ omega * wheel_base / 2 clamped to max_wheel_mps (which scales both back together, keeping the turn
/// direction). A non-finite component counts as 0. Pure.
Velocity clamp_command(Velocity cmd, const BodyParams& body) noexcept;

/// Integrates `pose` for `dt_s` at constant velocity `vel` along the exact circular arc (a straight line when
/// omega is 0). The result's yaw is wrapped to (-pi, pi]. Pure.
Pose integrate(const Pose& pose, Velocity vel, double dt_s) noexcept;

/// Result of keeping a robot inside the arena.
struct WallContact {
    Pose pose;              ///< the pose moved back inside the walls (unchanged when there was no contact)
    bool collided = false;  ///< true when the disc crossed a wall and was pushed back
};

/// Keeps a disc of radius `radius_m` inside `walls`: each coordinate is clamped to [min + r, max - r], so a robot
/// driving into a wall slides along it (the wall absorbs the normal component). The heading is unchanged. If the
/// arena is narrower than the disc, the disc is centred. Pure.
WallContact resolve_walls(const Pose& pose, const Rect& walls, double radius_m) noexcept;

}  // namespace swarm::sim
