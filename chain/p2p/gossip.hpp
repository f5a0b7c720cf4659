#pragma once
/// Gossip over TCP (standalone Asio): handshake, transaction and block flooding with a seen-cache, range sync
/// of missing blocks, per-peer limits, and dropping of peers that break the protocol.
///
/// Threading: all networking and every call into ChainView and the log callback happen on the one thread that
/// runs the io_context given to Gossip::create(). Public methods are thread-safe: they post work to that
/// io_context (or read a mutex-protected snapshot) and return at once; only listen() does its socket set-up on
/// the calling thread. Blocks and transactions are opaque encoded bytes; ChainView decides what they mean.
///
/// Exceptions: Asio is used through its error_code overloads; exceptions thrown by ChainView or the log
/// callback are caught at the handler boundary, logged, and treated as an ignored message.

#include <asio.hpp>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chain/p2p/messages.hpp"
#include "chain/p2p/seen_cache.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::chain::p2p {

/// A connection's id, unique within one Gossip instance (never reused).
using PeerId = uint64_t;

/// The local chain's head as the handshake and sync logic need it.
struct ChainHead {
    uint64_t number = 0;
    Hash hash;
    uint256 total_difficulty;
};

/// What the chain did with a received block or transaction.
enum class Verdict : uint8_t {
    kAccepted,       ///< new and valid: relay it to the other peers
    kKnown,          ///< already had it, or not wanted now (e.g. a full pool): do not relay, no penalty
    kUnknownParent,  ///< a block whose ancestors are missing: range-sync from the sender
    kInvalid,        ///< provably invalid: a protocol violation, the sender is dropped
};

struct ImportVerdict {
    Verdict verdict = Verdict::kKnown;
    /// Why, for the log (required for kInvalid).
    std::string reason;
};

/// The gossip layer's view of the local chain and its entry points for received data. The node adapts its
/// Blockchain and Mempool to it. Every method is called on the io_context thread only.
class ChainView {
  public:
    virtual ~ChainView() = default;
    virtual ChainHead head() const = 0;
    virtual Hash genesis_hash() const = 0;
    virtual uint64_t chain_id() const = 0;
    /// Canonical encoded blocks numbered from, from + 1, ... (at most `count`, fewer past the head).
    virtual std::vector<bytes> blocks_by_range(uint64_t from, uint64_t count) const = 0;
    /// True when the block with this hash is stored (canonical or side chain).
    virtual bool has_block(const Hash& block_hash) const = 0;
    /// A block from `peer` (flooded or from a range response).
    virtual ImportVerdict on_block(bytes_view encoded_block, PeerId peer) = 0;
    /// A transaction from `peer`.
    virtual ImportVerdict on_transaction(bytes_view encoded_tx, PeerId peer) = 0;
};

enum class LogLevel : uint8_t { kDebug, kInfo, kWarn };

std::string_view to_string(LogLevel l) noexcept;

/// Where log lines go; called on the io_context thread. An empty function discards them.
using LogFn = std::function<void(LogLevel, std::string_view)>;

/// Limits and timings; every field has a documented default.
struct GossipConfig {
    /// Our id in Hello; all zeros means "draw a random one" at create().
    Hash node_id;
    /// Cap on a frame's length field (type byte + payload). Larger frames are a protocol violation.
    size_t max_frame_bytes = kDefaultMaxFrameBytes;
    /// Handshaken peers at most; further handshakes get Disconnect(kTooManyPeers).
    size_t max_peers = 16;
    /// Connections still in the handshake at most (further incoming connections are closed at once).
    size_t max_pending_handshakes = 16;
    /// Outstanding GetBlocks requests we keep per peer.
    size_t max_inflight_requests = 1;
    /// Blocks asked per GetBlocks (<= kMaxBlocksPerRequest).
    uint64_t blocks_per_request = kMaxBlocksPerRequest;
    /// Token bucket per peer: frames per second refilled, and the bucket size. Exhausting it is a violation.
    uint64_t frames_per_second = 2000;
    uint64_t frame_burst = 4000;
    /// Bytes queued for one peer's socket at most; a slower reader is dropped.
    size_t max_send_queue_bytes = 64 * 1024 * 1024;
    /// Hashes in the global seen-cache and in each peer's known-set.
    size_t seen_cache_size = 32768;
    size_t peer_known_size = 8192;
    /// Time for the remote Hello, and for a GetBlocks answer, before the peer is dropped.
    std::chrono::milliseconds handshake_timeout{5000};
    std::chrono::milliseconds request_timeout{10000};
    /// Outgoing connections to add_peer() targets retry after a failure or drop with exponential backoff.
    std::chrono::milliseconds reconnect_initial{100};
    std::chrono::milliseconds reconnect_max{5000};
    /// Period of the housekeeping timer (timeouts, redials, sync).
    std::chrono::milliseconds tick{50};
};

/// A peer as peers() reports it.
struct PeerInfo {
    PeerId id = 0;
    Hash node_id;
    std::string remote;  ///< "ip:port"
    bool outbound = false;
    uint64_t head_number = 0;
    uint256 total_difficulty;
    uint16_t listen_port = 0;
};

class Gossip : public std::enable_shared_from_this<Gossip> {
  public:
    /// A gossip node on `io`. `chain` must outlive the Gossip and every handler still queued on `io`; `io` must be
    /// run by exactly one thread. Starts the housekeeping timer; nothing listens or dials until asked.
    static std::shared_ptr<Gossip> create(asio::io_context& io, ChainView& chain, GossipConfig config = {},
                                          LogFn log = {});

