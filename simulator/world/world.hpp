#pragma once
/// The world of one run: robots (differential drive, disc bodies inside the arena walls), landmarks with visible and
/// scrutable ranges, relocation of confirmed landmarks, and the virtual sensors. Single-threaded and deterministic:
/// given a WorldConfig and the same command sequence, every reading and pose is bit-identical.
///
/// Tick protocol, per tick t (tick() == t): optionally confirm_landmark(...), then sense_all() (the readings of
/// tick t), then step(commands) which moves every robot for dt and makes tick() == t + 1.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "simulator/world/geometry.hpp"
#include "simulator/world/kinematics.hpp"
#include "simulator/world/rng.hpp"
#include "simulator/world/sensors.hpp"
#include "vm/base/result.hpp"

namespace swarm::sim {

/// Robot types of paper V-B. A malicious robot is physically a low-drift robot; its misbehaviour lives in its
/// controller. The numeric values are also the wire and file encoding.
enum class RobotType : uint8_t { kLowDrift = 0, kHighDrift = 1, kMalicious = 2 };

/// "low_drift", "high_drift" or "malicious".
std::string_view to_string(RobotType type) noexcept;

/// One robot's static description.
struct RobotSpec {
    RobotType type = RobotType::kLowDrift;
    NoiseParams noise;
    Pose start;
};

/// Everything the world needs; the scenario layer builds and validates it.
struct WorldConfig {
    Rect walls;  ///< the arena; robots stay inside it
    BodyParams body;
    double dt_s = 0.1;  ///< one tick
    SensingRanges ranges;
    std::vector<RobotSpec> robots;  ///< robot i has id i
    std::vector<Vec2> landmarks;    ///< initial positions; landmark k gets id k and index k
    Rect relocation_area;           ///< where relocated landmarks may go (margins already applied)
    double landmark_min_separation_m = 0.0;
    bool relocate_on_confirm = false;
    uint64_t relocation_delay_ticks = 0;
    uint64_t seed = 0;
};

/// A robot's true state.
struct RobotState {
    uint32_t id = 0;
    RobotType type = RobotType::kLowDrift;
    NoiseParams noise;
    Pose pose;
    Velocity executed;      ///< velocity executed during the last step (zero before the first)
    bool collided = false;  ///< the last step ended against a wall
};

/// Something that happened to a landmark; the ground truth and the launcher need all of them.
enum class WorldEventKind : uint8_t {
    kLandmarkPlaced = 1,     ///< a landmark appeared (at tick 0, or as the new place of a relocated one)
    kLandmarkConfirmed = 2,  ///< the consensus confirmed it (reported from outside)
    kLandmarkRemoved = 3,    ///< it left its place (relocation); a kLandmarkPlaced with a new id follows
};

/// "landmark_placed", "landmark_confirmed" or "landmark_removed".
std::string_view to_string(WorldEventKind kind) noexcept;

/// One landmark event: at `tick`, landmark `landmark_id` (slot `index`) at `position`.
struct WorldEvent {
    uint64_t tick = 0;
    WorldEventKind kind = WorldEventKind::kLandmarkPlaced;
    uint32_t landmark_id = 0;
    uint32_t index = 0;
    Vec2 position;
};

/// Why a World call failed.
enum class [[nodiscard]] WorldError : uint8_t{
    kInvalidConfig = 1,     ///< create(): a config the world cannot run (non-positive dt, empty arena, ...)
    kUnknownLandmark = 2,   ///< confirm_landmark(): no current landmark has that id (already relocated?)
    kAlreadyConfirmed = 3,  ///< confirm_landmark(): that landmark was confirmed before
};

/// A human-readable description of `e`.
std::string_view to_string(WorldError e) noexcept;

/// The world of one run. Not thread-safe; movable.
class World {
  public:
    /// Builds the world at tick 0 and records a kLandmarkPlaced event per initial landmark. Fails with
    /// kInvalidConfig when dt_s <= 0, the walls are empty, the ranges are negative or scrutable > visible, or a
    /// robot or landmark starts outside the walls.
    static Result<World, WorldError> create(WorldConfig config);

    /// The current tick (number of steps done).
    uint64_t tick() const noexcept { return tick_; }
    /// dt of one tick.
    double dt_s() const noexcept { return config_.dt_s; }
    const WorldConfig& config() const noexcept { return config_; }

    /// Robots in id order.
    const std::vector<RobotState>& robots() const noexcept { return robots_; }
    /// Current landmarks in index order.
    const std::vector<Landmark>& landmarks() const noexcept { return landmarks_; }

    /// The readings of robot `id` at the current tick, drawing from that robot's own noise stream. Call it exactly
    /// once per robot per tick (whether or not anybody listens) to keep the streams aligned; sense_all does.
    void sense(uint32_t id, SensorReading& out);

    /// sense() for every robot in id order; resizes `out` to robot_count (reusing its storage).
    void sense_all(std::vector<SensorReading>& out);

    /// Moves every robot for one tick: robot i executes clamp_command(commands[i]) (zero when i >=
    /// commands.size()), then is kept inside the walls. Afterwards tick() is one larger and the relocations due at
    /// the new tick have happened.
    void step(std::span<const Velocity> commands);

    /// Marks landmark `landmark_id` confirmed at the current tick (event kLandmarkConfirmed). With relocation on it
    /// moves after relocation_delay_ticks (at once when 0): kLandmarkRemoved, then kLandmarkPlaced with a new id at
    /// a seeded random place in relocation_area at least landmark_min_separation_m from the other landmarks (the
    /// last candidate when none fits). Fails, changing nothing, on an unknown or already confirmed id.
    Result<void, WorldError> confirm_landmark(uint32_t landmark_id);

    /// Events since the last clear_events(), in the order they happened.
    const std::vector<WorldEvent>& events() const noexcept { return events_; }
    void clear_events() noexcept { events_.clear(); }

  private:
    explicit World(WorldConfig config);
    void relocate(Landmark& lm);
    void relocate_due();

    WorldConfig config_;
    uint64_t tick_ = 0;
    uint32_t next_landmark_id_ = 0;
    std::vector<RobotState> robots_;
    std::vector<Rng> sensor_rngs_;
    std::vector<Landmark> landmarks_;
    Rng relocation_rng_;
    std::vector<WorldEvent> events_;
    std::vector<Vec2> scratch_;
};

}  // namespace swarm::sim
