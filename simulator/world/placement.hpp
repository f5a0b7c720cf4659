#pragma once
/// Seeded random placement of robots and landmarks by rejection sampling.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "simulator/world/geometry.hpp"
#include "simulator/world/rng.hpp"

namespace swarm::sim {

/// How many candidates a placement tries before it gives up on one point.
inline constexpr int kPlacementAttempts = 10000;

/// A point uniform in `area` (x drawn before y) at least `min_separation_m` from every point of `others`, trying up
/// to `attempts` candidates. Returns nullopt when `area` is empty or no candidate fits.
std::optional<Vec2> sample_separated(Rng& rng, const Rect& area, std::span<const Vec2> others, double min_separation_m,
                                     int attempts = kPlacementAttempts);

/// `count` points placed one after another with sample_separated (each one separated from the previous ones and
/// from `fixed`). Returns nullopt when some point cannot be placed.
std::optional<std::vector<Vec2>> place_separated(Rng& rng, const Rect& area, size_t count, double min_separation_m,
                                                 std::span<const Vec2> fixed = {}, int attempts = kPlacementAttempts);

}  // namespace swarm::sim
