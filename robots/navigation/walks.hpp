#pragma once
/// The two exploration walks of paper V-A and V-C: the stochastic gradient-ascent walk on the navigation
/// GRF's variance, and the random walk it is compared with. Both keep a desired heading, revise it now and
/// then, and turn it into a goal a short look-ahead away, reflected off the arena walls.

#include <cstdint>
#include <optional>

#include "robots/common/geometry.hpp"
#include "robots/common/rng.hpp"
#include "robots/navigation/navigation_grf.hpp"

namespace swarm::robots {

/// Walk parameters.
struct WalkConfig {
    double lookahead_m = 0.15;   ///< distance of the goal ahead of the robot
    double wall_margin_m = 0.1;  ///< goals stay this far inside the walls
    /// Gradient ascent: the heading is revised every replan_ticks ticks to the gradient's direction plus a
    /// uniform perturbation in [-heading_noise_rad, heading_noise_rad).
    uint32_t replan_ticks = 10;
    double heading_noise_rad = 0.6;
    /// Where the gradient's norm is below min_gradient (inside a densely reported region, or far from every
    /// report) the local slope says nothing; the walk then probes the variance probe_distance_m away in
    /// probe_directions evenly spaced headings (rotated by a random offset) and takes the highest, and keeps
    /// its perturbed heading if all probes are within 1e-6 of each other.
    double min_gradient = 0.02;
    /// Where the variance is at least this, the robot is already in unexplored space: it wanders there with
    /// its perturbed heading instead of climbing the last bit of slope into a wall.
    double unexplored_variance = 0.9;
    uint32_t probe_directions = 6;
    double probe_distance_m = 1.0;
    uint32_t probe_neighbours = 16;  ///< probes use this coarser local GP (NavigationGrf::variance)
    /// Random walk: straight runs of a uniform number of ticks in [min_run_ticks, max_run_ticks], then a turn
    /// by a uniform angle in [-max_turn_rad, max_turn_rad).
    uint32_t min_run_ticks = 20;
    uint32_t max_run_ticks = 80;
    double max_turn_rad = 3.14159265358979;
};

/// `heading_rad` turned away from any wall that the goal `from + lookahead * dir` would cross (each axis
/// reflected separately), for use by both walks.
double reflect_heading(Point2 from, double heading_rad, const Arena& arena, const WalkConfig& config) noexcept;

/// The goal `lookahead_m` ahead of `from` along `heading_rad`, clamped inside the arena's margin.
Point2 goal_along(Point2 from, double heading_rad, const Arena& arena, const WalkConfig& config) noexcept;

/// Stochastic gradient ascent on the GRF variance (go where uncertainty is high). Not thread-safe.
class GrfAscentWalk {
  public:
    explicit GrfAscentWalk(const WalkConfig& config = {}) noexcept : config_(config) {}

    /// The goal for this tick, given the robot's pose estimate. Draws from `rng` only on replanning ticks.
    Point2 next_goal(const Pose2& pose, const NavigationGrf& grf, const Arena& arena, Rng& rng);

    /// Forgets the heading: the next call replans.
    void reset() noexcept {
        ticks_since_plan_ = kNoPlan;
        hold_ticks_ = 0;
    }

    /// Takes `heading_rad` and keeps it (reflected off the walls) for `ticks` calls without replanning: the
    /// way out when the walk made no progress.
    void hold(double heading_rad, uint32_t ticks) noexcept {
        heading_rad_ = heading_rad;
        hold_ticks_ = ticks;
        ticks_since_plan_ = 0;
    }

    [[nodiscard]] double heading_rad() const noexcept { return heading_rad_; }

  private:
    /// The probed heading of highest variance, or nullopt when the probes see a flat field.
    std::optional<double> probe(Point2 here, const NavigationGrf& grf, const Arena& arena, Rng& rng) const;

    static constexpr uint32_t kNoPlan = UINT32_MAX;
    WalkConfig config_;
    double heading_rad_ = 0.0;
    uint32_t ticks_since_plan_ = kNoPlan;
    uint32_t hold_ticks_ = 0;
};

/// The random-walk baseline. Not thread-safe.
class RandomWalk {
  public:
    explicit RandomWalk(const WalkConfig& config = {}) noexcept : config_(config) {}

    /// The goal for this tick, given the robot's pose estimate.
    Point2 next_goal(const Pose2& pose, const Arena& arena, Rng& rng);

    /// Forgets the heading: the next call starts a new run from the robot's yaw.
    void reset() noexcept { run_left_ = kNoRun; }

    [[nodiscard]] double heading_rad() const noexcept { return heading_rad_; }

  private:
    static constexpr uint32_t kNoRun = UINT32_MAX;
    WalkConfig config_;
    double heading_rad_ = 0.0;
    uint32_t run_left_ = kNoRun;
};

}  // namespace swarm::robots
