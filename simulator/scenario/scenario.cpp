#include "simulator/scenario/scenario.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "simulator/world/placement.hpp"

namespace swarm::sim {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

std::string_view to_string(ArenaShape v) noexcept {
    return v == ArenaShape::kSquare ? "square" : "three_areas";
}
std::string_view to_string(ClockMode v) noexcept {
    return v == ClockMode::kLockstep ? "lockstep" : "realtime";
}
std::string_view to_string(DisconnectPolicy v) noexcept {
    return v == DisconnectPolicy::kStop ? "stop" : "continue";
}
std::string_view to_string(LandmarkPlacement v) noexcept {
    return v == LandmarkPlacement::kRandom ? "random" : "fixed";
}

NoiseParams default_high_drift_noise() noexcept {
    NoiseParams n;
    n.position_m = 0.10;
    n.heading_rad = 0.20;
    n.odometry_linear_mps = 0.03;
    n.odometry_angular_radps = 0.30;
    n.landmark_visible_m = 0.10;
    n.landmark_scrutable_m = 0.10;  // paper V-B: only low-drift robots sense better inside the scrutable range
    return n;
}

NoiseParams low_drift_from_high_drift(const NoiseParams& hd) noexcept {
    NoiseParams n;
    n.position_m = 0.1 * hd.position_m;                    // "90% less noise in position sensors"
    n.heading_rad = 0.1 * hd.heading_rad;                  // our reading: the position sensor's heading too
    n.odometry_linear_mps = 0.1 * hd.odometry_linear_mps;  // our reading: "low drift" odometry
    n.odometry_angular_radps = 0.1 * hd.odometry_angular_radps;
    n.landmark_visible_m = 0.5 * hd.landmark_visible_m;   // "50% less noise in landmark sensors ... visible range"
    n.landmark_scrutable_m = 0.1 * n.landmark_visible_m;  // "reduced by another 90% ... scrutable range"
    return n;
}

Scenario::Scenario() {
    robots.noise_high_drift = default_high_drift_noise();
    robots.noise_low_drift = low_drift_from_high_drift(robots.noise_high_drift);
    robots.noise_malicious = robots.noise_low_drift;
}

RobotType Scenario::robot_type(uint32_t id) const noexcept {
    if (id < robots.low_drift) return RobotType::kLowDrift;
    if (id < robots.low_drift + robots.high_drift) return RobotType::kHighDrift;
    return RobotType::kMalicious;
}

const NoiseParams& Scenario::noise(RobotType type) const noexcept {
    switch (type) {
        case RobotType::kLowDrift:
            return robots.noise_low_drift;
        case RobotType::kHighDrift:
            return robots.noise_high_drift;
        case RobotType::kMalicious:
            return robots.noise_malicious;
    }
    return robots.noise_low_drift;
}

std::vector<Area> arena_areas(const Scenario::Arena& arena) {
    std::vector<Area> areas;
    areas.push_back({"any", Rect{0.0, 0.0, arena.width_m, arena.height_m}});
    if (arena.shape == ArenaShape::kThreeAreas) {
        const double third = arena.width_m / 3.0;
        areas.push_back({"start", Rect{0.0, 0.0, third, arena.height_m}});
        areas.push_back({"transition", Rect{third, 0.0, 2.0 * third, arena.height_m}});
        areas.push_back({"landmarks", Rect{2.0 * third, 0.0, arena.width_m, arena.height_m}});
    }
    return areas;
}

namespace {

// Thrown inside this file only and turned into an Error at the public boundary.
struct FieldError {
    std::string path;
    std::string problem;
};

std::string join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string show(const Json& j) {
    std::string s = j.dump();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return s;
}

std::string fmt(double x) {
    std::ostringstream o;
    o.precision(10);
    o << x;
    return o.str();
}

// Reads the fields of one JSON object; whatever was not read is an unknown field.
class ObjectReader {
  public:
    ObjectReader(const Json& j, std::string path) : j_(j), path_(std::move(path)) {
        if (!j_.is_object())
            throw FieldError{path_.empty() ? "(top level)" : path_, "must be an object, got " + show(j_)};
    }

    bool has(std::string_view key) const { return j_.contains(key); }
    const Json* take(std::string_view key) {
        known_.emplace(key);
        auto it = j_.find(std::string(key));
        return it == j_.end() ? nullptr : &*it;
    }
    std::string path(std::string_view key) const { return join(path_, key); }

