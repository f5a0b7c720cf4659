#include "chain/p2p/messages.hpp"

#include "vm/rlp/rlp.hpp"

namespace swarm::chain::p2p {

namespace {

constexpr size_t kMaxDisconnectMessage = 256;

P2pError from_rlp(rlp::RlpError e) noexcept {
    switch (e) {
        case rlp::RlpError::kExpectedString:
        case rlp::RlpError::kExpectedList:
        case rlp::RlpError::kWrongSize:
        case rlp::RlpError::kEndOfList:
        case rlp::RlpError::kTrailingBytes: return P2pError::kBadFields;
        case rlp::RlpError::kIntegerOverflow: return P2pError::kValueOutOfRange;
        default: return P2pError::kMalformedRlp;
    }
}

#define SWARM_P2P_TRY(var, expr)                               \
    auto var##_r = (expr);                                     \
    if (!var##_r) return fail(from_rlp(var##_r.error()));      \
    auto var = *var##_r

struct PayloadEncoder {
    bytes operator()(const Hello& h) const {
        rlp::Encoder e;
        e.begin_list()
            .add_uint(h.protocol_version)
            .add_uint(h.chain_id)
            .add_string(h.genesis_hash.view())
            .add_uint(h.head_number)
            .add_string(h.head_hash.view())
            .add_uint(h.total_difficulty)
            .add_string(h.node_id.view())
            .add_uint(uint64_t{h.listen_port})
            .end_list();
        return std::move(e).finish();
    }
    bytes operator()(const Disconnect& d) const {
        rlp::Encoder e;
        const std::string_view msg = std::string_view(d.message).substr(0, kMaxDisconnectMessage);
        e.begin_list().add_uint(uint64_t{static_cast<uint8_t>(d.reason)}).add_string(as_bytes(msg)).end_list();
        return std::move(e).finish();
    }
    bytes operator()(const Ping& p) const {
        rlp::Encoder e;
        e.begin_list().add_uint(p.nonce).end_list();
        return std::move(e).finish();
    }
    bytes operator()(const Pong& p) const {
        rlp::Encoder e;
        e.begin_list().add_uint(p.nonce).end_list();
        return std::move(e).finish();
    }
    static bytes list_of_strings(const std::vector<bytes>& items) {
        rlp::Encoder e;
        e.begin_list();
        for (const bytes& b : items) e.add_string(b);
        e.end_list();
        return std::move(e).finish();
    }
    bytes operator()(const Transactions& t) const { return list_of_strings(t.txs); }
    bytes operator()(const Blocks& b) const { return list_of_strings(b.blocks); }
    bytes operator()(const NewBlock& b) const {
        rlp::Encoder e;
        e.begin_list().add_string(b.block).add_uint(b.head_number).add_uint(b.total_difficulty).end_list();
        return std::move(e).finish();
    }
    bytes operator()(const GetBlocks& g) const {
        rlp::Encoder e;
        e.begin_list().add_uint(g.from).add_uint(g.count).end_list();
        return std::move(e).finish();
    }
};

Result<std::vector<bytes>, P2pError> decode_strings(rlp::Reader& r) noexcept {
    std::vector<bytes> out;
    while (!r.at_end()) {
        SWARM_P2P_TRY(s, r.read_string());
        out.emplace_back(s);
    }
    return out;
}

Result<Message, P2pError> decode_hello(rlp::Reader& r) noexcept {
    Hello h;
    SWARM_P2P_TRY(version, r.read_uint64());
    SWARM_P2P_TRY(chain_id, r.read_uint64());
    SWARM_P2P_TRY(genesis, r.read_hash());
    SWARM_P2P_TRY(number, r.read_uint64());
    SWARM_P2P_TRY(head, r.read_hash());
    SWARM_P2P_TRY(td, r.read_uint256());
    SWARM_P2P_TRY(node_id, r.read_hash());
    SWARM_P2P_TRY(port, r.read_uint64());
    if (auto f = r.finish(); !f) return fail(from_rlp(f.error()));
    if (port > 65535) return fail(P2pError::kValueOutOfRange);
    h.protocol_version = version;
    h.chain_id = chain_id;
    h.genesis_hash = genesis;
    h.head_number = number;
    h.head_hash = head;
    h.total_difficulty = td;
    h.node_id = node_id;
    h.listen_port = static_cast<uint16_t>(port);
    return h;
}

Result<void, P2pError> finish(const rlp::Reader& r) noexcept {
    if (auto f = r.finish(); !f) return fail(from_rlp(f.error()));
    return {};
}

Result<Message, P2pError> decode_payload(MessageType type, bytes_view payload) noexcept {
    if (auto v = rlp::validate(payload); !v) return fail(P2pError::kMalformedRlp);
    auto reader = rlp::Reader::open_list(payload);
    if (!reader) return fail(from_rlp(reader.error()));
    rlp::Reader& r = *reader;
    switch (type) {
        case MessageType::kHello: return decode_hello(r);
        case MessageType::kDisconnect: {
            SWARM_P2P_TRY(code, r.read_uint64());
            SWARM_P2P_TRY(msg, r.read_string());
            if (auto f = finish(r); !f) return fail(f.error());
            if (code > static_cast<uint64_t>(DisconnectReason::kRateLimited)) return fail(P2pError::kValueOutOfRange);
            if (msg.size() > kMaxDisconnectMessage) return fail(P2pError::kValueOutOfRange);
            return Disconnect{static_cast<DisconnectReason>(code),
                              std::string(reinterpret_cast<const char*>(msg.data()), msg.size())};
        }
        case MessageType::kPing:
        case MessageType::kPong: {
            SWARM_P2P_TRY(nonce, r.read_uint64());
            if (auto f = finish(r); !f) return fail(f.error());
            if (type == MessageType::kPing) return Ping{nonce};
            return Pong{nonce};
        }
        case MessageType::kTransactions: {
            auto list = decode_strings(r);
            if (!list) return fail(list.error());
            return Transactions{std::move(*list)};
        }
        case MessageType::kBlocks: {
            auto list = decode_strings(r);
            if (!list) return fail(list.error());
            if (list->size() > kMaxBlocksPerRequest) return fail(P2pError::kValueOutOfRange);
            return Blocks{std::move(*list)};
        }
        case MessageType::kNewBlock: {
            SWARM_P2P_TRY(block, r.read_string());
            SWARM_P2P_TRY(number, r.read_uint64());
            SWARM_P2P_TRY(td, r.read_uint256());
            if (auto f = finish(r); !f) return fail(f.error());
            return NewBlock{bytes(block), number, td};
        }
        case MessageType::kGetBlocks: {
            SWARM_P2P_TRY(from, r.read_uint64());
            SWARM_P2P_TRY(count, r.read_uint64());
            if (auto f = finish(r); !f) return fail(f.error());
            if (count == 0 || count > kMaxBlocksPerRequest) return fail(P2pError::kValueOutOfRange);
            return GetBlocks{from, count};
        }
    }
    return fail(P2pError::kUnknownType);
}

#undef SWARM_P2P_TRY

}  // namespace

std::string_view to_string(P2pError e) noexcept {
    switch (e) {
        case P2pError::kTruncated: return "truncated frame";
        case P2pError::kEmptyFrame: return "empty frame";
        case P2pError::kFrameTooLarge: return "oversized frame";
        case P2pError::kUnknownType: return "unknown message type";
        case P2pError::kMalformedRlp: return "malformed RLP payload";
        case P2pError::kBadFields: return "wrong message fields";
        case P2pError::kValueOutOfRange: return "value out of range";
        case P2pError::kTrailingBytes: return "trailing bytes after frame";
        case P2pError::kBindFailed: return "cannot bind listen address";
        case P2pError::kBadAddress: return "not an IP address";
    }
    return "unknown p2p error";
}

std::string_view to_string(MessageType t) noexcept {
    switch (t) {
        case MessageType::kHello: return "Hello";
        case MessageType::kDisconnect: return "Disconnect";
        case MessageType::kPing: return "Ping";
        case MessageType::kPong: return "Pong";
        case MessageType::kTransactions: return "Transactions";
        case MessageType::kNewBlock: return "NewBlock";
        case MessageType::kGetBlocks: return "GetBlocks";
        case MessageType::kBlocks: return "Blocks";
    }
    return "unknown";
}

std::string_view to_string(DisconnectReason r) noexcept {
    switch (r) {
        case DisconnectReason::kRequested: return "requested";
        case DisconnectReason::kProtocolViolation: return "protocol violation";
        case DisconnectReason::kIncompatibleVersion: return "incompatible protocol version";
        case DisconnectReason::kWrongChainId: return "wrong chain id";
        case DisconnectReason::kWrongGenesis: return "wrong genesis";
        case DisconnectReason::kTooManyPeers: return "too many peers";
        case DisconnectReason::kSelfConnection: return "connected to self";
        case DisconnectReason::kDuplicate: return "duplicate connection";
        case DisconnectReason::kTimeout: return "timeout";
        case DisconnectReason::kRateLimited: return "rate limited";
    }
    return "unknown";
}

MessageType type_of(const Message& m) noexcept { return static_cast<MessageType>(m.index()); }

bytes encode_payload(const Message& m) { return std::visit(PayloadEncoder{}, m); }

bytes encode_frame(const Message& m) {
    const bytes payload = encode_payload(m);
    const uint32_t len = static_cast<uint32_t>(payload.size() + 1);
    bytes out;
    out.reserve(kFrameHeaderSize + payload.size());
    out.push_back(static_cast<uint8_t>(len >> 24));
    out.push_back(static_cast<uint8_t>(len >> 16));
    out.push_back(static_cast<uint8_t>(len >> 8));
    out.push_back(static_cast<uint8_t>(len));
    out.push_back(static_cast<uint8_t>(type_of(m)));
    out += payload;
    return out;
}

Result<uint32_t, P2pError> parse_frame_length(bytes_view header, size_t max_frame_bytes) noexcept {
    if (header.size() < 4) return fail(P2pError::kTruncated);
    const uint32_t len = (uint32_t{header[0]} << 24) | (uint32_t{header[1]} << 16) | (uint32_t{header[2]} << 8) |
                         uint32_t{header[3]};
    if (len == 0) return fail(P2pError::kEmptyFrame);
    if (len > max_frame_bytes) return fail(P2pError::kFrameTooLarge);
    return len;
}

Result<Message, P2pError> decode_body(bytes_view body) noexcept {
    if (body.empty()) return fail(P2pError::kEmptyFrame);
    if (body[0] > static_cast<uint8_t>(MessageType::kBlocks)) return fail(P2pError::kUnknownType);
    return decode_payload(static_cast<MessageType>(body[0]), body.substr(1));
}

Result<Message, P2pError> decode_frame(bytes_view frame, size_t max_frame_bytes) noexcept {
    auto len = parse_frame_length(frame, max_frame_bytes);
    if (!len) return fail(len.error());
    if (frame.size() - 4 < *len) return fail(P2pError::kTruncated);
    if (frame.size() - 4 > *len) return fail(P2pError::kTrailingBytes);
    return decode_body(frame.substr(4));
}

}  // namespace swarm::chain::p2p
