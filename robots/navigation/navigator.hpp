#pragma once
/// Carries out the FSM's motion command: a goal to drive to, the GRF gradient-ascent walk or the random
/// walk, all turned into a velocity command by the goal controller, with goals kept inside the arena.

#include <cstdint>

#include "robots/common/geometry.hpp"
#include "robots/common/rng.hpp"
#include "robots/navigation/goal_controller.hpp"
#include "robots/navigation/navigation_grf.hpp"
#include "robots/navigation/walks.hpp"

namespace swarm::robots {

/// Navigator parameters.
struct NavigatorConfig {
    Arena arena;
    WalkConfig walk;
    GoalControllerConfig controller;
    /// kGoTo goals are clamped this far inside the walls (smaller than the walk's margin, so a landmark
    /// near a wall can still be approached).
    double goto_margin_m = 0.03;
    /// kGrfAscent falls back to the random walk (the paper's baseline of V-C) when true.
    bool random_walk_only = false;
    /// Progress check of the gradient-ascent walk: every stall_window_ticks ticks in that mode, if the pose
    /// estimate moved less than stall_distance_m (a variance peak it circles, a wall it pushes against), the
    /// walk re-plans: it takes a uniformly random heading and holds it for escape_ticks ticks. 0 disables.
    uint32_t stall_window_ticks = 40;
    double stall_distance_m = 0.08;
    uint32_t escape_ticks = 30;
};

/// What the navigator did this tick.
struct NavigationStep {
    VelocityCommand command;
    Point2 goal;  ///< the goal it steered to (the robot's position when stopping)
};

/// The navigator. Owns its walks' state and its own random stream. Not thread-safe.
class Navigator {
  public:
    Navigator(const NavigatorConfig& config, uint64_t seed);

    /// The velocity command for `motion` from the pose estimate `pose`; `grf` is read for kGrfAscent.
    NavigationStep step(const MotionCommand& motion, const Pose2& pose, const NavigationGrf& grf);

    [[nodiscard]] const NavigatorConfig& config() const noexcept { return config_; }

    /// Times the progress check made the ascent walk re-plan.
    [[nodiscard]] uint64_t escapes() const noexcept { return escapes_; }

  private:
    NavigatorConfig config_;
    Rng rng_;
    GrfAscentWalk ascent_;
    RandomWalk random_;
    GoalController controller_;
    MotionMode last_mode_ = MotionMode::kStop;
    Point2 anchor_;              ///< the position at the start of the current progress window
    uint32_t window_ticks_ = 0;  ///< ticks of the current progress window
    uint64_t escapes_ = 0;
};

}  // namespace swarm::robots
