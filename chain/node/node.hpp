#pragma once
/// One swarm chain node: the LevelDB datadir, the chain of a genesis file, the mempool, the gossip over TCP,
/// the JSON-RPC server on loopback, and a wall-clock Clique sealer, wired together.
///
/// Threads: one io thread runs the gossip and the sealing timer (every import happens there, so on_new_head
/// callbacks run there too); the RPC server runs its own threads and only touches the thread-safe Blockchain,
/// Mempool and Gossip::broadcast_transactions.
///
/// External clock (options.sim): a second thread speaks the swarm-sim clock role; see chain/node/README.md.
///
/// Sealing (EIP-225, wall clock): after every head change the node arms one timer for the next block. When it is
/// this signer's turn the block is sealed at parent.timestamp + period; out of turn it waits that long plus the
/// wiggle delay (clique::wiggle_delay_ms), and seals only if the head did not change meanwhile and the recents
/// rule allows it (build_block refuses with kSignedRecently otherwise, the same rule as clique::may_seal).
///
/// Exceptions: this library is an edge (files, JSON, sockets); create() catches everything and returns an Error.

#include <asio.hpp>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "chain/blockchain/blockchain.hpp"
#include "chain/mempool/mempool.hpp"
#include "chain/p2p/gossip.hpp"
#include "chain/rpc/dispatcher.hpp"
#include "chain/rpc/server.hpp"
#include "chain/storage/chain_store.hpp"
#include "simulator/protocol/client.hpp"
#include "vm/base/result.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::chain::node {

/// How much the node writes to stderr.
enum class LogLevel : uint8_t { kDebug, kInfo, kWarn, kError };

/// "debug", "info", "warn", "error"; nullopt for anything else.
std::optional<LogLevel> parse_log_level(std::string_view s) noexcept;

/// A peer address "host:port" (host an IP address).
struct PeerAddress {
    std::string host;
    uint16_t port = 0;
};

/// Parses "host:port,host:port,..." (an empty string is no peers). Fails naming the bad entry.
Result<std::vector<PeerAddress>> parse_peers(std::string_view list);

/// Reads a key file (see chain/node/README.md): either a JSON object {"privateKey": "0x<64 hex>"} or the 64 hex
/// digits alone (optional 0x, surrounding whitespace ignored). Fails naming the problem (unreadable file, bad
/// JSON, wrong length, not a valid secp256k1 secret).
Result<PrivateKey> load_key_file(const std::string& path);

/// Everything a node needs; every field has a documented default.
struct NodeOptions {
    /// LevelDB directory, created when missing. Required.
    std::string datadir;
    /// Genesis JSON file (chain/block/README.md). Required.
    std::string genesis_path;
    /// Key file; empty = a non-sealing node. Default empty.
    std::string key_path;
    /// Gossip listen address and port (0 = ephemeral). Default 127.0.0.1:0.
    std::string p2p_host = "127.0.0.1";
    uint16_t p2p_port = 0;
    /// Peers to keep connected. Default none.
    std::vector<PeerAddress> peers;
    /// RPC port on 127.0.0.1 (0 = ephemeral). Default 0.
    uint16_t rpc_port = 0;
    /// Lines below this level are not written. Default kInfo.
    LogLevel log_level = LogLevel::kInfo;
    /// Wall clock only: milliseconds between a head change and the in-turn seal (out-of-turn sealers add half
    /// of it plus the wiggle scaled to it), never earlier than the genesis period allows. 0 = seal at
    /// parent.timestamp + period. With a genesis period of 0 this gives sub-second blocks. Default 0.
    uint64_t block_interval_ms = 0;
    /// Serve admin_peers, admin_addPeer and admin_removePeer (geth's names; "ip:port" instead of an enode
    /// URL), e.g. to partition and heal a test network. Default false.
    bool admin_rpc = false;
    /// External (lockstep) clock: the swarm-sim address. When set, the node never seals by the wall clock: it
    /// connects as a `clock` client (simulator/protocol/PROTOCOL.md) and seals only in a slot's seal phase.
    /// Default none (wall clock).
    std::optional<PeerAddress> sim;
    /// External clock: how long a seal phase waits for the slot's block (from a peer) before answering with
    /// the head it has; when the in-turn signer is missing, the k-th signer after it seals out of turn after
    /// k * slot_timeout_ms / (N + 1). Default 10,000 ms.
    uint64_t slot_timeout_ms = 10'000;
};

/// A running node (see the file comment). Not copyable; the destructor stops it.
class Node {
  public:
    /// Opens the datadir, loads the genesis and the key, binds the gossip and RPC ports and starts the io thread
    /// and the sealer. Fails with an Error naming the problem (missing file, bad genesis, locked datadir, port in
    /// use, ...); nothing keeps running on failure.
    static Result<std::unique_ptr<Node>> start(const NodeOptions& options);

    ~Node();
    Node(const Node&) = delete;
    Node& operator=(const Node&) = delete;

    /// The bound RPC and gossip ports.
    uint16_t rpc_port() const noexcept;
    uint16_t p2p_port() const noexcept { return p2p_port_; }

    /// Stops the RPC server, the gossip and the io thread, then closes the database (every commit is already
    /// synced). Idempotent. Call from one thread (not from the io thread).
    void stop();

  private:
    class ChainAdapter;
    class SubmitterAdapter;
    class Accounts;

    explicit Node(NodeOptions options);
    Result<void> open();
    void log(LogLevel level, std::string_view line) const;
    void on_head(const Block& head, const std::vector<Block>& removed);
    /// Arms the sealing timer for the block after the current head. io thread only.
    void schedule_seal();
    void try_seal(const Hash& parent);
    void add_admin_methods();
    /// External clock: the clock-client loop (own thread) and its answer to one Slot.
    void run_clock();
    void answer_slot(sim::protocol::Client& client, const sim::protocol::Slot& slot);
    /// Runs `f` on the io thread and waits for it (false when the node is stopping). Clock thread only.
    bool on_io(const std::function<void()>& f);
    /// Waits until `pred()` holds (re-checked on every head change), the deadline passes or the node stops.
    bool wait_head(const std::function<bool(const Header&)>& pred, std::chrono::steady_clock::time_point deadline);

    NodeOptions options_;
    std::unique_ptr<ChainStore> store_;
    std::unique_ptr<Blockchain> chain_;
    std::unique_ptr<Mempool> pool_;
    std::unique_ptr<Accounts> accounts_;
    std::optional<PrivateKey> key_;
    uint64_t wiggle_seed_ = 0;

    asio::io_context io_;
    std::unique_ptr<asio::executor_work_guard<asio::io_context::executor_type>> work_;
    asio::steady_timer seal_timer_;
    std::unique_ptr<ChainAdapter> chain_view_;
    std::shared_ptr<p2p::Gossip> gossip_;
    std::unique_ptr<SubmitterAdapter> submitter_;
    std::unique_ptr<rpc::Dispatcher> dispatcher_;
    std::unique_ptr<rpc::RpcServer> rpc_;
    std::thread io_thread_;
    std::thread clock_thread_;
    std::mutex head_mutex_;
    std::condition_variable head_cv_;
    uint64_t head_changes_ = 0;
    /// External clock thread only: the head number reported in the last sync-phase answer.
    std::optional<uint64_t> sync_head_number_;
    uint16_t p2p_port_ = 0;
    std::atomic<bool> stopped_{false};
    std::atomic<uint64_t> sealed_{0};
    mutable std::mutex log_mutex_;
};

}  // namespace swarm::chain::node
