#pragma once
/// The virtual sensors of paper section V-A/V-B: odometry u_t, a position sensor o_t^p and a landmark sensor o_t^l,
/// each disturbed by uniform white noise whose amplitude depends on the robot type.
///
/// Noise of amplitude a is uniform on [-a, a) per component: mean 0, bounds +-a, variance a^2 / 3. An amplitude of 0
/// gives an exact reading and draws nothing from the generator.

#include <cstdint>
#include <span>
#include <vector>

#include "simulator/world/geometry.hpp"
#include "simulator/world/kinematics.hpp"
#include "simulator/world/rng.hpp"

namespace swarm::sim {

/// Noise amplitudes of one robot type (uniform white noise, paper V-B).
struct NoiseParams {
    double position_m = 0.0;              ///< on each coordinate of the position reading
    double heading_rad = 0.0;             ///< on the heading of the position reading
    double odometry_linear_mps = 0.0;     ///< on the odometry's linear velocity
    double odometry_angular_radps = 0.0;  ///< on the odometry's angular velocity
    double landmark_visible_m = 0.0;      ///< on each of dx, dy of a landmark in the visible range
    double landmark_scrutable_m = 0.0;    ///< on each of dx, dy of a landmark in its scrutable range
    friend constexpr bool operator==(const NoiseParams&, const NoiseParams&) = default;
};

/// Landmark sensing ranges (paper V-B, Fig. 5), measured from the robot's centre to the landmark. A landmark is
/// visible at distance <= visible_m and scrutable at distance <= scrutable_m (scrutable_m <= visible_m).
struct SensingRanges {
    double visible_m = 0.0;
    double scrutable_m = 0.0;
};

/// A landmark of the world. `id` is unique over the whole run (a relocated landmark gets a new id); `index` is the
/// landmark's slot k in [0, count), which relocation keeps.
struct Landmark {
    uint32_t id = 0;
    uint32_t index = 0;
    Vec2 position;
    uint64_t placed_tick = 0;
    bool confirmed = false;
    uint64_t relocate_at_tick = 0;  ///< meaningful only when confirmed and relocation is on
};

/// One landmark seen by the landmark sensor: its position relative to the robot in the robot's body frame (x ahead,
/// y to the left), noisy.
struct LandmarkReading {
    uint32_t landmark_id = 0;
    double dx_m = 0.0;
    double dy_m = 0.0;
    bool scrutable = false;  ///< the robot is within this landmark's scrutable range
};

/// Everything a robot senses at one tick.
struct SensorReading {
    uint64_t tick = 0;
    Velocity odometry;                       ///< noisy u_t: the velocity executed over the previous tick
    Pose position;                           ///< noisy position reading (x, y and heading)
    bool in_scrutable = false;               ///< within the scrutable range of at least one landmark
    bool collided = false;                   ///< the last step pushed the robot back from a wall (a bumper)
    std::vector<LandmarkReading> landmarks;  ///< visible landmarks, in landmark index order
};

/// Odometry reading: `executed` plus noise on each component (linear first, then angular).
Velocity read_odometry(Velocity executed, const NoiseParams& noise, Rng& rng) noexcept;

/// Position reading: `truth` plus noise on x, y (position_m) and heading (heading_rad, result wrapped).
Pose read_position(const Pose& truth, const NoiseParams& noise, Rng& rng) noexcept;

/// Landmark readings of a robot at `truth`: one entry per landmark within `ranges.visible_m`, in the order of
/// `landmarks`, with noise landmark_scrutable_m inside the scrutable range and landmark_visible_m outside it (dx
/// drawn before dy). Clears and fills `out`; returns true when some landmark is within its scrutable range.
bool read_landmarks(const Pose& truth, std::span<const Landmark> landmarks, const SensingRanges& ranges,
                    const NoiseParams& noise, Rng& rng, std::vector<LandmarkReading>& out);

}  // namespace swarm::sim
