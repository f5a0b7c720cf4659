#pragma once
/// Plain 2-D types shared by the robot libraries: points and poses in the arena's world frame (metres,
/// radians, x east, y north, yaw counter-clockwise from +x), the arena rectangle, the two tasks of the
/// paper's task tree, and the motion commands passed from the FSM to navigation.

#include <cstdint>
#include <string_view>

namespace swarm::robots {

/// A point in the world frame, metres.
struct Point2 {
    double x_m = 0.0;
    double y_m = 0.0;
};

/// A robot pose in the world frame: position in metres, heading in radians in (-pi, pi].
struct Pose2 {
    double x_m = 0.0;
    double y_m = 0.0;
    double yaw_rad = 0.0;

    /// The position part.
    [[nodiscard]] Point2 position() const noexcept { return {x_m, y_m}; }
};

/// Squared Euclidean distance between a and b, m^2.
inline double distance_sq(Point2 a, Point2 b) noexcept {
    const double dx = a.x_m - b.x_m;
    const double dy = a.y_m - b.y_m;
    return dx * dx + dy * dy;
}

/// Euclidean distance between a and b, metres.
double distance(Point2 a, Point2 b) noexcept;

/// `angle_rad` wrapped into (-pi, pi]. Non-finite input is returned unchanged.
double wrap_angle(double angle_rad) noexcept;

/// An axis-aligned rectangular arena, world frame. Valid when min < max on both axes.
struct Arena {
    double min_x_m = 0.0;
    double min_y_m = 0.0;
    double max_x_m = 2.0;
    double max_y_m = 2.0;

    /// True if p lies inside the rectangle shrunk by `margin_m` on every side (boundary included).
    [[nodiscard]] bool contains(Point2 p, double margin_m = 0.0) const noexcept;

    /// p moved to the nearest point of the rectangle shrunk by `margin_m` (the centre line when the margin
    /// exceeds half the size).
    [[nodiscard]] Point2 clamp(Point2 p, double margin_m = 0.0) const noexcept;
};

/// The leaf tasks of the paper's task tree (section IV-A, Fig. 2), numbered as the report field r.t.
enum class Task : uint8_t {
    kLandmark = 1,   ///< landmark localization
    kFreeSpace = 2,  ///< free space exploration
};

/// The other task.
constexpr Task other(Task t) noexcept {
    return t == Task::kLandmark ? Task::kFreeSpace : Task::kLandmark;
}

/// Index 0 for kLandmark, 1 for kFreeSpace (for per-task arrays).
constexpr int task_index(Task t) noexcept {
    return t == Task::kLandmark ? 0 : 1;
}

/// "landmark" or "free_space".
std::string_view to_string(Task t) noexcept;

/// How the robot should move this tick, decided by the FSM and carried out by navigation.
enum class MotionMode : uint8_t {
    kStop,        ///< stand still
    kGoTo,        ///< drive to `MotionCommand::goal`
    kGrfAscent,   ///< stochastic gradient-ascent walk on the navigation GRF's variance (paper V-A)
    kRandomWalk,  ///< the random-walk baseline
};

/// "stop", "goto", "grf_ascent" or "random_walk".
std::string_view to_string(MotionMode m) noexcept;

/// The FSM's motion decision for one tick.
struct MotionCommand {
    MotionMode mode = MotionMode::kStop;
    Point2 goal;  ///< the target when mode == kGoTo, ignored otherwise
};

/// A unicycle velocity command: forward speed and yaw rate.
struct VelocityCommand {
    double v_mps = 0.0;
    double omega_radps = 0.0;
};

}  // namespace swarm::robots
