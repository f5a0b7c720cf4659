#include "simulator/world/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::sim {

namespace {
double finite_or_zero(double x) noexcept {
    return std::isfinite(x) ? x : 0.0;
}

double clamp_abs(double x, double limit) noexcept {
    return std::clamp(x, -limit, limit);
}

// Below this |omega * dt| the arc formula loses precision to cancellation; the straight-line (first-order) step is
// then exact to well under a nanometre at robot speeds.
constexpr double kStraightTurnRad = 1e-9;
}  // namespace

Velocity clamp_command(Velocity cmd, const BodyParams& body) noexcept {
    double v = clamp_abs(finite_or_zero(cmd.linear_mps), body.max_linear_mps);
    double w = clamp_abs(finite_or_zero(cmd.angular_radps), body.max_angular_radps);
    const double half_turn = 0.5 * w * body.wheel_base_m;
    const double fastest_wheel = std::fabs(v) + std::fabs(half_turn);
    if (fastest_wheel > body.max_wheel_mps && fastest_wheel > 0.0) {
        const double scale = body.max_wheel_mps / fastest_wheel;
        v *= scale;
        w *= scale;
    }
    return {v, w};
}

Pose integrate(const Pose& pose, Velocity vel, double dt_s) noexcept {
    const double turn = vel.angular_radps * dt_s;
    Pose out = pose;
    if (std::fabs(turn) < kStraightTurnRad) {
        const double mid = pose.yaw_rad + 0.5 * turn;
        out.x_m += vel.linear_mps * dt_s * std::cos(mid);
        out.y_m += vel.linear_mps * dt_s * std::sin(mid);
    } else {
        const double radius = vel.linear_mps / vel.angular_radps;
        const double yaw1 = pose.yaw_rad + turn;
        out.x_m += radius * (std::sin(yaw1) - std::sin(pose.yaw_rad));
        out.y_m -= radius * (std::cos(yaw1) - std::cos(pose.yaw_rad));
    }
    out.yaw_rad = wrap_angle(pose.yaw_rad + turn);
    return out;
}

WallContact resolve_walls(const Pose& pose, const Rect& walls, double radius_m) noexcept {
    WallContact c{pose, false};
    auto keep_inside = [&](double& coord, double lo, double hi) {
        lo += radius_m;
        hi -= radius_m;
        if (lo > hi) {
            const double mid = 0.5 * (lo + hi);
            c.collided = c.collided || coord != mid;
            coord = mid;
            return;
        }
        if (coord < lo) {
            coord = lo;
            c.collided = true;
        } else if (coord > hi) {
            coord = hi;
            c.collided = true;
        }
    };
    keep_inside(c.pose.x_m, walls.x_min_m, walls.x_max_m);
    keep_inside(c.pose.y_m, walls.y_min_m, walls.y_max_m);
    return c;
}

}  // namespace swarm::sim
