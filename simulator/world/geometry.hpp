#pragma once
/// Plane geometry of the world. The world frame has its origin at the arena's lower-left corner, x to the right,
/// y up, yaw counter-clockwise from +x. Doubles are fine here: the world is not on chain (DESIGN.md), and a run is
/// reproducible because every operation happens in a fixed order.

#include <cmath>
#include <numbers>

namespace swarm::sim {

/// A point or displacement in metres.
struct Vec2 {
    double x_m = 0.0;
    double y_m = 0.0;
    friend constexpr bool operator==(const Vec2&, const Vec2&) = default;
};

/// A robot's pose: position in metres, heading in radians in (-pi, pi].
struct Pose {
    double x_m = 0.0;
    double y_m = 0.0;
    double yaw_rad = 0.0;
    friend constexpr bool operator==(const Pose&, const Pose&) = default;
};

/// An axis-aligned rectangle [x_min, x_max] x [y_min, y_max] in metres.
struct Rect {
    double x_min_m = 0.0;
    double y_min_m = 0.0;
    double x_max_m = 0.0;
    double y_max_m = 0.0;

    constexpr double width_m() const noexcept { return x_max_m - x_min_m; }
    constexpr double height_m() const noexcept { return y_max_m - y_min_m; }
    /// True when `p` lies inside or on the border.
    constexpr bool contains(Vec2 p) const noexcept {
        return p.x_m >= x_min_m && p.x_m <= x_max_m && p.y_m >= y_min_m && p.y_m <= y_max_m;
    }
    /// The rectangle shrunk by `margin_m` on every side; may be empty (x_min > x_max) if the margin is too large.
    constexpr Rect shrunk(double margin_m) const noexcept {
        return {x_min_m + margin_m, y_min_m + margin_m, x_max_m - margin_m, y_max_m - margin_m};
    }
    constexpr bool empty() const noexcept { return x_min_m > x_max_m || y_min_m > y_max_m; }
    friend constexpr bool operator==(const Rect&, const Rect&) = default;
};

/// Squared Euclidean distance between two points.
constexpr double distance_sq(Vec2 a, Vec2 b) noexcept {
    const double dx = a.x_m - b.x_m;
    const double dy = a.y_m - b.y_m;
    return dx * dx + dy * dy;
}

/// `a` wrapped into (-pi, pi].
inline double wrap_angle(double a_rad) noexcept {
    constexpr double kPi = std::numbers::pi;
    if (a_rad > kPi || a_rad <= -kPi) {
        a_rad = std::remainder(a_rad, 2.0 * kPi);  // exact, in [-pi, pi]
        if (a_rad <= -kPi) a_rad += 2.0 * kPi;
    }
    return a_rad;
}

}  // namespace swarm::sim
