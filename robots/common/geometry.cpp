#include "robots/common/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarm::robots {

double distance(Point2 a, Point2 b) noexcept {
    return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
}

double wrap_angle(double angle_rad) noexcept {
    if (!std::isfinite(angle_rad)) return angle_rad;
    constexpr double kPi = std::numbers::pi;
    if (angle_rad > -kPi && angle_rad <= kPi) return angle_rad;
    double r = std::remainder(angle_rad, 2.0 * kPi);  // in [-pi, pi]
    if (r <= -kPi) r += 2.0 * kPi;
    return r;
}

bool Arena::contains(Point2 p, double margin_m) const noexcept {
    return p.x_m >= min_x_m + margin_m && p.x_m <= max_x_m - margin_m && p.y_m >= min_y_m + margin_m &&
           p.y_m <= max_y_m - margin_m;
}

Point2 Arena::clamp(Point2 p, double margin_m) const noexcept {
    auto clamp_axis = [margin_m](double v, double lo, double hi) {
        const double a = lo + margin_m;
        const double b = hi - margin_m;
        if (a > b) return 0.5 * (lo + hi);
        return std::clamp(v, a, b);
    };
    return {clamp_axis(p.x_m, min_x_m, max_x_m), clamp_axis(p.y_m, min_y_m, max_y_m)};
}

std::string_view to_string(Task t) noexcept {
    return t == Task::kLandmark ? "landmark" : "free_space";
}

std::string_view to_string(MotionMode m) noexcept {
    switch (m) {
        case MotionMode::kStop:
            return "stop";
        case MotionMode::kGoTo:
            return "goto";
        case MotionMode::kGrfAscent:
            return "grf_ascent";
        case MotionMode::kRandomWalk:
            return "random_walk";
    }
    return "unknown";
}

}  // namespace swarm::robots
