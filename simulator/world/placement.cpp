#include "simulator/world/placement.hpp"

namespace swarm::sim {

namespace {
bool far_enough(Vec2 p, std::span<const Vec2> others, double min_sq) {
    for (const Vec2& o : others)
        if (distance_sq(p, o) < min_sq) return false;
    return true;
}
}  // namespace

std::optional<Vec2> sample_separated(Rng& rng, const Rect& area, std::span<const Vec2> others, double min_separation_m,
                                     int attempts) {
    if (area.empty()) return std::nullopt;
    const double min_sq = min_separation_m * min_separation_m;
    for (int i = 0; i < attempts; ++i) {
        Vec2 p;
        p.x_m = rng.uniform(area.x_min_m, area.x_max_m);
        p.y_m = rng.uniform(area.y_min_m, area.y_max_m);
        if (far_enough(p, others, min_sq)) return p;
    }
    return std::nullopt;
}

std::optional<std::vector<Vec2>> place_separated(Rng& rng, const Rect& area, size_t count, double min_separation_m,
                                                 std::span<const Vec2> fixed, int attempts) {
    std::vector<Vec2> all(fixed.begin(), fixed.end());
    all.reserve(fixed.size() + count);
    for (size_t i = 0; i < count; ++i) {
        auto p = sample_separated(rng, area, all, min_separation_m, attempts);
        if (!p) return std::nullopt;
        all.push_back(*p);
    }
    return std::vector<Vec2>(all.begin() + static_cast<std::ptrdiff_t>(fixed.size()), all.end());
}

}  // namespace swarm::sim
