#pragma once
/// Scenario files: one JSON document describes a run (arena, landmarks, robots and their noise, timing, clock mode)
/// plus the settings the launcher and the robot controllers read (contract mode, navigation, ...). The schema and
/// every default are documented in scenarios/README.md; an empty object `{}` is the paper's small arena.
///
/// Parsing is strict: an unknown or duplicated field, a wrong type or an out-of-range value is an error whose
/// message names the field ("landmarks.visible_range_m: must be > 0 (got -1)").

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "simulator/world/world.hpp"
#include "vm/base/result.hpp"

namespace swarm::sim {

enum class ArenaShape : uint8_t {
    kSquare = 0,      ///< paper Fig. 5: one square area
    kThreeAreas = 1,  ///< paper Fig. 9: three equal areas side by side along x: start, transition, landmarks
};
/// The two clock modes of DESIGN.md. The numeric values are the wire encoding.
enum class ClockMode : uint8_t { kLockstep = 0, kRealtime = 1 };
/// What a run does when a robot or clock client disconnects (or times out) while it runs.
enum class DisconnectPolicy : uint8_t { kStop = 0, kContinue = 1 };
enum class LandmarkPlacement : uint8_t { kRandom = 0, kFixed = 1 };

std::string_view to_string(ArenaShape v) noexcept;
std::string_view to_string(ClockMode v) noexcept;
std::string_view to_string(DisconnectPolicy v) noexcept;
std::string_view to_string(LandmarkPlacement v) noexcept;

/// A named placement area of an arena.
struct Area {
    std::string name;
    Rect rect;
};

/// A parsed and validated scenario. Field defaults here are the documented defaults (scenarios/README.md).
struct Scenario {
    uint32_t version = 1;
    std::string name = "small-arena";
    std::string description;
    uint64_t seed = 1;

    struct Time {
        uint32_t tick_rate_hz = 10;
        uint64_t duration_ticks = 18000;
        uint32_t block_period_ms = 2000;
    } time;

    struct Clock {
        ClockMode mode = ClockMode::kLockstep;
        uint32_t clock_clients = 0;
        uint32_t connect_timeout_ms = 60000;
        uint32_t tick_timeout_ms = 30000;
        uint32_t max_sync_attempts = 1000;
        uint32_t sync_retry_ms = 1;
        DisconnectPolicy on_disconnect = DisconnectPolicy::kStop;
    } clock;

    struct Arena {
        ArenaShape shape = ArenaShape::kSquare;
        double width_m = 2.0;
        double height_m = 2.0;
    } arena;

    struct Landmarks {
        uint32_t count = 3;
        LandmarkPlacement placement = LandmarkPlacement::kRandom;
        std::vector<Vec2> positions;
        std::string area = "any";
        double wall_margin_m = 0.2;
        double min_separation_m = 0.5;
        double visible_range_m = 0.4;
        double scrutable_range_m = 0.15;
        bool relocate_on_confirm = true;
        uint64_t relocation_delay_ticks = 0;
    } landmarks;

    struct Robots {
        uint32_t low_drift = 10;
        uint32_t high_drift = 5;
        uint32_t malicious = 0;
        std::string start_area = "any";
        std::vector<Pose> start_poses;
        double start_min_separation_m = 0.1;
        double wall_margin_m = 0.05;
        BodyParams body;
        NoiseParams noise_low_drift;
        NoiseParams noise_high_drift;
        NoiseParams noise_malicious;
    } robots;

    struct Chain {
        bool enabled = true;
        std::string contract = "H";
        double cluster_radius_m = 0.1;
        /// The contract's end-point link tolerance (root and landmark nodes); see scenarios/README.md.
        double link_tolerance_m = 0.025;
        /// Eq. 4's distance scale: d = min(|report - centre| / distance_scale_m, 1); see scenarios/README.md.
        double distance_scale_m = 0.005;
        /// Eq. 4 with d uncapped: reports farther than distance_scale_m from the centre are penalized.
        bool distance_penalty = false;
        /// The free-space node's GRF length scale (eq. 8, sigma = sqrt(l)); see scenarios/README.md.
        double free_length_scale_m = 0.05;
        /// Blocks a confirmed landmark stays in the consensus set; 0: for good. Unset: 1 when landmarks
        /// relocate on confirmation, else 0.
        std::optional<uint64_t> consensus_removal_blocks;
    } chain;

