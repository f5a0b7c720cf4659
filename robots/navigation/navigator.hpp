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

  private:
    NavigatorConfig config_;
    Rng rng_;
    GrfAscentWalk ascent_;
    RandomWalk random_;
    GoalController controller_;
    MotionMode last_mode_ = MotionMode::kStop;
};

}  // namespace swarm::robots
