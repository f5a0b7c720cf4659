#pragma once
/// Messages of the swarm-sim wire protocol (simulator/protocol/PROTOCOL.md is the normative description: frame
/// format, field order and encodings, roles, handshake, error handling). These structs are plain values; codec.hpp
/// turns them into frames and back.

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "vm/base/types.hpp"

namespace swarm::sim::protocol {

/// Bumped on any incompatible change to a frame or message layout. Version 2 added the Challenge and the Hello's
/// proof (client authentication, auth.hpp).
inline constexpr uint16_t kProtocolVersion = 2;

/// Largest accepted frame body (type byte + payload). A longer length prefix closes the connection.
inline constexpr uint32_t kMaxFrameBytes = 1u << 20;

/// Largest string field (the scenario JSON in Welcome is the longest; a few KiB in practice).
inline constexpr uint32_t kMaxStringBytes = 256u * 1024;

/// Largest landmark list in a SensorFrame or LandmarkList.
inline constexpr uint32_t kMaxLandmarks = 4096;

/// Largest Hello.proof (a 65-byte signature; a MAC is 32 bytes).
inline constexpr uint8_t kMaxProofBytes = 65;

/// What a connection is for (declared in Hello).
enum class Role : uint8_t {
    kRobot = 1,    ///< a robot controller: gets SensorFrame, answers Command
    kClock = 2,    ///< a node in lockstep mode: gets Slot, answers SlotDone
    kControl = 3,  ///< the launcher: confirms landmarks, queries ground truth, stops the run, receives events
};

/// Hello.flags bit for a control client that also joins the slot barrier (it gets Slot and must answer SlotDone;
/// control messages it sends before a SlotDone take effect before the slot's first tick).
inline constexpr uint8_t kHelloFlagSlotBarrier = 0x01;

enum class MessageType : uint8_t {
    kHello = 1,
    kWelcome = 2,
    kErrorNotice = 3,
    kRunEnded = 4,
    kChallenge = 5,
    kSensorFrame = 16,
    kCommand = 17,
    kSlot = 32,
    kSlotDone = 33,
    kSlotReport = 34,
    kConfirmLandmark = 48,
    kQueryLandmarks = 49,
    kLandmarkList = 50,
    kLandmarkEvent = 51,
    kStop = 52,
    kClientEvent = 53,
};

/// simulator -> client, the first frame of every connection: the nonce the client's Hello proof must cover.
struct Challenge {
    uint16_t version = kProtocolVersion;
    Hash nonce;  ///< 32 random bytes, fresh for each connection
    friend bool operator==(const Challenge&, const Challenge&) = default;
};

/// client -> simulator, the answer to the Challenge.
struct Hello {
    uint16_t version = kProtocolVersion;
    Role role = Role::kRobot;
    uint8_t flags = 0;
    uint32_t id = 0;  ///< robot id for kRobot (0-based); node index for kClock (informational); 0 for kControl
    bytes proof;      ///< auth.hpp: a 65-byte signature (robot, clock), a 32-byte MAC (control) or empty
    friend bool operator==(const Hello&, const Hello&) = default;
};

/// simulator -> client, the answer to a valid Hello.
struct Welcome {
    uint16_t version = kProtocolVersion;
    Role role = Role::kRobot;
    uint32_t id = 0;
    uint8_t robot_type = 0;  ///< for kRobot: 0 low_drift, 1 high_drift, 2 malicious; 0 otherwise
    uint8_t mode = 0;        ///< 0 lockstep, 1 realtime
    uint32_t robot_count = 0;
    uint32_t tick_rate_hz = 0;
    uint64_t ticks_per_slot = 0;
    uint64_t duration_ticks = 0;
    uint64_t seed = 0;
    double arena_width_m = 0.0;
    double arena_height_m = 0.0;
    std::string scenario_json;  ///< the normalized scenario, every field present (scenarios/README.md)
    friend bool operator==(const Welcome&, const Welcome&) = default;
};

/// Error codes of ErrorNotice.
enum class ErrorCode : uint16_t {
    kMalformedFrame = 1,     ///< undecodable frame, bad length prefix, bad field value
    kUnexpectedMessage = 2,  ///< a message this role may not send now
    kVersionMismatch = 3,
    kBadRobotId = 4,    ///< out of range
    kRobotIdTaken = 5,  ///< another connection already drives this robot
    kTimeout = 6,       ///< no Hello, Command or SlotDone in time
    kBadTick = 7,       ///< a Command for another tick than the current one
    kRunEnded = 8,      ///< the run is over
    kAuthFailed = 9,    ///< the Hello's proof is missing or wrong, or the role is closed to this client
    kBusy = 10,         ///< too many connections; try again later
};

/// simulator -> client: why the connection is being closed. The simulator closes right after sending it.
struct ErrorNotice {
    ErrorCode code = ErrorCode::kMalformedFrame;
    std::string message;
    friend bool operator==(const ErrorNotice&, const ErrorNotice&) = default;
};

/// Why a run ended (RunEnded.reason; also swarm-sim's summary line).
enum class EndReason : uint8_t {
    kCompleted = 1,       ///< time.duration_ticks reached
    kStopped = 2,         ///< a control client sent Stop
    kInterrupted = 3,     ///< SIGINT / SIGTERM
    kClientLost = 4,      ///< a robot or clock client disconnected or timed out and on_disconnect is "stop"
    kConnectTimeout = 5,  ///< not every robot / clock client connected within connect_timeout_ms
};

std::string_view to_string(EndReason r) noexcept;

/// simulator -> every client when the run ends; the simulator then closes the connection.
struct RunEnded {
    EndReason reason = EndReason::kCompleted;
    uint64_t tick = 0;  ///< the final tick (number of steps done)
    friend bool operator==(const RunEnded&, const RunEnded&) = default;
};

/// One visible landmark in a SensorFrame, relative to the robot in its body frame (x ahead, y left), noisy.
struct LandmarkObservation {
    uint32_t landmark_id = 0;
    double dx_m = 0.0;
    double dy_m = 0.0;
    uint8_t scrutable = 0;  ///< 1 when within this landmark's scrutable range
    friend bool operator==(const LandmarkObservation&, const LandmarkObservation&) = default;
};

/// SensorFrame.flags bits.
inline constexpr uint8_t kFrameInScrutable = 0x01;  ///< within the scrutable range of some landmark
inline constexpr uint8_t kFrameCollided = 0x02;     ///< the last step pushed the robot back from a wall

/// simulator -> robot, once per tick.
struct SensorFrame {
    uint64_t tick = 0;
    double odometry_linear_mps = 0.0;  ///< noisy u_t (velocity executed over the previous tick)
    double odometry_angular_radps = 0.0;
    double position_x_m = 0.0;  ///< noisy position reading, world frame
    double position_y_m = 0.0;
    double position_yaw_rad = 0.0;
    uint8_t flags = 0;
    std::vector<LandmarkObservation> landmarks;
    friend bool operator==(const SensorFrame&, const SensorFrame&) = default;
};

/// robot -> simulator, the answer to the SensorFrame of `tick`.
struct Command {
    uint64_t tick = 0;
    double linear_mps = 0.0;
    double angular_radps = 0.0;
    friend bool operator==(const Command&, const Command&) = default;
};

/// The two phases of a lockstep slot barrier.
enum class SlotPhase : uint8_t {
    kSync = 0,  ///< report pending transactions; do not seal yet. Repeated (attempt + 1) until all nodes agree.
    kSeal = 1,  ///< seal (in-turn signer) or import the slot's block, then report the head
};

/// simulator -> clock client (and barrier control clients) at each slot boundary.
struct Slot {
    uint64_t slot_number = 0;  ///< slot n starts at tick n * ticks_per_slot, n >= 1
    uint64_t sim_time_ms = 0;  ///< simulated time of that tick
    uint64_t tick = 0;
    SlotPhase phase = SlotPhase::kSync;
    uint32_t attempt = 0;
    friend bool operator==(const Slot&, const Slot&) = default;
};

/// clock client -> simulator, the answer to a Slot (same slot_number, phase and attempt).
struct SlotDone {
    uint64_t slot_number = 0;
    SlotPhase phase = SlotPhase::kSync;
    uint32_t attempt = 0;
    Hash head_hash;                 ///< the node's head block hash
    uint32_t pending_tx_count = 0;  ///< transactions in its mempool
    Hash pending_digest;            ///< an order-independent digest of the mempool (zero if not computed)
    friend bool operator==(const SlotDone&, const SlotDone&) = default;
};

/// simulator -> control clients after each slot's seal phase.
struct SlotReport {
    uint64_t slot_number = 0;
    uint32_t sync_attempts = 0;  ///< sync rounds used (1 when the mempools agreed at once)
    uint8_t pending_agreed = 0;  ///< 1 when the last sync round agreed (0: gave up after max_sync_attempts)
    uint8_t heads_agree = 0;     ///< 1 when every clock client reported the same head
    Hash head_hash;              ///< the first clock client's head
    friend bool operator==(const SlotReport&, const SlotReport&) = default;
};

/// control -> simulator: the consensus confirmed landmark `landmark_id` (the id the simulator reported).
struct ConfirmLandmark {
    uint32_t landmark_id = 0;
    friend bool operator==(const ConfirmLandmark&, const ConfirmLandmark&) = default;
};

/// control -> simulator: asks for a LandmarkList.
struct QueryLandmarks {
    friend bool operator==(const QueryLandmarks&, const QueryLandmarks&) = default;
};

/// A true landmark (ground truth).
struct LandmarkInfo {
    uint32_t landmark_id = 0;
    uint32_t index = 0;
    double x_m = 0.0;
    double y_m = 0.0;
    uint64_t placed_tick = 0;
    uint8_t confirmed = 0;
    friend bool operator==(const LandmarkInfo&, const LandmarkInfo&) = default;
};

/// simulator -> control: the current true landmarks, in index order.
struct LandmarkList {
    uint64_t tick = 0;
    std::vector<LandmarkInfo> landmarks;
    friend bool operator==(const LandmarkList&, const LandmarkList&) = default;
};

enum class LandmarkEventKind : uint8_t {
    kPlaced = 1,
    kConfirmed = 2,
    kRemoved = 3,
    kRejected = 4,  ///< a ConfirmLandmark named an unknown or already confirmed id; nothing changed
};

/// simulator -> control clients: a landmark changed (pushed as it happens).
struct LandmarkEvent {
    uint64_t tick = 0;
    LandmarkEventKind kind = LandmarkEventKind::kPlaced;
    uint32_t landmark_id = 0;
    uint32_t index = 0;  ///< 0 for kRejected
    double x_m = 0.0;
    double y_m = 0.0;
    friend bool operator==(const LandmarkEvent&, const LandmarkEvent&) = default;
};

/// control -> simulator: end the run (RunEnded reason kStopped).
struct Stop {
    friend bool operator==(const Stop&, const Stop&) = default;
};

enum class ClientEventKind : uint8_t { kConnected = 1, kDisconnected = 2 };

/// simulator -> control clients: a robot or clock client came or went.
struct ClientEvent {
    uint64_t tick = 0;
    ClientEventKind kind = ClientEventKind::kConnected;
    Role role = Role::kRobot;
    uint32_t id = 0;
    std::string reason;  ///< why it disconnected (empty on connect)
    friend bool operator==(const ClientEvent&, const ClientEvent&) = default;
};

using Message =
    std::variant<Hello, Welcome, ErrorNotice, RunEnded, Challenge, SensorFrame, Command, Slot, SlotDone, SlotReport,
                 ConfirmLandmark, QueryLandmarks, LandmarkList, LandmarkEvent, Stop, ClientEvent>;

/// The wire type of a message.
MessageType type_of(const Message& m) noexcept;

/// A short name of a message type ("SensorFrame"), "unknown" otherwise.
std::string_view to_string(MessageType t) noexcept;

std::string_view to_string(Role r) noexcept;

}  // namespace swarm::sim::protocol
