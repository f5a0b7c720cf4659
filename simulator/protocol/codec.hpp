#pragma once
/// Frame codec of the swarm-sim protocol. A frame is a 4-byte little-endian length L followed by L bytes of body: one
/// type byte (MessageType) and the message's payload. 1 <= L <= kMaxFrameBytes. Integers are little-endian, doubles
/// IEEE-754 binary64 little-endian, strings a u32 length then the bytes, hashes 32 raw bytes. Decoding is strict: a
/// payload must have exactly the length its fields need, enums must be known values, doubles must be finite.
///
/// All functions are pure and thread-compatible (no shared state).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "simulator/protocol/messages.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"

namespace swarm::sim::protocol {

inline constexpr size_t kLengthPrefixBytes = 4;

enum class [[nodiscard]] ProtocolError : uint8_t{
    kEmptyFrame = 1,          ///< length prefix 0
    kFrameTooLarge = 2,       ///< length prefix > kMaxFrameBytes
    kTruncated = 3,           ///< the payload ends before the message's fields do
    kTrailingBytes = 4,       ///< the payload is longer than the message's fields
    kUnknownType = 5,         ///< type byte names no message
    kBadValue = 6,            ///< an enum out of range, a non-finite double, a too long string or list
    kConnectFailed = 7,       ///< Client: could not connect
    kConnectionClosed = 8,    ///< Client: the peer closed the connection
    kIoError = 9,             ///< Client: a socket call failed
    kTimeout = 10,            ///< Client: nothing arrived in time
    kRejected = 11,           ///< Client: the simulator answered Hello with an ErrorNotice
    kUnexpectedMessage = 12,  ///< Client: a message that makes no sense at this point
    kBusy = 13,               ///< Client: the simulator had no room for another connection (ErrorNotice kBusy)
};

std::string_view to_string(ProtocolError e) noexcept;

/// Appends the frame of `m` (length prefix, type, payload) to `out`. Never fails for messages within the limits
/// (strings <= kMaxStringBytes, lists <= kMaxLandmarks); encoding larger ones produces frames peers reject.
void append_frame(bytes& out, const Message& m);

/// Fast paths for the per-tick messages (no variant copy).
void append_frame(bytes& out, const SensorFrame& m);
void append_frame(bytes& out, const Command& m);

/// The frame of `m` as a new byte string.
bytes encode(const Message& m);

/// Decodes one frame body (type byte + payload, without the length prefix).
Result<Message, ProtocolError> decode(bytes_view body);

/// Splits a byte stream into frame bodies. Not thread-safe.
class FrameReader {
  public:
    explicit FrameReader(uint32_t max_frame_bytes = kMaxFrameBytes) : max_(max_frame_bytes) {}

    /// Appends received bytes.
    void feed(const uint8_t* data, size_t n);

    /// The next complete frame body, or nullopt when more bytes are needed. The view stays valid until the next
    /// feed() or next(). Fails with kEmptyFrame / kFrameTooLarge on a bad length prefix; the stream cannot be
    /// resynchronised after that, so the caller must drop the connection.
    Result<std::optional<bytes_view>, ProtocolError> next();

    /// Changes the largest accepted frame body from the next frame on (the simulator raises it once a client has
    /// authenticated).
    void set_max_frame_bytes(uint32_t max_frame_bytes) noexcept { max_ = max_frame_bytes; }

    /// Bytes received but not yet returned as frames.
    size_t buffered() const noexcept { return buf_.size() - pos_; }

  private:
    uint32_t max_;
    bytes buf_;
    size_t pos_ = 0;
};

}  // namespace swarm::sim::protocol