    void number(std::string_view key, double& out) {
        if (const Json* v = take(key)) out = as_number(*v, path(key));
    }
    template <class T>
    void integer(std::string_view key, T& out) {
        if (const Json* v = take(key)) out = as_integer<T>(*v, path(key));
    }
    void boolean(std::string_view key, bool& out) {
        if (const Json* v = take(key)) {
            if (!v->is_boolean()) throw FieldError{path(key), "must be true or false, got " + show(*v)};
            out = v->get<bool>();
        }
    }
    void string(std::string_view key, std::string& out) {
        if (const Json* v = take(key)) {
            if (!v->is_string()) throw FieldError{path(key), "must be a string, got " + show(*v)};
            out = v->get<std::string>();
        }
    }
    // A string from a fixed set; returns the index of the match in `choices`.
    template <class E>
    void choice(std::string_view key, E& out, std::initializer_list<std::pair<const char*, E>> choices) {
        const Json* v = take(key);
        if (!v) return;
        std::string allowed;
        for (const auto& [name, value] : choices) {
            if (v->is_string() && v->get<std::string>() == name) {
                out = value;
                return;
            }
            if (!allowed.empty()) allowed += ", ";
            allowed += '"';
            allowed += name;
            allowed += '"';
        }
        throw FieldError{path(key), "must be one of " + allowed + ", got " + show(*v)};
    }

    // Unknown fields are errors so that typos are caught; the message lists what is allowed.
    void finish() const {
        for (auto it = j_.begin(); it != j_.end(); ++it) {
            if (known_.count(it.key())) continue;
            std::string list;
            for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
            throw FieldError{path(it.key()), "unknown field (known fields here: " + list + ")"};
        }
    }

    static double as_number(const Json& v, const std::string& path) {
        if (!v.is_number()) throw FieldError{path, "must be a number, got " + show(v)};
        const double d = v.get<double>();
        if (!std::isfinite(d)) throw FieldError{path, "must be a finite number"};
        return d;
    }
    template <class T>
    static T as_integer(const Json& v, const std::string& path) {
        if (v.is_number_integer() && !v.is_number_unsigned())
            throw FieldError{path, "must be a non-negative integer, got " + show(v)};
        if (!v.is_number_unsigned()) throw FieldError{path, "must be a non-negative integer, got " + show(v)};
        const uint64_t u = v.get<uint64_t>();
        if (u > std::numeric_limits<T>::max())
            throw FieldError{path, "must be at most " + std::to_string(std::numeric_limits<T>::max())};
        return static_cast<T>(u);
    }

