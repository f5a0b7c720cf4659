#include "chain/p2p/gossip.hpp"

#include <algorithm>
#include <array>
#include <exception>
#include <random>

#include "vm/crypto/keccak.hpp"

namespace swarm::chain::p2p {

using asio::ip::tcp;

namespace {

/// Token-bucket arithmetic is in thousandths of a frame so that refills of less than a frame add up.
constexpr uint64_t kMilli = 1000;
/// The lookback of the first fork search after a block with an unknown parent; doubled per retry.
constexpr uint64_t kInitialBackstep = 8;
/// How long a dropped peer gets to read its Disconnect before the socket is closed anyway.
constexpr std::chrono::milliseconds kDisconnectLinger{1000};
/// Room left in a frame for the Blocks/Transactions list header.
constexpr size_t kFrameSlack = 64;

std::string endpoint_string(const tcp::socket& s) {
    asio::error_code ec;
    const auto ep = s.remote_endpoint(ec);
    if (ec) return "?";
    return ep.address().to_string() + ":" + std::to_string(ep.port());
}

Hash random_node_id() {
    std::random_device rd;
    Hash h;
    for (auto& b : h.bytes) b = static_cast<uint8_t>(rd());
    return h;
}

std::string short_hex(const Hash& h) {
    return to_hex(bytes_view(h.bytes.data(), 4));
}

}  // namespace

std::string_view to_string(LogLevel l) noexcept {
    switch (l) {
        case LogLevel::kDebug:
            return "debug";
        case LogLevel::kInfo:
            return "info";
        case LogLevel::kWarn:
            return "warn";
    }
    return "unknown";
}

struct Gossip::Session {
    Session(PeerId id_, tcp::socket sock, bool outbound_, std::optional<size_t> target_, const GossipConfig& c)
        : id(id_),
          socket(std::move(sock)),
          outbound(outbound_),
          target(target_),
          remote(endpoint_string(socket)),
          known(c.peer_known_size),
          tokens(c.frame_burst * kMilli),
          refilled_at(Clock::now()),
          created(refilled_at) {}

    PeerId id;
    tcp::socket socket;
    bool outbound;
    std::optional<size_t> target;
    std::string remote;

    std::array<uint8_t, 4> header{};
    bytes body;
    std::deque<bytes> queue;
    size_t queued_bytes = 0;
    bool writing = false;
    bool closed = false;
    bool close_after_flush = false;

    bool handshaken = false;
    Hello hello;
    uint64_t head_number = 0;
    uint256 total_difficulty;
    /// The peer's head hash while it is the one from Hello (a NewBlock moves the head to an unknown hash).
    std::optional<Hash> head_hash;
    SeenCache known;

    uint64_t tokens;
    Clock::time_point refilled_at;
    Clock::time_point created;

