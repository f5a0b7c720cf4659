#pragma once
/// One swarm chain node: the LevelDB datadir, the chain of a genesis file, the mempool, the gossip over TCP,
/// the JSON-RPC server on loopback, and a wall-clock Clique sealer, wired together.
///
/// Threads: one io thread runs the gossip and the sealing timer (every import happens there, so on_new_head
/// callbacks run there too); the RPC server runs its own threads and only touches the thread-safe Blockchain,
/// Mempool and Gossip::broadcast_transactions.
///
/// Sealing (EIP-225, wall clock): after every head change the node arms one timer for the next block. When it is
/// this signer's turn the block is sealed at parent.timestamp + period; out of turn it waits that long plus the
/// wiggle delay (clique::wiggle_delay_ms), and seals only if the head did not change meanwhile and the recents
/// rule allows it (build_block refuses with kSignedRecently otherwise, the same rule as clique::may_seal).
///
/// Exceptions: this library is an edge (files, JSON, sockets); create() catches everything and returns an Error.

#include <asio.hpp>

#include <atomic>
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
    uint16_t p2p_port_ = 0;
    std::atomic<bool> stopped_{false};
    std::atomic<uint64_t> sealed_{0};
    mutable std::mutex log_mutex_;
};

}  // namespace swarm::chain::node
