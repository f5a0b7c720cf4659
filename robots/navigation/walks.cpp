#include "robots/navigation/walks.hpp"

#include <cmath>
#include <numbers>
#include <optional>

namespace swarm::robots {

double reflect_heading(Point2 from, double heading_rad, const Arena& arena, const WalkConfig& config) noexcept {
    double dx = std::cos(heading_rad);
    double dy = std::sin(heading_rad);
    const double gx = from.x_m + config.lookahead_m * dx;
    const double gy = from.y_m + config.lookahead_m * dy;
    const double m = config.wall_margin_m;
    bool changed = false;
    if ((gx < arena.min_x_m + m && dx < 0.0) || (gx > arena.max_x_m - m && dx > 0.0)) {
        dx = -dx;
        changed = true;
    }
    if ((gy < arena.min_y_m + m && dy < 0.0) || (gy > arena.max_y_m - m && dy > 0.0)) {
        dy = -dy;
        changed = true;
    }
    return changed ? std::atan2(dy, dx) : heading_rad;
}

Point2 goal_along(Point2 from, double heading_rad, const Arena& arena, const WalkConfig& config) noexcept {
    const Point2 g{from.x_m + config.lookahead_m * std::cos(heading_rad),
                   from.y_m + config.lookahead_m * std::sin(heading_rad)};
    return arena.clamp(g, config.wall_margin_m);
}

std::optional<double> GrfAscentWalk::probe(Point2 here, const NavigationGrf& grf, const Arena& arena, Rng& rng) const {
    if (config_.probe_directions == 0) return std::nullopt;
    const double step = 2.0 * std::numbers::pi / config_.probe_directions;
    const double offset = rng.uniform(0.0, step);
    double best = -1.0, worst = 2.0, best_heading = 0.0;
    for (uint32_t i = 0; i < config_.probe_directions; ++i) {
        const double h = offset + step * i;
        // Probes beyond the walls are pulled back inside: the arena outside is never reachable.
        const Point2 p = arena.clamp(
            {here.x_m + config_.probe_distance_m * std::cos(h), here.y_m + config_.probe_distance_m * std::sin(h)},
            config_.wall_margin_m);
        const double v = grf.variance(p, config_.probe_neighbours);
        if (v > best) {
            best = v;
            best_heading = h;
        }
        worst = std::min(worst, v);
    }
    if (best - worst <= 1e-6) return std::nullopt;
    return wrap_angle(best_heading);
}

Point2 GrfAscentWalk::next_goal(const Pose2& pose, const NavigationGrf& grf, const Arena& arena, Rng& rng) {
    const Point2 here = pose.position();
    if (ticks_since_plan_ == kNoPlan) heading_rad_ = pose.yaw_rad;
    if (hold_ticks_ > 0) {
        --hold_ticks_;
    } else if (ticks_since_plan_ == kNoPlan || ticks_since_plan_ + 1 >= config_.replan_ticks) {
        const GrfSample s = grf.sample(here);
        const double noise = rng.uniform(-config_.heading_noise_rad, config_.heading_noise_rad);
        if (s.variance >= config_.unexplored_variance) {
            heading_rad_ = wrap_angle(heading_rad_ + noise);
        } else if (std::hypot(s.grad_x, s.grad_y) >= config_.min_gradient) {
            heading_rad_ = wrap_angle(std::atan2(s.grad_y, s.grad_x) + noise);
        } else {
            heading_rad_ = wrap_angle(heading_rad_ + noise);
            if (const std::optional<double> probed = probe(here, grf, arena, rng)) heading_rad_ = *probed;
        }
        ticks_since_plan_ = 0;
    } else {
        ++ticks_since_plan_;
    }
    heading_rad_ = reflect_heading(here, heading_rad_, arena, config_);
    return goal_along(here, heading_rad_, arena, config_);
}

Point2 RandomWalk::next_goal(const Pose2& pose, const Arena& arena, Rng& rng) {
    const Point2 here = pose.position();
    if (run_left_ == kNoRun) {
        heading_rad_ = pose.yaw_rad;
        run_left_ = 0;
    }
    if (run_left_ == 0) {
        heading_rad_ = wrap_angle(heading_rad_ + rng.uniform(-config_.max_turn_rad, config_.max_turn_rad));
        const uint32_t lo = config_.min_run_ticks;
        const uint32_t hi = config_.max_run_ticks > lo ? config_.max_run_ticks : lo;
        run_left_ = lo + static_cast<uint32_t>(rng.below(uint64_t{hi} - lo + 1));
    } else {
        --run_left_;
    }
    heading_rad_ = reflect_heading(here, heading_rad_, arena, config_);
    return goal_along(here, heading_rad_, arena, config_);
}

}  // namespace swarm::robots
