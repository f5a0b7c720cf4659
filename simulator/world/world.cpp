#include "simulator/world/world.hpp"

#include <cmath>

#include "simulator/world/placement.hpp"

namespace swarm::sim {

std::string_view to_string(RobotType type) noexcept {
    switch (type) {
        case RobotType::kLowDrift:
            return "low_drift";
        case RobotType::kHighDrift:
            return "high_drift";
        case RobotType::kMalicious:
            return "malicious";
    }
    return "unknown";
}

std::string_view to_string(WorldEventKind kind) noexcept {
    switch (kind) {
        case WorldEventKind::kLandmarkPlaced:
            return "landmark_placed";
        case WorldEventKind::kLandmarkConfirmed:
            return "landmark_confirmed";
        case WorldEventKind::kLandmarkRemoved:
            return "landmark_removed";
    }
    return "unknown";
}

std::string_view to_string(WorldError e) noexcept {
    switch (e) {
        case WorldError::kInvalidConfig:
            return "invalid world configuration";
        case WorldError::kUnknownLandmark:
            return "no current landmark has this id";
        case WorldError::kAlreadyConfirmed:
            return "landmark already confirmed";
    }
    return "unknown world error";
}

namespace {
bool finite(double x) {
    return std::isfinite(x);
}
bool valid_noise(const NoiseParams& n) {
    for (double a : {n.position_m, n.heading_rad, n.odometry_linear_mps, n.odometry_angular_radps, n.landmark_visible_m,
                     n.landmark_scrutable_m})
        if (!finite(a) || a < 0.0) return false;
    return true;
}
}  // namespace

Result<World, WorldError> World::create(WorldConfig config) {
    const auto& w = config.walls;
    if (!(config.dt_s > 0.0) || !finite(config.dt_s) || w.empty() || !finite(w.x_min_m) || !finite(w.x_max_m) ||
        !finite(w.y_min_m) || !finite(w.y_max_m))
        return fail(WorldError::kInvalidConfig);
    if (!(config.ranges.visible_m >= 0.0) || !(config.ranges.scrutable_m >= 0.0) ||
        config.ranges.scrutable_m > config.ranges.visible_m)
        return fail(WorldError::kInvalidConfig);
    if (config.robots.size() > UINT32_MAX || config.landmarks.size() > UINT32_MAX / 2)
        return fail(WorldError::kInvalidConfig);
    for (const auto& r : config.robots)
        if (!w.contains({r.start.x_m, r.start.y_m}) || !finite(r.start.yaw_rad) || !valid_noise(r.noise))
            return fail(WorldError::kInvalidConfig);
    for (const auto& p : config.landmarks)
        if (!w.contains(p)) return fail(WorldError::kInvalidConfig);
    if (config.relocate_on_confirm && config.relocation_area.empty()) return fail(WorldError::kInvalidConfig);
    return World(std::move(config));
}

World::World(WorldConfig config)
    : config_(std::move(config)), relocation_rng_(derive_seed(config_.seed, RngStream::kRelocation)) {
    robots_.reserve(config_.robots.size());
    sensor_rngs_.reserve(config_.robots.size());
    for (size_t i = 0; i < config_.robots.size(); ++i) {
        const RobotSpec& spec = config_.robots[i];
        RobotState r;
        r.id = static_cast<uint32_t>(i);
        r.type = spec.type;
        r.noise = spec.noise;
        r.pose = spec.start;
        r.pose.yaw_rad = wrap_angle(r.pose.yaw_rad);
        robots_.push_back(r);
        sensor_rngs_.emplace_back(derive_seed(config_.seed, RngStream::kSensor, i));
    }
    landmarks_.reserve(config_.landmarks.size());
    for (const Vec2& p : config_.landmarks) {
        Landmark lm;
        lm.id = next_landmark_id_++;
        lm.index = lm.id;
        lm.position = p;
        landmarks_.push_back(lm);
        events_.push_back({0, WorldEventKind::kLandmarkPlaced, lm.id, lm.index, p});
    }
}

void World::sense(uint32_t id, SensorReading& out) {
    const RobotState& r = robots_[id];
    Rng& rng = sensor_rngs_[id];
    out.tick = tick_;
    out.odometry = read_odometry(r.executed, r.noise, rng);
    out.position = read_position(r.pose, r.noise, rng);
    out.in_scrutable = read_landmarks(r.pose, landmarks_, config_.ranges, r.noise, rng, out.landmarks);
    out.collided = r.collided;
}

void World::sense_all(std::vector<SensorReading>& out) {
    out.resize(robots_.size());
    for (size_t i = 0; i < robots_.size(); ++i) sense(static_cast<uint32_t>(i), out[i]);
}

void World::step(std::span<const Velocity> commands) {
    for (size_t i = 0; i < robots_.size(); ++i) {
        RobotState& r = robots_[i];
        const Velocity cmd = i < commands.size() ? commands[i] : Velocity{};
        r.executed = clamp_command(cmd, config_.body);
        const WallContact c =
            resolve_walls(integrate(r.pose, r.executed, config_.dt_s), config_.walls, config_.body.radius_m);
        r.pose = c.pose;
        r.collided = c.collided;
    }
    ++tick_;
    relocate_due();
}

Result<void, WorldError> World::confirm_landmark(uint32_t landmark_id) {
    for (Landmark& lm : landmarks_) {
        if (lm.id != landmark_id) continue;
        if (lm.confirmed) return fail(WorldError::kAlreadyConfirmed);
        lm.confirmed = true;
        events_.push_back({tick_, WorldEventKind::kLandmarkConfirmed, lm.id, lm.index, lm.position});
        if (config_.relocate_on_confirm) {
            lm.relocate_at_tick = tick_ + config_.relocation_delay_ticks;
            if (config_.relocation_delay_ticks == 0) relocate(lm);
        }
        return {};
    }
    return fail(WorldError::kUnknownLandmark);
}

void World::relocate(Landmark& lm) {
    events_.push_back({tick_, WorldEventKind::kLandmarkRemoved, lm.id, lm.index, lm.position});
    scratch_.clear();
    for (const Landmark& other : landmarks_)
        if (&other != &lm) scratch_.push_back(other.position);
    // The candidate loop is bounded; if the area is too crowded the last candidate is used, so a run never stalls on
    // a relocation (the separation is a preference, not a law of the world).
    const double min_sq = config_.landmark_min_separation_m * config_.landmark_min_separation_m;
    const Rect& area = config_.relocation_area;
    Vec2 p;
    for (int attempt = 0; attempt < kPlacementAttempts; ++attempt) {
        p.x_m = relocation_rng_.uniform(area.x_min_m, area.x_max_m);
        p.y_m = relocation_rng_.uniform(area.y_min_m, area.y_max_m);
        bool ok = true;
        for (const Vec2& o : scratch_)
            if (distance_sq(p, o) < min_sq) {
                ok = false;
                break;
            }
        if (ok) break;
    }
    lm.id = next_landmark_id_++;
    lm.position = p;
    lm.placed_tick = tick_;
    lm.confirmed = false;
    lm.relocate_at_tick = 0;
    events_.push_back({tick_, WorldEventKind::kLandmarkPlaced, lm.id, lm.index, lm.position});
}

void World::relocate_due() {
    if (!config_.relocate_on_confirm) return;
    for (Landmark& lm : landmarks_)
        if (lm.confirmed && lm.relocate_at_tick == tick_) relocate(lm);
}

}  // namespace swarm::sim
