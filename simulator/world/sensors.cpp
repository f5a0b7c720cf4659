#include "simulator/world/sensors.hpp"

#include <cmath>

namespace swarm::sim {

Velocity read_odometry(Velocity executed, const NoiseParams& noise, Rng& rng) noexcept {
    Velocity r = executed;
    r.linear_mps += rng.noise(noise.odometry_linear_mps);
    r.angular_radps += rng.noise(noise.odometry_angular_radps);
    return r;
}

Pose read_position(const Pose& truth, const NoiseParams& noise, Rng& rng) noexcept {
    Pose r = truth;
    r.x_m += rng.noise(noise.position_m);
    r.y_m += rng.noise(noise.position_m);
    r.yaw_rad = wrap_angle(r.yaw_rad + rng.noise(noise.heading_rad));
    return r;
}

bool read_landmarks(const Pose& truth, std::span<const Landmark> landmarks, const SensingRanges& ranges,
                    const NoiseParams& noise, Rng& rng, std::vector<LandmarkReading>& out) {
    out.clear();
    const double visible_sq = ranges.visible_m * ranges.visible_m;
    const double scrutable_sq = ranges.scrutable_m * ranges.scrutable_m;
    const Vec2 here{truth.x_m, truth.y_m};
    bool any_scrutable = false;
    bool have_trig = false;
    double c = 0.0;
    double s = 0.0;
    for (const Landmark& lm : landmarks) {
        const double d_sq = distance_sq(here, lm.position);
        if (d_sq > visible_sq) continue;
        if (!have_trig) {  // most robots see nothing most of the time: pay for the trig only when needed
            c = std::cos(truth.yaw_rad);
            s = std::sin(truth.yaw_rad);
            have_trig = true;
        }
        const double wx = lm.position.x_m - truth.x_m;
        const double wy = lm.position.y_m - truth.y_m;
        LandmarkReading r;
        r.landmark_id = lm.id;
        r.scrutable = d_sq <= scrutable_sq;
        // World -> body frame: rotate by -yaw.
        r.dx_m = c * wx + s * wy;
        r.dy_m = -s * wx + c * wy;
        const double amplitude = r.scrutable ? noise.landmark_scrutable_m : noise.landmark_visible_m;
        r.dx_m += rng.noise(amplitude);
        r.dy_m += rng.noise(amplitude);
        any_scrutable = any_scrutable || r.scrutable;
        out.push_back(r);
    }
    return any_scrutable;
}

}  // namespace swarm::sim