    size_t inflight = 0;
    Clock::time_point request_deadline{};
    uint64_t requested_from = 0;
    uint64_t requested_count = 0;
    /// How far below our head the next request starts (0: right after it); grows while looking for a fork.
    uint64_t backstep = 0;
};

std::shared_ptr<Gossip> Gossip::create(asio::io_context& io, ChainView& chain, GossipConfig config, LogFn log) {
    if (config.node_id == Hash{}) config.node_id = random_node_id();
    config.blocks_per_request = std::clamp<uint64_t>(config.blocks_per_request, 1, kMaxBlocksPerRequest);
    config.max_inflight_requests = std::max<size_t>(config.max_inflight_requests, 1);
    std::shared_ptr<Gossip> g(new Gossip(io, chain, std::move(config), std::move(log)));
    asio::post(io, [g] { g->schedule_tick(); });
    return g;
}

Gossip::Gossip(asio::io_context& io, ChainView& chain, GossipConfig config, LogFn log)
    : io_(io),
      chain_(chain),
      config_(std::move(config)),
      log_(std::move(log)),
      timer_(io),
      seen_(config_.seen_cache_size),
      outbox_timer_(io) {}

Gossip::~Gossip() = default;

void Gossip::log(LogLevel level, const std::string& line) {
    if (!log_) return;
    try {
        log_(level, line);
    } catch (...) {
        // A failing log sink must not take the network down.
    }
}

// ---------------------------------------------------------------------------------------------------------
// Public, thread-safe entry points.

Result<uint16_t, P2pError> Gossip::listen(const std::string& host, uint16_t port) {
    asio::error_code ec;
    const auto addr = asio::ip::make_address(host, ec);
    if (ec) return fail(P2pError::kBadAddress);
    auto acceptor = std::make_unique<tcp::acceptor>(io_);
    const tcp::endpoint ep(addr, port);
    acceptor->open(ep.protocol(), ec);
    if (!ec) acceptor->set_option(tcp::acceptor::reuse_address(true), ec);
    if (!ec) acceptor->bind(ep, ec);
    if (!ec) acceptor->listen(asio::socket_base::max_listen_connections, ec);
    if (ec) {
        log(LogLevel::kWarn, "cannot listen on " + host + ":" + std::to_string(port) + ": " + ec.message());
        return fail(P2pError::kBindFailed);
    }
    const uint16_t bound = acceptor->local_endpoint(ec).port();
    if (ec) return fail(P2pError::kBindFailed);
    listen_port_.store(bound);
    asio::post(io_, [self = shared_from_this(), a = std::shared_ptr<tcp::acceptor>(std::move(acceptor))]() mutable {
        if (self->stopped_) return;
        self->acceptors_.push_back(std::make_unique<tcp::acceptor>(std::move(*a)));
        self->log(LogLevel::kInfo, "listening on port " + std::to_string(self->listen_port_.load()));
        self->accept(self->acceptors_.back().get());
    });
    return bound;
}

Result<void, P2pError> Gossip::add_peer(const std::string& host, uint16_t port) {
    asio::error_code ec;
    const auto addr = asio::ip::make_address(host, ec);
    if (ec) return fail(P2pError::kBadAddress);
    asio::post(io_, [self = shared_from_this(), ep = tcp::endpoint(addr, port)] {
        if (self->stopped_) return;
        for (size_t i = 0; i < self->targets_.size(); ++i) {
            DialTarget& existing = self->targets_[i];
            if (existing.endpoint != ep) continue;
            if (existing.removed) {
                existing.removed = false;
                existing.backoff = self->config_.reconnect_initial;
                if (!existing.connecting && existing.session == 0) self->dial(i);
            }
            return;
        }
        DialTarget t;
        t.endpoint = ep;
        t.backoff = self->config_.reconnect_initial;
        t.next_attempt = Clock::now();
        self->targets_.push_back(t);
        self->dial(self->targets_.size() - 1);
    });
    return {};
}

Result<void, P2pError> Gossip::remove_peer(const std::string& host, uint16_t port) {
    asio::error_code ec;
    const auto addr = asio::ip::make_address(host, ec);
    if (ec) return fail(P2pError::kBadAddress);
    asio::post(io_, [self = shared_from_this(), ep = tcp::endpoint(addr, port)] {
        if (self->stopped_) return;
        for (DialTarget& t : self->targets_) {
            if (t.endpoint != ep) continue;
            t.removed = true;
            if (auto it = self->dialing_.find(static_cast<size_t>(&t - self->targets_.data()));
                it != self->dialing_.end()) {
                asio::error_code ignored;
                it->second->close(ignored);
            }
        }
        std::vector<SessionPtr> matches;
        const std::string remote = ep.address().to_string() + ":" + std::to_string(ep.port());
        for (auto& [id, s] : self->sessions_) {
            const bool by_target = s->target && self->targets_[*s->target].endpoint == ep;
            const bool by_hello = s->handshaken && s->hello.listen_port == ep.port() &&
                                  s->remote.rfind(ep.address().to_string() + ":", 0) == 0;
            if (by_target || by_hello || s->remote == remote) matches.push_back(s);
        }
        for (const SessionPtr& s : matches)
            self->drop(s, DisconnectReason::kRequested, "peer removed locally", LogLevel::kInfo);
    });
    return {};
}

void Gossip::broadcast_transactions(std::vector<bytes> encoded_txs) {
    // Coalesce: transactions submitted within a few milliseconds leave in one Transactions frame per peer
    // (one frame per transaction exhausts the peers' frame-rate limit at a few thousand tx/s).
    bool first = false;
    {
        std::lock_guard lock(outbox_mutex_);
        first = outbox_.empty();
        for (bytes& tx : encoded_txs) outbox_.push_back(std::move(tx));
    }
    if (!first) return;
    asio::post(io_, [self = shared_from_this()] {
        self->outbox_timer_.expires_after(std::chrono::milliseconds(5));
        self->outbox_timer_.async_wait([self](const asio::error_code&) {
            std::vector<bytes> txs;
            {
                std::lock_guard lock(self->outbox_mutex_);
                txs.swap(self->outbox_);
            }
            if (self->stopped_) return;
            std::vector<std::pair<Hash, bytes>> fresh;
            for (bytes& tx : txs) {
                const Hash h = keccak256(tx);
                if (self->seen_.insert(h)) fresh.emplace_back(h, std::move(tx));
            }
            self->relay_transactions(fresh, 0);
        });
    });
}

void Gossip::broadcast_block(bytes encoded_block) {
    asio::post(io_, [self = shared_from_this(), block = std::move(encoded_block)] {
        if (self->stopped_) return;
        const Hash h = keccak256(block);
        self->seen_.insert(h);
        self->relay_block(h, block, 0);
    });
}

std::vector<PeerInfo> Gossip::peers() const {
    std::lock_guard lock(snapshot_mutex_);
    return snapshot_;
}

void Gossip::stop() {
    asio::post(io_, [self = shared_from_this()] {
        if (self->stopped_) return;
        self->stopped_ = true;
        asio::error_code ec;
        self->timer_.cancel();
        self->outbox_timer_.cancel();
        for (auto& a : self->acceptors_) a->close(ec);
        for (auto& [i, sock] : self->dialing_) sock->close(ec);
        for (auto& [id, s] : self->sessions_) {
            s->closed = true;
            s->socket.close(ec);
        }
        for (auto& [id, entry] : self->closing_) entry.first->socket.close(ec);
        self->sessions_.clear();
        self->closing_.clear();
        self->dialing_.clear();
        self->update_snapshot();
        self->log(LogLevel::kInfo, "stopped");
    });
}

// ---------------------------------------------------------------------------------------------------------
// io_context thread from here on.

void Gossip::schedule_tick() {
    if (stopped_) return;
    timer_.expires_after(config_.tick);
    timer_.async_wait([self = shared_from_this()](const asio::error_code& ec) {
        if (ec || self->stopped_) return;
        self->on_tick();
    });
}

void Gossip::on_tick() {
    const auto now = Clock::now();
    std::vector<SessionPtr> all;
    for (auto& [id, s] : sessions_) all.push_back(s);
    for (const SessionPtr& s : all) {
        if (!s->handshaken && now - s->created > config_.handshake_timeout) {
            drop(s, DisconnectReason::kTimeout, "no Hello within the handshake timeout");
        } else if (s->inflight > 0 && now > s->request_deadline) {
            drop(s, DisconnectReason::kTimeout, "GetBlocks not answered in time");
        }
    }
    for (auto it = closing_.begin(); it != closing_.end();) {
        if (now > it->second.second) {
            asio::error_code ec;
            it->second.first->socket.close(ec);
            it = closing_.erase(it);
        } else {
            ++it;
        }
    }
    for (size_t i = 0; i < targets_.size(); ++i) {
        const DialTarget& t = targets_[i];
        if (!t.removed && !t.connecting && t.session == 0 && now >= t.next_attempt) dial(i);
    }
    maybe_sync();
    schedule_tick();
}

void Gossip::accept(tcp::acceptor* acceptor) {
    acceptor->async_accept([self = shared_from_this(), acceptor](const asio::error_code& ec, tcp::socket socket) {
        if (self->stopped_) return;
        if (ec) {
            if (ec == asio::error::operation_aborted) return;
            self->log(LogLevel::kWarn, "accept failed: " + ec.message());
        } else {
            self->start_session(std::move(socket), false, std::nullopt);
        }
        self->accept(acceptor);
    });
}

void Gossip::dial(size_t target) {
    DialTarget& t = targets_[target];
    t.connecting = true;
    auto sock = std::make_shared<tcp::socket>(io_);
    dialing_[target] = sock;
    sock->async_connect(t.endpoint, [self = shared_from_this(), target, sock](const asio::error_code& ec) {
        self->dialing_.erase(target);
        if (self->stopped_) return;
        DialTarget& t = self->targets_[target];
        t.connecting = false;
        if (t.removed) return;
        if (ec) {
            self->log(LogLevel::kDebug, "dial " + t.endpoint.address().to_string() + ":" +
                                            std::to_string(t.endpoint.port()) + " failed: " + ec.message());
            t.next_attempt = Clock::now() + t.backoff;
            t.backoff = std::min(t.backoff * 2, self->config_.reconnect_max);
            return;
        }
        self->start_session(std::move(*sock), true, target);
    });
}

void Gossip::start_session(tcp::socket socket, bool outbound, std::optional<size_t> target) {
    asio::error_code ec;
    if (!outbound) {
        const size_t pending = static_cast<size_t>(
            std::count_if(sessions_.begin(), sessions_.end(), [](const auto& kv) { return !kv.second->handshaken; }));
        if (pending >= config_.max_pending_handshakes) {
            log(LogLevel::kWarn, "refusing " + endpoint_string(socket) + ": too many pending handshakes");
            socket.close(ec);
            return;
        }
    }
    socket.set_option(tcp::no_delay(true), ec);
    auto s = std::make_shared<Session>(next_id_++, std::move(socket), outbound, target, config_);
    sessions_[s->id] = s;
    if (target) targets_[*target].session = s->id;
    log(LogLevel::kDebug, "peer " + std::to_string(s->id) + " " + s->remote + (outbound ? " dialed" : " accepted"));
    send(s, our_hello());
    read_header(s);
}

void Gossip::read_header(const SessionPtr& s) {
    asio::async_read(
        s->socket, asio::buffer(s->header), [self = shared_from_this(), s](const asio::error_code& ec, size_t) {
            if (self->stopped_ || s->closed) return;
            if (ec) {
                self->drop(s, std::nullopt, "connection closed: " + ec.message(), LogLevel::kInfo);
                return;
            }
            auto len =
                parse_frame_length(bytes_view(s->header.data(), s->header.size()), self->config_.max_frame_bytes);
            if (!len) {
                const uint32_t raw = (uint32_t{s->header[0]} << 24) | (uint32_t{s->header[1]} << 16) |
                                     (uint32_t{s->header[2]} << 8) | uint32_t{s->header[3]};
                self->violation(s, std::string(to_string(len.error())) + " (length " + std::to_string(raw) + ", cap " +
                                       std::to_string(self->config_.max_frame_bytes) + ")");
                return;
            }
            s->body.resize(*len);
            self->read_body(s);
        });
}

void Gossip::read_body(const SessionPtr& s) {
    asio::async_read(s->socket, asio::buffer(s->body.data(), s->body.size()),
                     [self = shared_from_this(), s](const asio::error_code& ec, size_t) {
                         if (self->stopped_ || s->closed) return;
                         if (ec) {
                             self->drop(s, std::nullopt, "connection closed: " + ec.message(), LogLevel::kInfo);
                             return;
                         }
                         const auto now = Clock::now();
                         const auto elapsed_ms = static_cast<uint64_t>(
                             std::chrono::duration_cast<std::chrono::milliseconds>(now - s->refilled_at).count());
                         if (elapsed_ms > 0) {
                             s->tokens = std::min(s->tokens + elapsed_ms * self->config_.frames_per_second,
                                                  self->config_.frame_burst * kMilli);
                             s->refilled_at = now;
                         }
                         if (s->tokens < kMilli) {
                             self->drop(s, DisconnectReason::kRateLimited, "frame rate limit exceeded");
                             return;
                         }
                         s->tokens -= kMilli;
                         auto msg = decode_body(s->body);
                         if (!msg) {
                             const std::string type =
                                 s->body.empty() ? "?" : std::string(to_string(static_cast<MessageType>(s->body[0])));
                             self->violation(s, "garbage " + type + " frame: " + std::string(to_string(msg.error())));
                             return;
                         }
                         s->body = bytes{};
                         self->handle(s, std::move(*msg));
                         if (!s->closed && !self->stopped_) self->read_header(s);
                     });
}

void Gossip::handle(const SessionPtr& s, Message&& m) {
    if (auto* d = std::get_if<Disconnect>(&m)) {
        drop(s, std::nullopt, "peer disconnected: " + std::string(to_string(d->reason)) + ": " + d->message,
             LogLevel::kInfo);
        return;
    }
    if (auto* h = std::get_if<Hello>(&m)) {
        handle_hello(s, *h);
        return;
    }
    if (!s->handshaken) {
        violation(s, "message before handshake: " + std::string(to_string(type_of(m))));
        return;
    }
    switch (type_of(m)) {
        case MessageType::kPing:
            send(s, Pong{std::get<Ping>(m).nonce});
            break;
        case MessageType::kPong:
            break;
        case MessageType::kTransactions:
            handle_transactions(s, std::get<Transactions>(std::move(m)));
            break;
        case MessageType::kNewBlock:
            handle_new_block(s, std::get<NewBlock>(std::move(m)));
            break;
        case MessageType::kGetBlocks:
            handle_get_blocks(s, std::get<GetBlocks>(m));
            break;
        case MessageType::kBlocks:
            handle_blocks(s, std::get<Blocks>(std::move(m)));
            break;
        default:
            break;
    }
}

Hello Gossip::our_hello() {
    Hello h;
    const ChainHead head = chain_.head();
    h.chain_id = chain_.chain_id();
    h.genesis_hash = chain_.genesis_hash();
    h.head_number = head.number;
    h.head_hash = head.hash;
    h.total_difficulty = head.total_difficulty;
    h.node_id = config_.node_id;
    h.listen_port = listen_port_.load();
    return h;
}

void Gossip::handle_hello(const SessionPtr& s, const Hello& h) {
    if (s->handshaken) {
        violation(s, "second Hello");
        return;
    }
    if (h.protocol_version != kProtocolVersion) {
        drop(s, DisconnectReason::kIncompatibleVersion,
             "protocol version " + std::to_string(h.protocol_version) + ", ours " + std::to_string(kProtocolVersion));
        return;
    }
    const uint64_t chain_id = chain_.chain_id();
    if (h.chain_id != chain_id) {
        drop(s, DisconnectReason::kWrongChainId,
             "wrong chain id " + std::to_string(h.chain_id) + ", ours " + std::to_string(chain_id));
        return;
    }
    const Hash genesis = chain_.genesis_hash();
    if (h.genesis_hash != genesis) {
        drop(s, DisconnectReason::kWrongGenesis, "wrong genesis " + h.genesis_hash.hex() + ", ours " + genesis.hex());
        return;
    }
    if (h.node_id == config_.node_id) {
        drop(s, DisconnectReason::kSelfConnection, "connected to ourselves", LogLevel::kInfo);
        return;
    }
    size_t handshaken = 0;
    for (const auto& [id, other] : sessions_) {
        if (!other->handshaken) continue;
        ++handshaken;
        if (other->hello.node_id == h.node_id) {
            drop(s, DisconnectReason::kDuplicate,
                 "already connected to node " + short_hex(h.node_id) + " as peer " + std::to_string(id),
                 LogLevel::kInfo);
            return;
        }
    }
    if (handshaken >= config_.max_peers) {
        drop(s, DisconnectReason::kTooManyPeers, "peer limit " + std::to_string(config_.max_peers) + " reached",
             LogLevel::kInfo);
        return;
    }
    s->handshaken = true;
    s->hello = h;
    s->head_number = h.head_number;
    s->total_difficulty = h.total_difficulty;
    s->head_hash = h.head_hash;
    if (s->target) targets_[*s->target].backoff = config_.reconnect_initial;
    log(LogLevel::kInfo, "peer " + std::to_string(s->id) + " " + s->remote + " connected: node " +
                             short_hex(h.node_id) + ", head " + std::to_string(h.head_number));
    update_snapshot();
    maybe_sync();
}

ImportVerdict Gossip::guarded_block(bytes_view block, PeerId peer) {
    try {
        return chain_.on_block(block, peer);
    } catch (const std::exception& e) {
        log(LogLevel::kWarn, std::string("block handler failed: ") + e.what());
    } catch (...) {
        log(LogLevel::kWarn, "block handler failed");
    }
    return {Verdict::kKnown, "handler failed"};
}

ImportVerdict Gossip::guarded_tx(bytes_view tx, PeerId peer) {
    try {
        return chain_.on_transaction(tx, peer);
    } catch (const std::exception& e) {
        log(LogLevel::kWarn, std::string("transaction handler failed: ") + e.what());
    } catch (...) {
        log(LogLevel::kWarn, "transaction handler failed");
    }
    return {Verdict::kKnown, "handler failed"};
}

void Gossip::handle_transactions(const SessionPtr& s, Transactions&& t) {
    std::vector<std::pair<Hash, bytes>> fresh;
    for (bytes& tx : t.txs) {
        const Hash h = keccak256(tx);
        s->known.insert(h);
        if (!seen_.insert(h)) continue;
        const ImportVerdict v = guarded_tx(tx, s->id);
        if (v.verdict == Verdict::kInvalid) {
            violation(s, "invalid transaction: " + v.reason);
            return;
        }
        if (v.verdict == Verdict::kAccepted) fresh.emplace_back(h, std::move(tx));
    }
    relay_transactions(fresh, s->id);
}

void Gossip::relay_transactions(const std::vector<std::pair<Hash, bytes>>& txs, PeerId except) {
    if (txs.empty()) return;
    std::vector<SessionPtr> targets;
    for (auto& [id, s] : sessions_)
        if (s->handshaken && id != except) targets.push_back(s);
    for (const SessionPtr& s : targets) {
        Transactions batch;
        size_t batch_bytes = 0;
        for (const auto& [h, tx] : txs) {
            if (s->known.contains(h)) continue;
            if (!batch.txs.empty() && batch_bytes + tx.size() + kFrameSlack > config_.max_frame_bytes) {
                send(s, batch);
                batch.txs.clear();
                batch_bytes = 0;
            }
            s->known.insert(h);
            batch_bytes += tx.size() + 8;
            batch.txs.push_back(tx);
        }
        if (!batch.txs.empty()) send(s, batch);
    }
}

void Gossip::handle_new_block(const SessionPtr& s, NewBlock&& b) {
    const Hash h = keccak256(b.block);
    s->known.insert(h);
    if (b.head_number > s->head_number || b.total_difficulty > s->total_difficulty) {
        s->head_number = b.head_number;
        s->total_difficulty = b.total_difficulty;
        s->head_hash.reset();
        update_snapshot();
    }
    if (!seen_.insert(h)) return;
    const ImportVerdict v = guarded_block(b.block, s->id);
    switch (v.verdict) {
        case Verdict::kAccepted:
            relay_block(h, b.block, s->id);
            break;
        case Verdict::kKnown:
            break;
        case Verdict::kUnknownParent: {
            // Let a later flood of the same block be looked at again once its ancestors are here.
            seen_.erase(h);
            const ChainHead ours = chain_.head();
            if (s->head_number <= ours.number) s->backstep = std::max(s->backstep, kInitialBackstep);
            maybe_sync();
            break;
        }
        case Verdict::kInvalid:
            violation(s, "invalid block: " + v.reason);
            break;
    }
}

void Gossip::relay_block(const Hash& h, const bytes& block, PeerId except) {
    const ChainHead head = chain_.head();
    std::vector<SessionPtr> targets;
    for (auto& [id, s] : sessions_)
        if (s->handshaken && id != except && !s->known.contains(h)) targets.push_back(s);
    if (targets.empty()) return;
    const bytes frame = encode_frame(NewBlock{block, head.number, head.total_difficulty});
    for (const SessionPtr& s : targets) {
        s->known.insert(h);
        send_frame(s, frame);
    }
}

void Gossip::handle_get_blocks(const SessionPtr& s, const GetBlocks& g) {
    std::vector<bytes> found;
    try {
        found = chain_.blocks_by_range(g.from, g.count);
    } catch (const std::exception& e) {
        log(LogLevel::kWarn, std::string("blocks_by_range failed: ") + e.what());
    }
    Blocks reply;
    size_t total = 0;
    for (bytes& b : found) {
        if (reply.blocks.size() >= g.count) break;
        if (total + b.size() + kFrameSlack > config_.max_frame_bytes) break;
        total += b.size() + 8;
        reply.blocks.push_back(std::move(b));
    }
    send(s, reply);
}

void Gossip::handle_blocks(const SessionPtr& s, Blocks&& b) {
    if (s->inflight == 0) {
        violation(s, "unsolicited Blocks");
        return;
    }
    --s->inflight;
    if (b.blocks.size() > s->requested_count) {
        violation(s, "Blocks answer with " + std::to_string(b.blocks.size()) + " blocks, asked " +
                         std::to_string(s->requested_count));
        return;
    }
    bool progress = false;
    bool unknown_parent = false;
    const bytes* last_accepted = nullptr;
    Hash last_hash;
    for (const bytes& block : b.blocks) {
        const Hash h = keccak256(block);
        s->known.insert(h);
        seen_.insert(h);
        const ImportVerdict v = guarded_block(block, s->id);
        if (v.verdict == Verdict::kAccepted) {
            progress = true;
            last_accepted = &block;
            last_hash = h;
        } else if (v.verdict == Verdict::kUnknownParent) {
            unknown_parent = true;
            break;
        } else if (v.verdict == Verdict::kInvalid) {
            violation(s, "invalid block in range answer: " + v.reason);
            return;
        }
    }
    const ChainHead ours = chain_.head();
    if (unknown_parent && !progress) {
        if (s->requested_from <= 1) {
            violation(s, "range answer does not connect to our genesis");
            return;
        }
        // Our head is on another branch than the peer's: look further back for the common ancestor.
        s->backstep = s->backstep == 0 ? kInitialBackstep : std::min(s->backstep * 2, ours.number + 1);
    } else if (!progress) {
        // Nothing new: the peer has no more than we do, whatever it announced.
        s->backstep = 0;
        s->head_number = std::min(s->head_number, ours.number);
        s->total_difficulty = std::min(s->total_difficulty, ours.total_difficulty);
        s->head_hash.reset();
    } else {
        s->backstep = 0;
    }
    // Announce the newest synced block so that peers behind us notice and sync from us in turn (the blocks of
    // a range answer are not flooded one by one).
    if (last_accepted) relay_block(last_hash, *last_accepted, s->id);
    log(LogLevel::kDebug, "peer " + std::to_string(s->id) + " sent " + std::to_string(b.blocks.size()) +
                              " blocks from " + std::to_string(s->requested_from) + ", head now " +
                              std::to_string(ours.number));
    maybe_sync();
}

void Gossip::maybe_sync() {
    if (stopped_) return;
    SessionPtr best;
    for (auto& [id, s] : sessions_) {
        if (s->inflight > 0) return;  // one range request at a time keeps imports in order
    }
    const ChainHead ours = chain_.head();
    for (auto& [id, s] : sessions_) {
        if (!s->handshaken || s->closed) continue;
        // Fork choice is by total difficulty first (EIP-3436), so a peer whose unknown head is not longer can
        // still hold the better branch: after a partition two halves may end at equal difficulty, and the lower
        // number wins the tie. Fetch such a head too, or the halves never learn of each other's branch.
        const bool unknown = !(s->head_hash && chain_.has_block(*s->head_hash));
        const bool ahead = unknown && (s->head_number > ours.number || s->total_difficulty > ours.total_difficulty ||
                                       (s->head_hash && s->total_difficulty == ours.total_difficulty));
        if (!ahead && s->backstep == 0) continue;
        if (!best || s->total_difficulty > best->total_difficulty ||
            (s->total_difficulty == best->total_difficulty && s->head_number > best->head_number))
            best = s;
    }
    if (!best) return;
    // A peer head at or below ours: start at its number (its parent may be our common ancestor).
    const uint64_t next = std::max<uint64_t>(1, std::min(ours.number + 1, best->head_number));
    const uint64_t from = next > best->backstep ? next - best->backstep : 1;
    request_blocks(best, std::max<uint64_t>(from, 1));
}

void Gossip::request_blocks(const SessionPtr& s, uint64_t from) {
    const uint64_t wanted = s->head_number >= from ? s->head_number - from + 1 : 1;
    const uint64_t count = std::clamp<uint64_t>(wanted, 1, config_.blocks_per_request);
    s->inflight++;
    s->requested_from = from;
    s->requested_count = count;
    s->request_deadline = Clock::now() + config_.request_timeout;
    send(s, GetBlocks{from, count});
}

void Gossip::send(const SessionPtr& s, const Message& m) {
    send_frame(s, encode_frame(m));
}

void Gossip::send_frame(const SessionPtr& s, bytes frame) {
    if (s->closed) return;
    if (s->queued_bytes + frame.size() > config_.max_send_queue_bytes) {
        drop(s, std::nullopt, "send queue overflow (peer reads too slowly)");
        return;
    }
    s->queued_bytes += frame.size();
    s->queue.push_back(std::move(frame));
    if (!s->writing) write_next(s);
}

void Gossip::write_next(const SessionPtr& s) {
    if (s->queue.empty()) {
        if (s->close_after_flush) {
            asio::error_code ec;
            s->socket.shutdown(tcp::socket::shutdown_both, ec);
            s->socket.close(ec);
            closing_.erase(s->id);
        }
        return;
    }
    s->writing = true;
    asio::async_write(s->socket, asio::buffer(s->queue.front()),
                      [self = shared_from_this(), s](const asio::error_code& ec, size_t) {
                          s->writing = false;
                          if (self->stopped_) return;
                          if (ec) {
                              asio::error_code ignored;
                              s->socket.close(ignored);
                              self->closing_.erase(s->id);
                              if (!s->closed) self->drop(s, std::nullopt, "write failed: " + ec.message());
                              return;
                          }
                          s->queued_bytes -= s->queue.front().size();
                          s->queue.pop_front();
                          self->write_next(s);
                      });
}

void Gossip::violation(const SessionPtr& s, const std::string& detail) {
    drop(s, DisconnectReason::kProtocolViolation, "protocol violation: " + detail);
}

void Gossip::drop(const SessionPtr& s, std::optional<DisconnectReason> reason, const std::string& detail,
                  LogLevel level) {
    if (s->closed) return;
    s->closed = true;
    log(level, "peer " + std::to_string(s->id) + " " + s->remote + " dropped: " + detail);
    sessions_.erase(s->id);
    if (s->target) {
        DialTarget& t = targets_[*s->target];
        t.session = 0;
        t.next_attempt = Clock::now() + t.backoff;
        t.backoff = std::min(t.backoff * 2, config_.reconnect_max);
    }
    asio::error_code ec;
    if (reason) {
        // Pending frames are dropped: only the Disconnect is still worth sending.
        while (s->queue.size() > (s->writing ? 1u : 0u)) s->queue.pop_back();
        s->queue.push_back(encode_frame(Disconnect{*reason, detail}));
        s->close_after_flush = true;
        closing_[s->id] = {s, Clock::now() + kDisconnectLinger};
        if (!s->writing) write_next(s);
    } else {
        s->socket.close(ec);
    }
    if (s->handshaken) update_snapshot();
    maybe_sync();
}

void Gossip::update_snapshot() {
    std::vector<PeerInfo> out;
    for (const auto& [id, s] : sessions_) {
        if (!s->handshaken) continue;
        PeerInfo p;
        p.id = id;
        p.node_id = s->hello.node_id;
        p.remote = s->remote;
        p.outbound = s->outbound;
        p.head_number = s->head_number;
        p.total_difficulty = s->total_difficulty;
        p.listen_port = s->hello.listen_port;
        out.push_back(std::move(p));
    }
    std::lock_guard lock(snapshot_mutex_);
    snapshot_ = std::move(out);
}

}  // namespace swarm::chain::p2p
