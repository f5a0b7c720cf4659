#include "simulator/protocol/codec.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace swarm::sim::protocol {

std::string_view to_string(ProtocolError e) noexcept {
    switch (e) {
        case ProtocolError::kEmptyFrame:
            return "empty frame (length 0)";
        case ProtocolError::kFrameTooLarge:
            return "frame larger than the size cap";
        case ProtocolError::kTruncated:
            return "payload truncated";
        case ProtocolError::kTrailingBytes:
            return "trailing bytes after the payload";
        case ProtocolError::kUnknownType:
            return "unknown message type";
        case ProtocolError::kBadValue:
            return "bad field value";
        case ProtocolError::kConnectFailed:
            return "connect failed";
        case ProtocolError::kConnectionClosed:
            return "connection closed";
        case ProtocolError::kIoError:
            return "socket error";
        case ProtocolError::kTimeout:
            return "timed out";
        case ProtocolError::kRejected:
            return "rejected by the simulator";
        case ProtocolError::kUnexpectedMessage:
            return "unexpected message";
        case ProtocolError::kBusy:
            return "the simulator is busy (too many connections)";
    }
    return "unknown protocol error";
}

std::string_view to_string(MessageType t) noexcept {
    switch (t) {
        case MessageType::kHello:
            return "Hello";
        case MessageType::kWelcome:
            return "Welcome";
        case MessageType::kErrorNotice:
            return "ErrorNotice";
        case MessageType::kRunEnded:
            return "RunEnded";
        case MessageType::kChallenge:
            return "Challenge";
        case MessageType::kSensorFrame:
            return "SensorFrame";
        case MessageType::kCommand:
            return "Command";
        case MessageType::kSlot:
            return "Slot";
        case MessageType::kSlotDone:
            return "SlotDone";
        case MessageType::kSlotReport:
            return "SlotReport";
        case MessageType::kConfirmLandmark:
            return "ConfirmLandmark";
        case MessageType::kQueryLandmarks:
            return "QueryLandmarks";
        case MessageType::kLandmarkList:
            return "LandmarkList";
        case MessageType::kLandmarkEvent:
            return "LandmarkEvent";
        case MessageType::kStop:
            return "Stop";
        case MessageType::kClientEvent:
            return "ClientEvent";
    }
    return "unknown";
}

std::string_view to_string(Role r) noexcept {
    switch (r) {
        case Role::kRobot:
            return "robot";
        case Role::kClock:
            return "clock";
        case Role::kControl:
            return "control";
    }
    return "unknown";
}

std::string_view to_string(EndReason r) noexcept {
    switch (r) {
        case EndReason::kCompleted:
            return "completed";
        case EndReason::kStopped:
            return "stopped";
        case EndReason::kInterrupted:
            return "interrupted";
        case EndReason::kClientLost:
            return "client_lost";
        case EndReason::kConnectTimeout:
            return "connect_timeout";
    }
    return "unknown";
}

namespace {

// Per-alternative wire type, in the variant's order.
template <class T>
constexpr MessageType kTypeOf = MessageType::kHello;
template <>
constexpr MessageType kTypeOf<Hello> = MessageType::kHello;
template <>
constexpr MessageType kTypeOf<Welcome> = MessageType::kWelcome;
template <>
constexpr MessageType kTypeOf<ErrorNotice> = MessageType::kErrorNotice;
template <>
constexpr MessageType kTypeOf<RunEnded> = MessageType::kRunEnded;
template <>
constexpr MessageType kTypeOf<Challenge> = MessageType::kChallenge;
template <>
constexpr MessageType kTypeOf<SensorFrame> = MessageType::kSensorFrame;
template <>
constexpr MessageType kTypeOf<Command> = MessageType::kCommand;
template <>
constexpr MessageType kTypeOf<Slot> = MessageType::kSlot;
template <>
constexpr MessageType kTypeOf<SlotDone> = MessageType::kSlotDone;
template <>
constexpr MessageType kTypeOf<SlotReport> = MessageType::kSlotReport;
template <>
constexpr MessageType kTypeOf<ConfirmLandmark> = MessageType::kConfirmLandmark;
template <>
constexpr MessageType kTypeOf<QueryLandmarks> = MessageType::kQueryLandmarks;
template <>
constexpr MessageType kTypeOf<LandmarkList> = MessageType::kLandmarkList;
template <>
constexpr MessageType kTypeOf<LandmarkEvent> = MessageType::kLandmarkEvent;
template <>
constexpr MessageType kTypeOf<Stop> = MessageType::kStop;
template <>
constexpr MessageType kTypeOf<ClientEvent> = MessageType::kClientEvent;

class Writer {
  public:
    explicit Writer(bytes& out) : out_(out) {}
    void u8(uint8_t v) { out_.push_back(v); }
    void u16(uint16_t v) { le(v, 2); }
    void u32(uint32_t v) { le(v, 4); }
    void u64(uint64_t v) { le(v, 8); }
    void f64(double v) { le(std::bit_cast<uint64_t>(v), 8); }
    void hash(const Hash& h) { out_.append(h.bytes.data(), h.bytes.size()); }
    void str(const std::string& s) {
        u32(static_cast<uint32_t>(s.size()));
        out_.append(reinterpret_cast<const uint8_t*>(s.data()), s.size());
    }
    void short_bytes(const bytes& b) {
        u8(static_cast<uint8_t>(b.size()));
        out_.append(b.data(), b.size());
    }

