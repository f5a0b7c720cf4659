#pragma once
/// The gossip wire format.
///
/// A frame is `length (4 bytes, big-endian) || type (1 byte) || payload`, where `length` counts the type byte
/// and the payload (so it is at least 1) and the payload is exactly one RLP item. Frames longer than a
/// configurable cap (16 MiB by default) are rejected before any of their body is read.
///
/// Blocks and transactions travel opaque: each is carried as an RLP string holding its canonical encoding, so
/// this layer never depends on the block format. Decoding is strict (trailing bytes, wrong field counts and
/// out-of-range values are errors) and never crashes on any input. Pure functions, thread-safe.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::chain::p2p {

/// The protocol version sent in Hello; peers with another version are disconnected.
inline constexpr uint64_t kProtocolVersion = 1;
/// Bytes before the payload: length (4) and type (1).
inline constexpr size_t kFrameHeaderSize = 5;
/// Default cap on `length` (type byte + payload).
inline constexpr size_t kDefaultMaxFrameBytes = 16 * 1024 * 1024;
/// Most blocks one GetBlocks may ask for.
inline constexpr uint64_t kMaxBlocksPerRequest = 128;

/// Why bytes are not a valid frame or message.
enum class [[nodiscard]] P2pError : uint8_t {
    kTruncated,       ///< fewer bytes than the header or the announced length
    kEmptyFrame,      ///< length 0 (no type byte)
    kFrameTooLarge,   ///< length above the cap
    kUnknownType,     ///< a type byte this version does not know
    kMalformedRlp,    ///< the payload is not one canonical RLP item
    kBadFields,       ///< wrong field count, field kinds or sizes
    kValueOutOfRange, ///< e.g. GetBlocks count 0 or above kMaxBlocksPerRequest, a port above 65535
    kTrailingBytes,   ///< bytes after the frame
    kBindFailed,      ///< listen(): the address could not be bound
    kBadAddress,      ///< listen()/add_peer(): not an IP address
};

/// A short English description.
std::string_view to_string(P2pError e) noexcept;

enum class MessageType : uint8_t {
    kHello = 0,
    kDisconnect = 1,
    kPing = 2,
    kPong = 3,
    kTransactions = 4,
    kNewBlock = 5,
    kGetBlocks = 6,
    kBlocks = 7,
};

/// Name of a type, for logs ("unknown" for values outside the enum).
std::string_view to_string(MessageType t) noexcept;

/// Why a peer is disconnected (sent in Disconnect, logged on both sides).
enum class DisconnectReason : uint8_t {
    kRequested = 0,            ///< local shutdown
    kProtocolViolation = 1,    ///< garbage, oversized or unknown frame, message before handshake, invalid data
    kIncompatibleVersion = 2,  ///< another protocol version
    kWrongChainId = 3,
    kWrongGenesis = 4,
    kTooManyPeers = 5,
    kSelfConnection = 6,  ///< the peer has our node id
    kDuplicate = 7,       ///< already connected to this node id
    kTimeout = 8,         ///< handshake or request not answered in time
    kRateLimited = 9,     ///< more frames than the token bucket allows
};

std::string_view to_string(DisconnectReason r) noexcept;

/// First message on every connection, both directions.
struct Hello {
    uint64_t protocol_version = kProtocolVersion;
    uint64_t chain_id = 0;
    Hash genesis_hash;
    uint64_t head_number = 0;
    Hash head_hash;
    uint256 total_difficulty;
    /// Random per process; detects self-connections and duplicate connections.
    Hash node_id;
    /// The port the sender listens on (0 when it does not listen).
    uint16_t listen_port = 0;
    friend bool operator==(const Hello&, const Hello&) = default;
};

struct Disconnect {
    DisconnectReason reason = DisconnectReason::kRequested;
    /// Human-readable detail, at most 256 bytes.
    std::string message;
    friend bool operator==(const Disconnect&, const Disconnect&) = default;
};

struct Ping {
    uint64_t nonce = 0;
    friend bool operator==(const Ping&, const Ping&) = default;
};

struct Pong {
    uint64_t nonce = 0;
    friend bool operator==(const Pong&, const Pong&) = default;
};

/// Encoded transactions (each its canonical encoding).
struct Transactions {
    std::vector<bytes> txs;
    friend bool operator==(const Transactions&, const Transactions&) = default;
};

/// A newly sealed or imported block, plus the sender's head after it (advisory, for sync decisions).
struct NewBlock {
    bytes block;
    uint64_t head_number = 0;
    uint256 total_difficulty;
    friend bool operator==(const NewBlock&, const NewBlock&) = default;
};

/// Asks for the canonical blocks numbered from, from + 1, ..., at most count (1..kMaxBlocksPerRequest).
struct GetBlocks {
    uint64_t from = 0;
    uint64_t count = 0;
    friend bool operator==(const GetBlocks&, const GetBlocks&) = default;
};

/// The answer to GetBlocks: encoded blocks in ascending number order, possibly fewer than asked.
struct Blocks {
    std::vector<bytes> blocks;
    friend bool operator==(const Blocks&, const Blocks&) = default;
};

using Message = std::variant<Hello, Disconnect, Ping, Pong, Transactions, NewBlock, GetBlocks, Blocks>;

/// The type byte of a message.
MessageType type_of(const Message& m) noexcept;

/// The RLP payload of a message (without the frame header).
bytes encode_payload(const Message& m);

/// A whole frame: header, type byte and payload.
bytes encode_frame(const Message& m);

/// Parses the 4-byte length at the front of a frame. Returns the body length (type byte + payload), or
/// kTruncated (fewer than 4 bytes), kEmptyFrame, kFrameTooLarge (above max_frame_bytes).
Result<uint32_t, P2pError> parse_frame_length(bytes_view header, size_t max_frame_bytes) noexcept;

/// Decodes a frame body (type byte followed by the payload).
Result<Message, P2pError> decode_body(bytes_view body) noexcept;

/// Decodes a whole frame (length, type, payload) with nothing after it.
Result<Message, P2pError> decode_frame(bytes_view frame, size_t max_frame_bytes = kDefaultMaxFrameBytes) noexcept;

}  // namespace swarm::chain::p2p
