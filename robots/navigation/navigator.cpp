#include "robots/navigation/navigator.hpp"

#include <numbers>

namespace swarm::robots {

Navigator::Navigator(const NavigatorConfig& config, uint64_t seed)
    : config_(config), rng_(seed), ascent_(config.walk), random_(config.walk), controller_(config.controller) {}

NavigationStep Navigator::step(const MotionCommand& motion, const Pose2& pose, const NavigationGrf& grf) {
    MotionMode mode = motion.mode;
    if (mode == MotionMode::kGrfAscent && config_.random_walk_only) mode = MotionMode::kRandomWalk;
    // A walk resumes from the robot's current heading after any other behaviour.
    if (mode != last_mode_) {
        ascent_.reset();
        random_.reset();
    }
    if (mode != last_mode_ || mode != MotionMode::kGrfAscent) {
        anchor_ = pose.position();
        window_ticks_ = 0;
    }
    last_mode_ = mode;

    NavigationStep out;
    switch (mode) {
        case MotionMode::kStop:
            out.goal = pose.position();
            return out;
        case MotionMode::kGoTo:
            out.goal = config_.arena.clamp(motion.goal, config_.goto_margin_m);
            break;
        case MotionMode::kGrfAscent:
            if (config_.stall_window_ticks > 0 && ++window_ticks_ >= config_.stall_window_ticks) {
                if (distance(pose.position(), anchor_) < config_.stall_distance_m) {
                    ascent_.hold(rng_.uniform(-std::numbers::pi, std::numbers::pi), config_.escape_ticks);
                    ++escapes_;
                }
                anchor_ = pose.position();
                window_ticks_ = 0;
            }
            out.goal = ascent_.next_goal(pose, grf, config_.arena, rng_);
            break;
        case MotionMode::kRandomWalk:
            out.goal = random_.next_goal(pose, config_.arena, rng_);
            break;
    }
    out.command = controller_.steer(pose, out.goal);
    return out;
}

}  // namespace swarm::robots