    struct Controller {
        std::string navigation = "grf";
        double epsilon = 0.3;
        /// Q(a) of an arm before its first settled report (eq. (10) replaces it with the first reward).
        double initial_q = 0.0;
        /// Ticks a robot keeps an EKF landmark it no longer observes (0: for the whole run).
        uint64_t landmark_memory_ticks = 0;
        /// A robot drops a landmark from its EKF map when it reports it (each report is one visit's estimate).
        bool fresh_landmark_reports = false;
        /// EKF updates of a landmark before a robot may report it.
        uint64_t min_landmark_observations = 5;
        double speed_min_mps = 0.07;
        double speed_max_mps = 0.18;
        double communication_range_m = 0.3;
        uint32_t wmsr_discard = 5;
    } controller;

    struct Truth {
        uint64_t sample_every = 10;
    } truth;

    Scenario();

    /// low_drift + high_drift + malicious.
    uint32_t robot_count() const noexcept { return robots.low_drift + robots.high_drift + robots.malicious; }
    /// Robot ids are assigned by type in this order: low_drift, then high_drift, then malicious.
    RobotType robot_type(uint32_t id) const noexcept;
    const NoiseParams& noise(RobotType type) const noexcept;
    /// Seconds per tick.
    double dt_s() const noexcept { return 1.0 / time.tick_rate_hz; }
    /// Ticks per block slot (block_period_ms * tick_rate_hz / 1000; validation makes it a whole number >= 1).
    uint64_t ticks_per_slot() const noexcept {
        return static_cast<uint64_t>(time.block_period_ms) * time.tick_rate_hz / 1000;
    }
    /// Simulated milliseconds at `tick` (exact integer arithmetic).
    uint64_t sim_time_ms(uint64_t tick) const noexcept { return tick * 1000 / time.tick_rate_hz; }
};

/// The paper's noise model (V-B) applied to a high-drift robot's amplitudes: a low-drift robot has 90% less position
/// noise, 50% less landmark noise in the visible range and another 90% less inside the scrutable range; we also give
/// it 90% less odometry and heading noise (its name says it drifts less). Pure.
NoiseParams low_drift_from_high_drift(const NoiseParams& high_drift) noexcept;

/// The default high-drift amplitudes (scenarios/README.md explains each).
NoiseParams default_high_drift_noise() noexcept;

/// The named areas of an arena: always "any" (the whole arena); for kThreeAreas also "start", "transition" and
/// "landmarks" (left to right, equal widths).
std::vector<Area> arena_areas(const Scenario::Arena& arena);

/// Parses and validates a scenario from JSON text. On failure the error message is "<field path>: <problem>" (or
/// "invalid JSON: ..."). Never throws.
Result<Scenario> parse_scenario(std::string_view json_text);

/// Reads and parses the file at `path`; error messages are prefixed with "<path>: ". Never throws.
Result<Scenario> load_scenario(const std::string& path);

/// Checks every cross-field rule (ranges, areas, counts); call it again after changing fields in code (command
/// line overrides). Error messages name the field. Never throws.
Result<void> validate(const Scenario& s);

/// The scenario as normalized JSON with every field present, in schema order, 2-space indented. Parsing the result
/// gives an equal scenario. Deterministic. Never throws.
std::string to_json(const Scenario& s);

/// The world of a validated scenario: walls, body, ranges, robot specs with start poses (given, or seeded random in
/// the start area), initial landmarks (fixed or seeded random in the landmark area), relocation settings. Fails
/// with a message naming the field when random placement cannot fit the robots or landmarks.
Result<WorldConfig> make_world_config(const Scenario& s);

}  // namespace swarm::sim