  private:
    void le(uint64_t v, int n) {
        for (int i = 0; i < n; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
    }
    bytes& out_;
};

// Reads fields in order; the first failure sticks and later reads return zeros.
class Reader {
  public:
    explicit Reader(bytes_view in) : in_(in) {}
    uint8_t u8() { return static_cast<uint8_t>(le(1)); }
    uint16_t u16() { return static_cast<uint16_t>(le(2)); }
    uint32_t u32() { return static_cast<uint32_t>(le(4)); }
    uint64_t u64() { return le(8); }
    double f64() {
        const double d = std::bit_cast<double>(le(8));
        if (!std::isfinite(d)) set(ProtocolError::kBadValue);
        return std::isfinite(d) ? d : 0.0;
    }
    Hash hash() {
        Hash h;
        if (!need(32)) return h;
        std::memcpy(h.bytes.data(), in_.data() + pos_, 32);
        pos_ += 32;
        return h;
    }
    std::string str() {
        const uint32_t n = u32();
        if (n > kMaxStringBytes) {
            set(ProtocolError::kBadValue);
            return {};
        }
        if (!need(n)) return {};
        std::string s(reinterpret_cast<const char*>(in_.data() + pos_), n);
        pos_ += n;
        return s;
    }
    // A u8 byte count (at most `max`) and that many bytes.
    bytes short_bytes(uint8_t max) {
        const uint8_t n = u8();
        if (n > max) {
            set(ProtocolError::kBadValue);
            return {};
        }
        if (!need(n)) return {};
        bytes b(in_.data() + pos_, n);
        pos_ += n;
        return b;
    }
    // A list count: bounded, and not larger than the bytes left could hold (so a hostile count cannot make us
    // reserve memory the frame does not back).
    uint32_t count(size_t min_item_bytes) {
        const uint32_t n = u32();
        if (n > kMaxLandmarks)
            set(ProtocolError::kBadValue);
        else if (static_cast<uint64_t>(n) * min_item_bytes > in_.size() - pos_)
            set(ProtocolError::kTruncated);
        return ok() ? n : 0;
    }
    template <class E>
    E enumeration(uint8_t lo, uint8_t hi) {
        const uint8_t v = u8();
        if (v < lo || v > hi) set(ProtocolError::kBadValue);
        return static_cast<E>(v);
    }
    void flag(uint8_t v) {
        if (v > 1) set(ProtocolError::kBadValue);
    }
    bool ok() const { return !err_; }
    void set(ProtocolError e) {
        if (!err_) err_ = e;
    }
    Result<void, ProtocolError> finish() const {
        if (err_) return fail(*err_);
        if (pos_ != in_.size()) return fail(ProtocolError::kTrailingBytes);
        return {};
    }