  private:
    const Json& j_;
    std::string path_;
    std::set<std::string, std::less<>> known_;
};

void read_noise(ObjectReader& parent, std::string_view key, NoiseParams& n) {
    const Json* v = parent.take(key);
    if (!v) return;
    ObjectReader r(*v, parent.path(key));
    r.number("position_m", n.position_m);
    r.number("heading_rad", n.heading_rad);
    r.number("odometry_linear_mps", n.odometry_linear_mps);
    r.number("odometry_angular_radps", n.odometry_angular_radps);
    r.number("landmark_visible_m", n.landmark_visible_m);
    r.number("landmark_scrutable_m", n.landmark_scrutable_m);
    r.finish();
}

std::vector<double> read_tuple(const Json& v, const std::string& path, size_t n, const char* what) {
    if (!v.is_array() || v.size() != n) throw FieldError{path, std::string("must be ") + what + ", got " + show(v)};
    std::vector<double> out;
    for (size_t i = 0; i < n; ++i) out.push_back(ObjectReader::as_number(v[i], path + "[" + std::to_string(i) + "]"));
    return out;
}

void read_scenario(const Json& root, Scenario& s) {
    ObjectReader top(root, "");
    top.integer("version", s.version);
    if (s.version != 1)
        throw FieldError{"version", "unsupported version " + std::to_string(s.version) + " (this build reads 1)"};
    top.string("name", s.name);
    top.string("description", s.description);
    top.integer("seed", s.seed);

    if (const Json* v = top.take("time")) {
        ObjectReader r(*v, "time");
        r.integer("tick_rate_hz", s.time.tick_rate_hz);
        r.integer("duration_ticks", s.time.duration_ticks);
        r.integer("block_period_ms", s.time.block_period_ms);
        r.finish();
    }
    if (const Json* v = top.take("clock")) {
        ObjectReader r(*v, "clock");
        r.choice("mode", s.clock.mode, {{"lockstep", ClockMode::kLockstep}, {"realtime", ClockMode::kRealtime}});
        r.integer("clock_clients", s.clock.clock_clients);
        r.integer("connect_timeout_ms", s.clock.connect_timeout_ms);
        r.integer("tick_timeout_ms", s.clock.tick_timeout_ms);
        r.integer("max_sync_attempts", s.clock.max_sync_attempts);
        r.integer("sync_retry_ms", s.clock.sync_retry_ms);
        r.choice("on_disconnect", s.clock.on_disconnect,
                 {{"stop", DisconnectPolicy::kStop}, {"continue", DisconnectPolicy::kContinue}});
        r.finish();
    }
    if (const Json* v = top.take("arena")) {
        ObjectReader r(*v, "arena");
        r.choice("shape", s.arena.shape, {{"square", ArenaShape::kSquare}, {"three_areas", ArenaShape::kThreeAreas}});
        r.number("width_m", s.arena.width_m);
        r.number("height_m", s.arena.height_m);
        r.finish();
    }
    if (const Json* v = top.take("landmarks")) {
        ObjectReader r(*v, "landmarks");
        r.integer("count", s.landmarks.count);
        r.choice("placement", s.landmarks.placement,
                 {{"random", LandmarkPlacement::kRandom}, {"fixed", LandmarkPlacement::kFixed}});
        if (const Json* p = r.take("positions")) {
            if (!p->is_array())
                throw FieldError{"landmarks.positions", "must be an array of [x_m, y_m], got " + show(*p)};
            s.landmarks.positions.clear();
            for (size_t i = 0; i < p->size(); ++i) {
                auto xy = read_tuple((*p)[i], "landmarks.positions[" + std::to_string(i) + "]", 2, "[x_m, y_m]");
                s.landmarks.positions.push_back({xy[0], xy[1]});
            }
        }
        r.string("area", s.landmarks.area);
        r.number("wall_margin_m", s.landmarks.wall_margin_m);
        r.number("min_separation_m", s.landmarks.min_separation_m);
        r.number("visible_range_m", s.landmarks.visible_range_m);
        r.number("scrutable_range_m", s.landmarks.scrutable_range_m);
        r.boolean("relocate_on_confirm", s.landmarks.relocate_on_confirm);
        r.integer("relocation_delay_ticks", s.landmarks.relocation_delay_ticks);
        r.finish();
    }
    if (const Json* v = top.take("robots")) {
        ObjectReader r(*v, "robots");
        r.integer("low_drift", s.robots.low_drift);
        r.integer("high_drift", s.robots.high_drift);
        r.integer("malicious", s.robots.malicious);
        r.string("start_area", s.robots.start_area);
        if (const Json* p = r.take("start_poses")) {
            if (!p->is_array())
                throw FieldError{"robots.start_poses", "must be an array of [x_m, y_m, yaw_rad], got " + show(*p)};
            s.robots.start_poses.clear();
            for (size_t i = 0; i < p->size(); ++i) {
                auto v3 =
                    read_tuple((*p)[i], "robots.start_poses[" + std::to_string(i) + "]", 3, "[x_m, y_m, yaw_rad]");
                s.robots.start_poses.push_back({v3[0], v3[1], v3[2]});
            }
        }
        r.number("start_min_separation_m", s.robots.start_min_separation_m);
        r.number("wall_margin_m", s.robots.wall_margin_m);
        if (const Json* b = r.take("body")) {
            ObjectReader br(*b, "robots.body");
            br.number("radius_m", s.robots.body.radius_m);
            br.number("wheel_base_m", s.robots.body.wheel_base_m);
            br.number("max_linear_mps", s.robots.body.max_linear_mps);
            br.number("max_angular_radps", s.robots.body.max_angular_radps);
            br.number("max_wheel_mps", s.robots.body.max_wheel_mps);
            br.finish();
        }
        if (const Json* n = r.take("noise")) {
            ObjectReader nr(*n, "robots.noise");
            // Defaults chain: low_drift derives from the (possibly overridden) high_drift amplitudes by the paper's
            // ratios, malicious copies low_drift; explicit fields then override.
            read_noise(nr, "high_drift", s.robots.noise_high_drift);
            s.robots.noise_low_drift = low_drift_from_high_drift(s.robots.noise_high_drift);
            read_noise(nr, "low_drift", s.robots.noise_low_drift);
            s.robots.noise_malicious = s.robots.noise_low_drift;
            read_noise(nr, "malicious", s.robots.noise_malicious);
            nr.finish();
        }
        r.finish();
    }
    if (const Json* v = top.take("chain")) {
        ObjectReader r(*v, "chain");
        r.boolean("enabled", s.chain.enabled);
        r.string("contract", s.chain.contract);
        r.number("cluster_radius_m", s.chain.cluster_radius_m);
        r.number("link_tolerance_m", s.chain.link_tolerance_m);
        r.number("distance_scale_m", s.chain.distance_scale_m);
        r.boolean("distance_penalty", s.chain.distance_penalty);
        r.number("free_length_scale_m", s.chain.free_length_scale_m);
        if (r.has("consensus_removal_blocks")) {
            uint64_t removal = 0;
            r.integer("consensus_removal_blocks", removal);
            s.chain.consensus_removal_blocks = removal;
        }
        r.finish();
    }
    if (const Json* v = top.take("controller")) {
        ObjectReader r(*v, "controller");
        r.string("navigation", s.controller.navigation);
        r.number("epsilon", s.controller.epsilon);
        r.number("initial_q", s.controller.initial_q);
        r.integer("landmark_memory_ticks", s.controller.landmark_memory_ticks);
        r.boolean("fresh_landmark_reports", s.controller.fresh_landmark_reports);
        r.integer("min_landmark_observations", s.controller.min_landmark_observations);
        r.number("speed_min_mps", s.controller.speed_min_mps);
        r.number("speed_max_mps", s.controller.speed_max_mps);
        r.number("communication_range_m", s.controller.communication_range_m);
        r.integer("wmsr_discard", s.controller.wmsr_discard);
        r.finish();
    }
    if (const Json* v = top.take("truth")) {
        ObjectReader r(*v, "truth");
        r.integer("sample_every", s.truth.sample_every);
        r.finish();
    }
    top.finish();
}

// ---- validation ----

void require(bool ok, const std::string& path, const std::string& problem) {
    if (!ok) throw FieldError{path, problem};
}
void positive(double v, const std::string& path) {
    require(v > 0.0, path, "must be > 0 (got " + fmt(v) + ")");
}
void non_negative(double v, const std::string& path) {
    require(v >= 0.0, path, "must be >= 0 (got " + fmt(v) + ")");
}

void validate_noise(const NoiseParams& n, const std::string& path) {
    non_negative(n.position_m, path + ".position_m");
    non_negative(n.heading_rad, path + ".heading_rad");
    non_negative(n.odometry_linear_mps, path + ".odometry_linear_mps");
    non_negative(n.odometry_angular_radps, path + ".odometry_angular_radps");
    non_negative(n.landmark_visible_m, path + ".landmark_visible_m");
    non_negative(n.landmark_scrutable_m, path + ".landmark_scrutable_m");
}

const Area* find_area(const std::vector<Area>& areas, const std::string& name) {
    for (const Area& a : areas)
        if (a.name == name) return &a;
    return nullptr;
}

const Area& require_area(const std::vector<Area>& areas, const std::string& name, const std::string& path,
                         ArenaShape shape) {
    const Area* a = find_area(areas, name);
    if (!a) {
        std::string known;
        for (const Area& k : areas) known += (known.empty() ? "\"" : ", \"") + k.name + "\"";
        throw FieldError{path, "unknown area \"" + name + "\" for arena shape " + std::string(to_string(shape)) +
                                   " (known: " + known + ")"};
    }
    return *a;
}

constexpr uint32_t kMaxRobots = 10000;
constexpr uint32_t kMaxLandmarks = 1000;
constexpr double kMaxArenaM = 1000.0;

void validate_all(const Scenario& s) {
    require(s.version == 1, "version", "must be 1");
    require(s.time.tick_rate_hz >= 1 && s.time.tick_rate_hz <= 10000, "time.tick_rate_hz",
            "must be in [1, 10000] (got " + std::to_string(s.time.tick_rate_hz) + ")");
    require(s.time.duration_ticks >= 1 && s.time.duration_ticks <= (uint64_t{1} << 40), "time.duration_ticks",
            "must be in [1, 2^40]");
    require(s.time.block_period_ms >= 1, "time.block_period_ms", "must be >= 1");
    const uint64_t slot_product = static_cast<uint64_t>(s.time.block_period_ms) * s.time.tick_rate_hz;
    require(slot_product % 1000 == 0, "time.block_period_ms",
            "must be a whole number of ticks (" + std::to_string(s.time.block_period_ms) + " ms at " +
                std::to_string(s.time.tick_rate_hz) + " ticks/s is not)");

    require(s.clock.max_sync_attempts >= 1, "clock.max_sync_attempts", "must be >= 1");
    require(s.clock.clock_clients <= 100000, "clock.clock_clients", "must be <= 100000");

    positive(s.arena.width_m, "arena.width_m");
    positive(s.arena.height_m, "arena.height_m");
    require(s.arena.width_m <= kMaxArenaM, "arena.width_m", "must be <= 1000");
    require(s.arena.height_m <= kMaxArenaM, "arena.height_m", "must be <= 1000");
    const auto areas = arena_areas(s.arena);

    const auto& lm = s.landmarks;
    require(lm.count <= kMaxLandmarks, "landmarks.count", "must be <= " + std::to_string(kMaxLandmarks));
    positive(lm.visible_range_m, "landmarks.visible_range_m");
    non_negative(lm.scrutable_range_m, "landmarks.scrutable_range_m");
    require(
        lm.scrutable_range_m <= lm.visible_range_m, "landmarks.scrutable_range_m",
        "must be <= landmarks.visible_range_m (" + fmt(lm.scrutable_range_m) + " > " + fmt(lm.visible_range_m) + ")");
    non_negative(lm.wall_margin_m, "landmarks.wall_margin_m");
    non_negative(lm.min_separation_m, "landmarks.min_separation_m");
    const Area& lm_area = require_area(areas, lm.area, "landmarks.area", s.arena.shape);
    require(!lm_area.rect.shrunk(lm.wall_margin_m).empty(), "landmarks.wall_margin_m",
            "leaves no room in area \"" + lm.area + "\"");
    if (lm.placement == LandmarkPlacement::kFixed) {
        require(lm.positions.size() == lm.count, "landmarks.positions",
                "placement \"fixed\" needs exactly landmarks.count = " + std::to_string(lm.count) + " positions (got " +
                    std::to_string(lm.positions.size()) + ")");
        const Rect walls = areas[0].rect;
        for (size_t i = 0; i < lm.positions.size(); ++i)
            require(walls.contains(lm.positions[i]), "landmarks.positions[" + std::to_string(i) + "]",
                    "lies outside the arena");
    } else {
        require(lm.positions.empty(), "landmarks.positions", "only allowed with placement \"fixed\"");
    }

    const auto& rb = s.robots;
    const uint64_t total = uint64_t{rb.low_drift} + rb.high_drift + rb.malicious;
    require(total >= 1, "robots", "needs at least one robot (low_drift + high_drift + malicious)");
    require(total <= kMaxRobots, "robots", "at most " + std::to_string(kMaxRobots) + " robots");
    positive(rb.body.radius_m, "robots.body.radius_m");
    positive(rb.body.wheel_base_m, "robots.body.wheel_base_m");
    positive(rb.body.max_linear_mps, "robots.body.max_linear_mps");
    positive(rb.body.max_angular_radps, "robots.body.max_angular_radps");
    positive(rb.body.max_wheel_mps, "robots.body.max_wheel_mps");
    non_negative(rb.start_min_separation_m, "robots.start_min_separation_m");
    non_negative(rb.wall_margin_m, "robots.wall_margin_m");
    const Area& start_area = require_area(areas, rb.start_area, "robots.start_area", s.arena.shape);
    require(!start_area.rect.shrunk(rb.body.radius_m + rb.wall_margin_m).empty(), "robots.wall_margin_m",
            "leaves no room in area \"" + rb.start_area + "\"");
    if (!rb.start_poses.empty()) {
        require(
            rb.start_poses.size() == total, "robots.start_poses",
            "needs one pose per robot (" + std::to_string(total) + "), got " + std::to_string(rb.start_poses.size()));
        const Rect inside = areas[0].rect.shrunk(rb.body.radius_m);
        for (size_t i = 0; i < rb.start_poses.size(); ++i)
            require(inside.contains({rb.start_poses[i].x_m, rb.start_poses[i].y_m}),
                    "robots.start_poses[" + std::to_string(i) + "]", "puts the robot through a wall");
    }
    validate_noise(rb.noise_low_drift, "robots.noise.low_drift");
    validate_noise(rb.noise_high_drift, "robots.noise.high_drift");
    validate_noise(rb.noise_malicious, "robots.noise.malicious");

    require(s.chain.contract == "H" || s.chain.contract == "M", "chain.contract",
            "must be \"H\" (task tree) or \"M\" (mission-reward baseline), got \"" + s.chain.contract + "\"");
    positive(s.chain.cluster_radius_m, "chain.cluster_radius_m");
    positive(s.chain.link_tolerance_m, "chain.link_tolerance_m");
    require(s.chain.link_tolerance_m <= 1.0, "chain.link_tolerance_m", "must be at most 1 m");
    require(s.chain.distance_scale_m >= 1e-6 && s.chain.distance_scale_m <= 1000.0, "chain.distance_scale_m",
            "must be in [0.000001, 1000] m");
    require(s.chain.free_length_scale_m >= 0.001 && s.chain.free_length_scale_m <= 100.0, "chain.free_length_scale_m",
            "must be in [0.001, 100] m");
    require(!s.chain.consensus_removal_blocks || *s.chain.consensus_removal_blocks <= 1'000'000'000,
            "chain.consensus_removal_blocks", "must be at most 1000000000");

    const auto& c = s.controller;
    require(c.navigation == "grf" || c.navigation == "random", "controller.navigation",
            "must be \"grf\" or \"random\", got \"" + c.navigation + "\"");
    require(c.epsilon >= 0.0 && c.epsilon <= 1.0, "controller.epsilon",
            "must be in [0, 1] (got " + fmt(c.epsilon) + ")");
    require(c.initial_q >= -1e6 && c.initial_q <= 1e6, "controller.initial_q",
            "must be in [-1e6, 1e6] tokens (got " + fmt(c.initial_q) + ")");
    require(c.landmark_memory_ticks <= 4'000'000'000, "controller.landmark_memory_ticks", "must be at most 4000000000");
    require(c.min_landmark_observations >= 1 && c.min_landmark_observations <= 1'000'000,
            "controller.min_landmark_observations", "must be in [1, 1000000]");
    non_negative(c.speed_min_mps, "controller.speed_min_mps");
    require(c.speed_min_mps <= c.speed_max_mps, "controller.speed_min_mps", "must be <= controller.speed_max_mps");
    require(c.speed_max_mps <= rb.body.max_linear_mps, "controller.speed_max_mps",
            "must be <= robots.body.max_linear_mps (" + fmt(rb.body.max_linear_mps) + ")");
    positive(c.communication_range_m, "controller.communication_range_m");

    require(s.truth.sample_every >= 1, "truth.sample_every", "must be >= 1");
}

template <class F>
Result<void> guarded(F&& f) {
    try {
        f();
        return {};
    } catch (const FieldError& e) {
        return fail_msg(e.path + ": " + e.problem);
    } catch (const std::exception& e) {
        return fail_msg(std::string("scenario: ") + e.what());
    }
}

}  // namespace

Result<void> validate(const Scenario& s) {
    return guarded([&] { validate_all(s); });
}

Result<Scenario> parse_scenario(std::string_view text) {
    Scenario s;
    std::string duplicate;
    // nlohmann keeps the last of duplicated keys silently; a duplicate in a scenario is almost always a mistake.
    std::vector<std::set<std::string>> keys_stack;
    std::vector<std::string> path_stack;
    std::string last_key;
    auto on_event = [&](int /*depth*/, Json::parse_event_t ev, Json& parsed) {
        switch (ev) {
            case Json::parse_event_t::object_start:
                keys_stack.emplace_back();
                path_stack.push_back(last_key);
                last_key.clear();
                break;
            case Json::parse_event_t::object_end:
                if (!keys_stack.empty()) keys_stack.pop_back();
                if (!path_stack.empty()) path_stack.pop_back();
                last_key.clear();
                break;
            case Json::parse_event_t::array_start:
                path_stack.push_back(last_key);
                keys_stack.emplace_back();
                last_key.clear();
                break;
            case Json::parse_event_t::array_end:
                if (!keys_stack.empty()) keys_stack.pop_back();
                if (!path_stack.empty()) path_stack.pop_back();
                last_key.clear();
                break;
            case Json::parse_event_t::key: {
                last_key = parsed.get<std::string>();
                if (!keys_stack.empty() && !keys_stack.back().insert(last_key).second && duplicate.empty()) {
                    std::string p;
                    for (const auto& seg : path_stack)
                        if (!seg.empty()) p = join(p, seg);
                    duplicate = join(p, last_key);
                }
                break;
            }
            case Json::parse_event_t::value:
                break;
        }
        return true;
    };
    Json root;
    try {
        root = Json::parse(text.begin(), text.end(), on_event);
    } catch (const Json::parse_error& e) {
        return fail_msg(std::string("invalid JSON: ") + e.what());
    } catch (const std::exception& e) {
        return fail_msg(std::string("invalid JSON: ") + e.what());
    }
    if (!duplicate.empty()) return fail_msg(duplicate + ": duplicate field");
    auto r = guarded([&] {
        read_scenario(root, s);
        validate_all(s);
    });
    if (!r) return fail(r.error());
    return s;
}

Result<Scenario> load_scenario(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail_msg(path + ": cannot open file");
    std::ostringstream buf;
    buf << in.rdbuf();
    if (in.bad()) return fail_msg(path + ": read error");
    auto s = parse_scenario(buf.str());
    if (!s) return fail_msg(path + ": " + s.error().message);
    return s;
}

namespace {
OrderedJson noise_json(const NoiseParams& n) {
    OrderedJson j;
    j["position_m"] = n.position_m;
    j["heading_rad"] = n.heading_rad;
    j["odometry_linear_mps"] = n.odometry_linear_mps;
    j["odometry_angular_radps"] = n.odometry_angular_radps;
    j["landmark_visible_m"] = n.landmark_visible_m;
    j["landmark_scrutable_m"] = n.landmark_scrutable_m;
    return j;
}
}  // namespace

std::string to_json(const Scenario& s) {
    try {
        OrderedJson j;
        j["version"] = s.version;
        j["name"] = s.name;
        j["description"] = s.description;
        j["seed"] = s.seed;
        j["time"] = {{"tick_rate_hz", s.time.tick_rate_hz},
                     {"duration_ticks", s.time.duration_ticks},
                     {"block_period_ms", s.time.block_period_ms}};
        j["clock"] = {{"mode", to_string(s.clock.mode)},
                      {"clock_clients", s.clock.clock_clients},
                      {"connect_timeout_ms", s.clock.connect_timeout_ms},
                      {"tick_timeout_ms", s.clock.tick_timeout_ms},
                      {"max_sync_attempts", s.clock.max_sync_attempts},
                      {"sync_retry_ms", s.clock.sync_retry_ms},
                      {"on_disconnect", to_string(s.clock.on_disconnect)}};
        j["arena"] = {
            {"shape", to_string(s.arena.shape)}, {"width_m", s.arena.width_m}, {"height_m", s.arena.height_m}};
        OrderedJson positions = OrderedJson::array();
        for (const Vec2& p : s.landmarks.positions) positions.push_back({p.x_m, p.y_m});
        j["landmarks"] = {{"count", s.landmarks.count},
                          {"placement", to_string(s.landmarks.placement)},
                          {"positions", positions},
                          {"area", s.landmarks.area},
                          {"wall_margin_m", s.landmarks.wall_margin_m},
                          {"min_separation_m", s.landmarks.min_separation_m},
                          {"visible_range_m", s.landmarks.visible_range_m},
                          {"scrutable_range_m", s.landmarks.scrutable_range_m},
                          {"relocate_on_confirm", s.landmarks.relocate_on_confirm},
                          {"relocation_delay_ticks", s.landmarks.relocation_delay_ticks}};
        OrderedJson poses = OrderedJson::array();
        for (const Pose& p : s.robots.start_poses) poses.push_back({p.x_m, p.y_m, p.yaw_rad});
        OrderedJson robots;
        robots["low_drift"] = s.robots.low_drift;
        robots["high_drift"] = s.robots.high_drift;
        robots["malicious"] = s.robots.malicious;
        robots["start_area"] = s.robots.start_area;
        robots["start_poses"] = poses;
        robots["start_min_separation_m"] = s.robots.start_min_separation_m;
        robots["wall_margin_m"] = s.robots.wall_margin_m;
        robots["body"] = {{"radius_m", s.robots.body.radius_m},
                          {"wheel_base_m", s.robots.body.wheel_base_m},
                          {"max_linear_mps", s.robots.body.max_linear_mps},
                          {"max_angular_radps", s.robots.body.max_angular_radps},
                          {"max_wheel_mps", s.robots.body.max_wheel_mps}};
        OrderedJson noise;
        noise["high_drift"] = noise_json(s.robots.noise_high_drift);
        noise["low_drift"] = noise_json(s.robots.noise_low_drift);
        noise["malicious"] = noise_json(s.robots.noise_malicious);
        robots["noise"] = noise;
        j["robots"] = robots;
        j["chain"] = {{"enabled", s.chain.enabled},
                      {"contract", s.chain.contract},
                      {"cluster_radius_m", s.chain.cluster_radius_m},
                      {"link_tolerance_m", s.chain.link_tolerance_m},
                      {"distance_scale_m", s.chain.distance_scale_m},
                      {"distance_penalty", s.chain.distance_penalty},
                      {"free_length_scale_m", s.chain.free_length_scale_m}};
        if (s.chain.consensus_removal_blocks) j["chain"]["consensus_removal_blocks"] = *s.chain.consensus_removal_blocks;
        j["controller"] = {{"navigation", s.controller.navigation},
                           {"epsilon", s.controller.epsilon},
                           {"initial_q", s.controller.initial_q},
                           {"landmark_memory_ticks", s.controller.landmark_memory_ticks},
                           {"fresh_landmark_reports", s.controller.fresh_landmark_reports},
                           {"min_landmark_observations", s.controller.min_landmark_observations},
                           {"speed_min_mps", s.controller.speed_min_mps},
                           {"speed_max_mps", s.controller.speed_max_mps},
                           {"communication_range_m", s.controller.communication_range_m},
                           {"wmsr_discard", s.controller.wmsr_discard}};
        j["truth"] = {{"sample_every", s.truth.sample_every}};
        return j.dump(2);
    } catch (const std::exception&) {
        return "{}";  // unreachable: every value above is a plain number, bool or valid UTF-8 from a parsed file
    }
}

Result<WorldConfig> make_world_config(const Scenario& s) {
    if (auto v = validate(s); !v) return fail(v.error());
    WorldConfig c;
    const auto areas = arena_areas(s.arena);
    c.walls = areas[0].rect;
    c.body = s.robots.body;
    c.dt_s = s.dt_s();
    c.ranges = {s.landmarks.visible_range_m, s.landmarks.scrutable_range_m};
    c.seed = s.seed;
    c.relocate_on_confirm = s.landmarks.relocate_on_confirm;
    c.relocation_delay_ticks = s.landmarks.relocation_delay_ticks;
    c.landmark_min_separation_m = s.landmarks.min_separation_m;
    const Area* lm_area = find_area(areas, s.landmarks.area);
    c.relocation_area = lm_area->rect.shrunk(s.landmarks.wall_margin_m);

    if (s.landmarks.placement == LandmarkPlacement::kFixed) {
        c.landmarks = s.landmarks.positions;
    } else {
        Rng rng(derive_seed(s.seed, RngStream::kLandmarkStart));
        auto pts = place_separated(rng, c.relocation_area, s.landmarks.count, s.landmarks.min_separation_m);
        if (!pts)
            return fail_msg("landmarks.min_separation_m: cannot place " + std::to_string(s.landmarks.count) +
                            " landmarks " + fmt(s.landmarks.min_separation_m) + " m apart in area \"" +
                            s.landmarks.area + "\"");
        c.landmarks = std::move(*pts);
    }

    const uint32_t n = s.robot_count();
    std::vector<Pose> starts = s.robots.start_poses;
    if (starts.empty()) {
        Rng rng(derive_seed(s.seed, RngStream::kRobotStart));
        const Area* area = find_area(areas, s.robots.start_area);
        const Rect inside = area->rect.shrunk(s.robots.body.radius_m + s.robots.wall_margin_m);
        auto pts = place_separated(rng, inside, n, s.robots.start_min_separation_m);
        if (!pts)
            return fail_msg("robots.start_min_separation_m: cannot place " + std::to_string(n) + " robots " +
                            fmt(s.robots.start_min_separation_m) + " m apart in area \"" + s.robots.start_area + "\"");
        for (const Vec2& p : *pts) starts.push_back({p.x_m, p.y_m, 0.0});
        // Headings are drawn after all positions so that the positions do not depend on how headings are drawn.
        for (Pose& p : starts) p.yaw_rad = wrap_angle(rng.uniform(-std::numbers::pi, std::numbers::pi));
    }
    c.robots.reserve(n);
    for (uint32_t id = 0; id < n; ++id) {
        RobotSpec r;
        r.type = s.robot_type(id);
        r.noise = s.noise(r.type);
        r.start = starts[id];
        c.robots.push_back(r);
    }
    return c;
}

}  // namespace swarm::sim