    Gossip(const Gossip&) = delete;
    Gossip& operator=(const Gossip&) = delete;
    ~Gossip();

    /// Binds and listens on host:port (port 0 = ephemeral) and returns the bound port, or kBadAddress /
    /// kBindFailed. Accepting starts on the io_context thread. Thread-safe.
    Result<uint16_t, P2pError> listen(const std::string& host, uint16_t port);

    /// Keeps an outgoing connection to host:port (an IP address), redialing with backoff after failures and
    /// drops until stop() or remove_peer(). Adding a known target again is a no-op (or re-enables it after
    /// remove_peer()). Returns kBadAddress for a host that is not an IP address. Thread-safe.
    Result<void, P2pError> add_peer(const std::string& host, uint16_t port);

    /// Stops keeping host:port connected: forgets the add_peer() target (no more redials) and closes every
    /// session with that address, outbound or inbound (an inbound peer is matched by the listen port of its
    /// Hello). Returns kBadAddress for a host that is not an IP address; an unknown target is not an error.
    /// Thread-safe.
    Result<void, P2pError> remove_peer(const std::string& host, uint16_t port);

    /// Floods locally created transactions (each its canonical encoding) to every peer. Thread-safe.
    void broadcast_transactions(std::vector<bytes> encoded_txs);
    /// Floods a locally sealed (or imported) block with our current head. Thread-safe.
    void broadcast_block(bytes encoded_block);

    /// Handshaken peers (a snapshot, updated on the io_context thread). Thread-safe.
    std::vector<PeerInfo> peers() const;

    /// The node id in our Hello.
    const Hash& node_id() const noexcept { return config_.node_id; }

    /// Closes every connection, acceptor and pending dial and stops the timer (posted to the io_context), so
    /// that its run() returns once nothing else uses it. Peers see the connection close. Idempotent.
    /// Thread-safe.
    void stop();

  private:
    struct Session;
    struct DialTarget {
        asio::ip::tcp::endpoint endpoint;
        std::chrono::milliseconds backoff{0};
        std::chrono::steady_clock::time_point next_attempt{};
        bool connecting = false;
        bool removed = false;  ///< remove_peer(): never redialed again
        PeerId session = 0;    ///< 0 when not connected
    };
    using Clock = std::chrono::steady_clock;
    using SessionPtr = std::shared_ptr<Session>;

    Gossip(asio::io_context& io, ChainView& chain, GossipConfig config, LogFn log);

    void log(LogLevel level, const std::string& line);
    void schedule_tick();
    void on_tick();
    void accept(asio::ip::tcp::acceptor* acceptor);
    void dial(size_t target);
    void start_session(asio::ip::tcp::socket socket, bool outbound, std::optional<size_t> target);
    void read_header(const SessionPtr& s);
    void read_body(const SessionPtr& s);
    void handle(const SessionPtr& s, Message&& m);
    void handle_hello(const SessionPtr& s, const Hello& h);
    void handle_transactions(const SessionPtr& s, Transactions&& t);
    void handle_new_block(const SessionPtr& s, NewBlock&& b);
    void handle_get_blocks(const SessionPtr& s, const GetBlocks& g);
    void handle_blocks(const SessionPtr& s, Blocks&& b);
    void send(const SessionPtr& s, const Message& m);
    void send_frame(const SessionPtr& s, bytes frame);
    void write_next(const SessionPtr& s);
    /// Closes `s`; when `reason` is set, sends Disconnect(reason, detail) first. Logs `detail`.
    void drop(const SessionPtr& s, std::optional<DisconnectReason> reason, const std::string& detail,
              LogLevel level = LogLevel::kWarn);
    void violation(const SessionPtr& s, const std::string& detail);
    void relay_transactions(const std::vector<std::pair<Hash, bytes>>& txs, PeerId except);
    void relay_block(const Hash& h, const bytes& block, PeerId except);
    void maybe_sync();
    void request_blocks(const SessionPtr& s, uint64_t from);
    void update_snapshot();
    Hello our_hello();
    ImportVerdict guarded_block(bytes_view block, PeerId peer);
    ImportVerdict guarded_tx(bytes_view tx, PeerId peer);

    asio::io_context& io_;
    ChainView& chain_;
    GossipConfig config_;
    LogFn log_;
    asio::steady_timer timer_;
    bool stopped_ = false;
    std::atomic<uint16_t> listen_port_{0};
    PeerId next_id_ = 1;
    std::vector<std::unique_ptr<asio::ip::tcp::acceptor>> acceptors_;
    std::map<PeerId, SessionPtr> sessions_;
    /// Dropped sessions still flushing their Disconnect, with the time they are closed regardless.
    std::map<PeerId, std::pair<SessionPtr, Clock::time_point>> closing_;
    std::map<size_t, std::shared_ptr<asio::ip::tcp::socket>> dialing_;
    std::vector<DialTarget> targets_;
    SeenCache seen_;

    mutable std::mutex snapshot_mutex_;
    std::vector<PeerInfo> snapshot_;

    /// Local transactions waiting for the next flush (broadcast_transactions coalesces them into few frames).
    std::mutex outbox_mutex_;
    std::vector<bytes> outbox_;
    asio::steady_timer outbox_timer_;
};

}  // namespace swarm::chain::p2p