  private:
    bool need(size_t n) {
        if (err_) return false;
        if (in_.size() - pos_ < n) {
            set(ProtocolError::kTruncated);
            return false;
        }
        return true;
    }
    uint64_t le(int n) {
        if (!need(static_cast<size_t>(n))) return 0;
        uint64_t v = 0;
        for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(in_[pos_ + i]) << (8 * i);
        pos_ += static_cast<size_t>(n);
        return v;
    }
    bytes_view in_;
    size_t pos_ = 0;
    std::optional<ProtocolError> err_;
};

// ---- payload writers ----
void put(Writer& w, const Hello& m) {
    w.u16(m.version);
    w.u8(static_cast<uint8_t>(m.role));
    w.u8(m.flags);
    w.u32(m.id);
    w.short_bytes(m.proof);
}
void put(Writer& w, const Challenge& m) {
    w.u16(m.version);
    w.hash(m.nonce);
}
void put(Writer& w, const Welcome& m) {
    w.u16(m.version);
    w.u8(static_cast<uint8_t>(m.role));
    w.u32(m.id);
    w.u8(m.robot_type);
    w.u8(m.mode);
    w.u32(m.robot_count);
    w.u32(m.tick_rate_hz);
    w.u64(m.ticks_per_slot);
    w.u64(m.duration_ticks);
    w.u64(m.seed);
    w.f64(m.arena_width_m);
    w.f64(m.arena_height_m);
    w.str(m.scenario_json);
}
void put(Writer& w, const ErrorNotice& m) {
    w.u16(static_cast<uint16_t>(m.code));
    w.str(m.message);
}
void put(Writer& w, const RunEnded& m) {
    w.u8(static_cast<uint8_t>(m.reason));
    w.u64(m.tick);
}
void put(Writer& w, const SensorFrame& m) {
    w.u64(m.tick);
    w.f64(m.odometry_linear_mps);
    w.f64(m.odometry_angular_radps);
    w.f64(m.position_x_m);
    w.f64(m.position_y_m);
    w.f64(m.position_yaw_rad);
    w.u8(m.flags);
    w.u32(static_cast<uint32_t>(m.landmarks.size()));
    for (const auto& l : m.landmarks) {
        w.u32(l.landmark_id);
        w.f64(l.dx_m);
        w.f64(l.dy_m);
        w.u8(l.scrutable);
    }
}
void put(Writer& w, const Command& m) {
    w.u64(m.tick);
    w.f64(m.linear_mps);
    w.f64(m.angular_radps);
}
void put(Writer& w, const Slot& m) {
    w.u64(m.slot_number);
    w.u64(m.sim_time_ms);
    w.u64(m.tick);
    w.u8(static_cast<uint8_t>(m.phase));
    w.u32(m.attempt);
}
void put(Writer& w, const SlotDone& m) {
    w.u64(m.slot_number);
    w.u8(static_cast<uint8_t>(m.phase));
    w.u32(m.attempt);
    w.hash(m.head_hash);
    w.u32(m.pending_tx_count);
    w.hash(m.pending_digest);
}
void put(Writer& w, const SlotReport& m) {
    w.u64(m.slot_number);
    w.u32(m.sync_attempts);
    w.u8(m.pending_agreed);
    w.u8(m.heads_agree);
    w.hash(m.head_hash);
}
void put(Writer& w, const ConfirmLandmark& m) {
    w.u32(m.landmark_id);
}
void put(Writer&, const QueryLandmarks&) {}
void put(Writer& w, const LandmarkList& m) {
    w.u64(m.tick);
    w.u32(static_cast<uint32_t>(m.landmarks.size()));
    for (const auto& l : m.landmarks) {
        w.u32(l.landmark_id);
        w.u32(l.index);
        w.f64(l.x_m);
        w.f64(l.y_m);
        w.u64(l.placed_tick);
        w.u8(l.confirmed);
    }
}
void put(Writer& w, const LandmarkEvent& m) {
    w.u64(m.tick);
    w.u8(static_cast<uint8_t>(m.kind));
    w.u32(m.landmark_id);
    w.u32(m.index);
    w.f64(m.x_m);
    w.f64(m.y_m);
}
void put(Writer&, const Stop&) {}
void put(Writer& w, const ClientEvent& m) {
    w.u64(m.tick);
    w.u8(static_cast<uint8_t>(m.kind));
    w.u8(static_cast<uint8_t>(m.role));
    w.u32(m.id);
    w.str(m.reason);
}

// ---- payload readers ----
void get(Reader& r, Hello& m) {
    m.version = r.u16();
    m.role = r.enumeration<Role>(1, 3);
    m.flags = r.u8();
    m.id = r.u32();
    m.proof = r.short_bytes(kMaxProofBytes);
}
void get(Reader& r, Challenge& m) {
    m.version = r.u16();
    m.nonce = r.hash();
}
void get(Reader& r, Welcome& m) {
    m.version = r.u16();
    m.role = r.enumeration<Role>(1, 3);
    m.id = r.u32();
    m.robot_type = r.u8();
    if (m.robot_type > 2) r.set(ProtocolError::kBadValue);
    m.mode = r.u8();
    r.flag(m.mode);
    m.robot_count = r.u32();
    m.tick_rate_hz = r.u32();
    m.ticks_per_slot = r.u64();
    m.duration_ticks = r.u64();
    m.seed = r.u64();
    m.arena_width_m = r.f64();
    m.arena_height_m = r.f64();
    m.scenario_json = r.str();
}
void get(Reader& r, ErrorNotice& m) {
    m.code = static_cast<ErrorCode>(r.u16());
    m.message = r.str();
}
void get(Reader& r, RunEnded& m) {
    m.reason = r.enumeration<EndReason>(1, 5);
    m.tick = r.u64();
}
void get(Reader& r, SensorFrame& m) {
    m.tick = r.u64();
    m.odometry_linear_mps = r.f64();
    m.odometry_angular_radps = r.f64();
    m.position_x_m = r.f64();
    m.position_y_m = r.f64();
    m.position_yaw_rad = r.f64();
    m.flags = r.u8();
    if (m.flags & ~(kFrameInScrutable | kFrameCollided)) r.set(ProtocolError::kBadValue);
    const uint32_t n = r.count(21);
    m.landmarks.resize(n);
    for (auto& l : m.landmarks) {
        l.landmark_id = r.u32();
        l.dx_m = r.f64();
        l.dy_m = r.f64();
        l.scrutable = r.u8();
        r.flag(l.scrutable);
    }
}
void get(Reader& r, Command& m) {
    m.tick = r.u64();
    m.linear_mps = r.f64();
    m.angular_radps = r.f64();
}
void get(Reader& r, Slot& m) {
    m.slot_number = r.u64();
    m.sim_time_ms = r.u64();
    m.tick = r.u64();
    m.phase = r.enumeration<SlotPhase>(0, 1);
    m.attempt = r.u32();
}
void get(Reader& r, SlotDone& m) {
    m.slot_number = r.u64();
    m.phase = r.enumeration<SlotPhase>(0, 1);
    m.attempt = r.u32();
    m.head_hash = r.hash();
    m.pending_tx_count = r.u32();
    m.pending_digest = r.hash();
}
void get(Reader& r, SlotReport& m) {
    m.slot_number = r.u64();
    m.sync_attempts = r.u32();
    m.pending_agreed = r.u8();
    r.flag(m.pending_agreed);
    m.heads_agree = r.u8();
    r.flag(m.heads_agree);
    m.head_hash = r.hash();
}
void get(Reader& r, ConfirmLandmark& m) {
    m.landmark_id = r.u32();
}
void get(Reader&, QueryLandmarks&) {}
void get(Reader& r, LandmarkList& m) {
    m.tick = r.u64();
    const uint32_t n = r.count(33);
    m.landmarks.resize(n);
    for (auto& l : m.landmarks) {
        l.landmark_id = r.u32();
        l.index = r.u32();
        l.x_m = r.f64();
        l.y_m = r.f64();
        l.placed_tick = r.u64();
        l.confirmed = r.u8();
        r.flag(l.confirmed);
    }
}
void get(Reader& r, LandmarkEvent& m) {
    m.tick = r.u64();
    m.kind = r.enumeration<LandmarkEventKind>(1, 4);
    m.landmark_id = r.u32();
    m.index = r.u32();
    m.x_m = r.f64();
    m.y_m = r.f64();
}
void get(Reader&, Stop&) {}
void get(Reader& r, ClientEvent& m) {
    m.tick = r.u64();
    m.kind = r.enumeration<ClientEventKind>(1, 2);
    m.role = r.enumeration<Role>(1, 3);
    m.id = r.u32();
    m.reason = r.str();
}

template <class T>
void append_typed(bytes& out, const T& m) {
    const size_t start = out.size();
    out.append(kLengthPrefixBytes, 0);
    Writer w(out);
    w.u8(static_cast<uint8_t>(kTypeOf<T>));
    put(w, m);
    const uint32_t len = static_cast<uint32_t>(out.size() - start - kLengthPrefixBytes);
    for (size_t i = 0; i < kLengthPrefixBytes; ++i) out[start + i] = static_cast<uint8_t>(len >> (8 * i));
}

template <class T>
Result<Message, ProtocolError> decode_as(bytes_view payload) {
    Reader r(payload);
    T m;
    get(r, m);
    if (auto f = r.finish(); !f) return fail(f.error());
    return Message{std::move(m)};
}

}  // namespace

MessageType type_of(const Message& m) noexcept {
    return std::visit([](const auto& v) { return kTypeOf<std::decay_t<decltype(v)>>; }, m);
}

void append_frame(bytes& out, const Message& m) {
    std::visit([&](const auto& v) { append_typed(out, v); }, m);
}
void append_frame(bytes& out, const SensorFrame& m) {
    append_typed(out, m);
}
void append_frame(bytes& out, const Command& m) {
    append_typed(out, m);
}

bytes encode(const Message& m) {
    bytes out;
    append_frame(out, m);
    return out;
}

Result<Message, ProtocolError> decode(bytes_view body) {
    if (body.empty()) return fail(ProtocolError::kEmptyFrame);
    const bytes_view payload = body.substr(1);
    switch (static_cast<MessageType>(body[0])) {
        case MessageType::kHello:
            return decode_as<Hello>(payload);
        case MessageType::kWelcome:
            return decode_as<Welcome>(payload);
        case MessageType::kErrorNotice:
            return decode_as<ErrorNotice>(payload);
        case MessageType::kRunEnded:
            return decode_as<RunEnded>(payload);
        case MessageType::kChallenge:
            return decode_as<Challenge>(payload);
        case MessageType::kSensorFrame:
            return decode_as<SensorFrame>(payload);
        case MessageType::kCommand:
            return decode_as<Command>(payload);
        case MessageType::kSlot:
            return decode_as<Slot>(payload);
        case MessageType::kSlotDone:
            return decode_as<SlotDone>(payload);
        case MessageType::kSlotReport:
            return decode_as<SlotReport>(payload);
        case MessageType::kConfirmLandmark:
            return decode_as<ConfirmLandmark>(payload);
        case MessageType::kQueryLandmarks:
            return decode_as<QueryLandmarks>(payload);
        case MessageType::kLandmarkList:
            return decode_as<LandmarkList>(payload);
        case MessageType::kLandmarkEvent:
            return decode_as<LandmarkEvent>(payload);
        case MessageType::kStop:
            return decode_as<Stop>(payload);
        case MessageType::kClientEvent:
            return decode_as<ClientEvent>(payload);
    }
    return fail(ProtocolError::kUnknownType);
}

void FrameReader::feed(const uint8_t* data, size_t n) {
    // Drop consumed bytes once they dominate the buffer, keeping appends amortised O(1).
    if (pos_ > 0 && pos_ * 2 >= buf_.size()) {
        buf_.erase(0, pos_);
        pos_ = 0;
    }
    buf_.append(data, n);
}

Result<std::optional<bytes_view>, ProtocolError> FrameReader::next() {
    const size_t avail = buf_.size() - pos_;
    if (avail < kLengthPrefixBytes) return std::optional<bytes_view>{};
    uint32_t len = 0;
    for (size_t i = 0; i < kLengthPrefixBytes; ++i) len |= static_cast<uint32_t>(buf_[pos_ + i]) << (8 * i);
    if (len == 0) return fail(ProtocolError::kEmptyFrame);
    if (len > max_) return fail(ProtocolError::kFrameTooLarge);
    if (avail - kLengthPrefixBytes < len) return std::optional<bytes_view>{};
    const bytes_view body(buf_.data() + pos_ + kLengthPrefixBytes, len);
    pos_ += kLengthPrefixBytes + len;
    return std::optional<bytes_view>{body};
}

}  // namespace swarm::sim::protocol
