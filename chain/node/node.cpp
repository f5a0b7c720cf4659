#include "chain/node/node.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <future>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "chain/block/block.hpp"
#include "chain/block/genesis.hpp"
#include "chain/types/transaction.hpp"
#include "simulator/protocol/messages.hpp"
#include "vm/base/bytes.hpp"

namespace swarm::chain::node {
namespace {

std::string_view level_name(LogLevel l) noexcept {
    switch (l) {
        case LogLevel::kDebug:
            return "debug";
        case LogLevel::kInfo:
            return "info";
        case LogLevel::kWarn:
            return "warn";
        case LogLevel::kError:
            return "error";
    }
    return "?";
}

Result<std::string> read_file(const std::string& path, std::string_view what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail_msg("cannot read " + std::string(what) + " file '" + path + "'");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string trim(std::string_view s) {
    size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
    return std::string(s.substr(b, e - b));
}

uint64_t now_ms() {
    return static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
}

}  // namespace

std::optional<LogLevel> parse_log_level(std::string_view s) noexcept {
    if (s == "debug") return LogLevel::kDebug;
    if (s == "info") return LogLevel::kInfo;
    if (s == "warn") return LogLevel::kWarn;
    if (s == "error") return LogLevel::kError;
    return std::nullopt;
}

Result<std::vector<PeerAddress>> parse_peers(std::string_view list) {
    std::vector<PeerAddress> out;
    size_t pos = 0;
    while (pos <= list.size()) {
        size_t comma = list.find(',', pos);
        if (comma == std::string_view::npos) comma = list.size();
        std::string entry = trim(list.substr(pos, comma - pos));
        pos = comma + 1;
        if (entry.empty()) continue;
        size_t colon = entry.rfind(':');
        if (colon == std::string::npos || colon == 0 || colon + 1 == entry.size())
            return fail_msg("bad peer '" + entry + "': expected host:port");
        unsigned port = 0;
        std::string_view p(entry.data() + colon + 1, entry.size() - colon - 1);
        auto [ptr, ec] = std::from_chars(p.data(), p.data() + p.size(), port);
        if (ec != std::errc{} || ptr != p.data() + p.size() || port == 0 || port > 65535)
            return fail_msg("bad peer '" + entry + "': port must be 1..65535");
        out.push_back(PeerAddress{entry.substr(0, colon), static_cast<uint16_t>(port)});
    }
    return out;
}

Result<PrivateKey> load_key_file(const std::string& path) {
    auto text = read_file(path, "key");
    if (!text) return fail(text.error());
    std::string hex = trim(*text);
    if (!hex.empty() && hex.front() == '{') {
        try {
            auto j = nlohmann::json::parse(hex);
            if (!j.contains("privateKey") || !j["privateKey"].is_string())
                return fail_msg("key file '" + path + "': missing string field \"privateKey\"");
            hex = trim(j["privateKey"].get<std::string>());
        } catch (const std::exception& e) {
            return fail_msg("key file '" + path + "': bad JSON: " + e.what());
        }
    }
    if (hex.size() >= 2 && hex[0] == '0' && (hex[1] == 'x' || hex[1] == 'X')) hex = hex.substr(2);
    if (hex.size() != 64) return fail_msg("key file '" + path + "': the private key must be 32 bytes (64 hex digits)");
    auto raw = from_hex(hex);
    if (!raw) return fail_msg("key file '" + path + "': the private key is not hex");
    auto key = PrivateKey::from_bytes(*raw);
    if (!key) return fail_msg("key file '" + path + "': not a valid secp256k1 private key");
    return *key;
}

/// The head state's nonces and balances for the mempool.
class Node::Accounts final : public AccountSource {
  public:
    explicit Accounts(const Blockchain& chain) : chain_(chain) {}
    uint64_t nonce(const Address& a) const override { return chain_.nonce(a); }
    uint256 balance(const Address& a) const override { return chain_.balance(a); }

  private:
    const Blockchain& chain_;
};

/// Blockchain + Mempool as the gossip sees them. io thread only (as p2p::ChainView requires).
class Node::ChainAdapter final : public p2p::ChainView {
  public:
    explicit ChainAdapter(Node& node) : node_(node) {}

    p2p::ChainHead head() const override {
        Header h = node_.chain_->head();
        Hash hash = h.hash();
        return p2p::ChainHead{h.number, hash, node_.chain_->total_difficulty(hash).value_or(uint256{})};
    }
    Hash genesis_hash() const override { return node_.chain_->genesis_hash(); }
    uint64_t chain_id() const override { return node_.chain_->config().chain_id; }
    std::vector<bytes> blocks_by_range(uint64_t from, uint64_t count) const override {
        std::vector<bytes> out;
        for (const Block& b : node_.chain_->blocks_by_range(from, count)) out.push_back(encode_block(b));
        return out;
    }
    bool has_block(const Hash& h) const override { return node_.chain_->has_block(h); }

    p2p::ImportVerdict on_block(bytes_view encoded, p2p::PeerId peer) override {
        auto block = decode_block(encoded);
        if (!block) return {p2p::Verdict::kInvalid, "block does not decode"};
        auto r = node_.chain_->import_block(*block);
        if (!r) {
            switch (r.error().error) {
                case ImportError::kUnknownParent:
                    return {p2p::Verdict::kUnknownParent, "unknown parent"};
                // Not the peer's fault: our state window or our disk.
                case ImportError::kStateUnavailable:
                case ImportError::kStorage: {
                    std::string why = to_string(r.error());
                    node_.log(LogLevel::kWarn,
                              "block " + std::to_string(block->header.number) + " not imported: " + why);
                    return {p2p::Verdict::kKnown, why};
                }
                default:
                    return {p2p::Verdict::kInvalid, to_string(r.error())};
            }
        }
        if (r->status == ImportStatus::kAlreadyKnown) return {p2p::Verdict::kKnown, "known"};
        node_.log(LogLevel::kDebug, "imported block " + std::to_string(block->header.number) + " " + r->new_head.hex() +
                                        " from peer " + std::to_string(peer));
        return {p2p::Verdict::kAccepted, ""};
    }

    p2p::ImportVerdict on_transaction(bytes_view encoded, p2p::PeerId) override {
        auto tx = decode_transaction(encoded);
        if (!tx) return {p2p::Verdict::kInvalid, std::string("transaction: ") + std::string(to_string(tx.error()))};
        auto r = node_.pool_->add(*tx, *node_.accounts_);
        if (!r) {
            switch (r.error()) {
                case MempoolError::kBadSignature:
                case MempoolError::kWrongChainId:
                case MempoolError::kInvalid:
                case MempoolError::kOversized:
                    return {p2p::Verdict::kInvalid, std::string(to_string(r.error()))};
                // Depends on what this node saw first (nonces, pool size): no penalty, no relay.
                default:
                    return {p2p::Verdict::kKnown, std::string(to_string(r.error()))};
            }
        }
        if (*r == AddOutcome::kAlreadyKnown) return {p2p::Verdict::kKnown, "known"};
        return {p2p::Verdict::kAccepted, ""};
    }

  private:
    Node& node_;
};

/// eth_sendRawTransaction -> mempool, flooding accepted transactions. Thread-safe (Mempool and Gossip are).
class Node::SubmitterAdapter final : public rpc::TxSubmitter {
  public:
    explicit SubmitterAdapter(Node& node) : node_(node) {}

    Result<Hash, std::string> submit(const Transaction& tx, bytes_view raw) override {
        auto r = node_.pool_->add(tx, *node_.accounts_);
        if (!r) return fail(std::string(to_string(r.error())));
        Hash h = transaction_hash(tx);
        if (*r != AddOutcome::kAlreadyKnown) {
            node_.log(LogLevel::kDebug, "accepted transaction " + h.hex());
            node_.gossip_->broadcast_transactions({bytes(raw)});
        }
        return h;
    }
    size_t pending_count() const override { return node_.pool_->pending_count(); }
    std::optional<uint64_t> pending_nonce(const Address& sender) const override {
        // The pool knows each transaction's sender: no recovery over the whole pending set per call.
        return node_.pool_->pending_nonce(sender);
    }

  private:
    Node& node_;
};

Node::Node(NodeOptions options) : options_(std::move(options)), seal_timer_(io_) {}

Node::~Node() {
    stop();
}

uint16_t Node::rpc_port() const noexcept {
    return rpc_ ? rpc_->port() : 0;
}

void Node::log(LogLevel level, std::string_view line) const {
    if (level < options_.log_level) return;
    std::lock_guard lock(log_mutex_);
    // One write per line: stdout and stderr often share a log file, and the launcher reads the port lines of
    // stdout from it, so a line must never be split by another stream's output.
    std::string text;
    text.reserve(line.size() + 8);
    text.append(level_name(level)).append(": ").append(line).push_back('\n');
    std::cerr.write(text.data(), static_cast<std::streamsize>(text.size()));
    std::cerr.flush();
}

Result<std::unique_ptr<Node>> Node::start(const NodeOptions& options) {
    std::unique_ptr<Node> node(new Node(options));
    try {
        auto r = node->open();
        if (!r) {
            node->stop();
            return fail(r.error());
        }
    } catch (const std::exception& e) {
        node->stop();
        return fail_msg(std::string("start failed: ") + e.what());
    }
    return node;
}

Result<void> Node::open() {
    if (options_.datadir.empty()) return fail_msg("--datadir is required");
    if (options_.genesis_path.empty()) return fail_msg("--genesis is required");

    auto text = read_file(options_.genesis_path, "genesis");
    if (!text) return fail(text.error());
    auto genesis = parse_genesis(*text);
    if (!genesis) return fail_msg("genesis file '" + options_.genesis_path + "': " + genesis.error().message);

    if (!options_.key_path.empty()) {
        auto key = load_key_file(options_.key_path);
        if (!key) return fail(key.error());
        key_ = *key;
        Address a = key_->address();
        // Seeds the wiggle delay: distinct per signer, reproducible across runs.
        for (size_t i = 0; i < 8; ++i) wiggle_seed_ = (wiggle_seed_ << 8) | a.bytes[i];
    }

    auto store = ChainStore::open(options_.datadir);
    if (!store) return fail_msg("datadir '" + options_.datadir + "': " + std::string(to_string(store.error())));
    store_ = std::move(*store);
    auto chain = Blockchain::open(*genesis, store_.get());
    if (!chain) return fail_msg("datadir '" + options_.datadir + "': " + chain.error().message);
    chain_ = std::move(*chain);

    if (key_ && !chain_->signers().contains(key_->address()))
        log(LogLevel::kWarn, "key " + key_->address().hex() + " is not a signer of this chain: not sealing");

    MempoolConfig pool_config;
    pool_config.chain_id = chain_->config().chain_id;
    pool_config.block_gas_limit = genesis->gas_limit;
    pool_ = std::make_unique<Mempool>(pool_config);
    accounts_ = std::make_unique<Accounts>(*chain_);

    chain_view_ = std::make_unique<ChainAdapter>(*this);
    gossip_ =
        p2p::Gossip::create(io_, *chain_view_, p2p::GossipConfig{}, [this](p2p::LogLevel l, std::string_view line) {
            LogLevel level = l == p2p::LogLevel::kDebug  ? LogLevel::kDebug
                             : l == p2p::LogLevel::kInfo ? LogLevel::kInfo
                                                         : LogLevel::kWarn;
            log(level, std::string("p2p: ") + std::string(line));
        });
    auto port = gossip_->listen(options_.p2p_host, options_.p2p_port);
    if (!port)
        return fail_msg("p2p listen on " + options_.p2p_host + ":" + std::to_string(options_.p2p_port) + ": " +
                        std::string(to_string(port.error())));
    p2p_port_ = *port;
    for (const PeerAddress& p : options_.peers) {
        auto r = gossip_->add_peer(p.host, p.port);
        if (!r)
            return fail_msg("peer " + p.host + ":" + std::to_string(p.port) + ": " + std::string(to_string(r.error())));
    }

    chain_->on_new_head([this](const Block& head, const std::vector<Block>& removed) { on_head(head, removed); });

    submitter_ = std::make_unique<SubmitterAdapter>(*this);
    dispatcher_ = std::make_unique<rpc::Dispatcher>(*chain_, submitter_.get());
    dispatcher_->set_peer_count([g = gossip_] { return g->peers().size(); });
    if (options_.admin_rpc) add_admin_methods();
    rpc::RpcServerOptions rpc_options;
    rpc_options.port = options_.rpc_port;
    rpc_ = std::make_unique<rpc::RpcServer>(*dispatcher_, rpc_options);
    auto started = rpc_->start();
    if (!started)
        return fail_msg("rpc on 127.0.0.1:" + std::to_string(options_.rpc_port) + ": " + started.error().message);

    work_ = std::make_unique<asio::executor_work_guard<asio::io_context::executor_type>>(io_.get_executor());
    asio::post(io_, [this] { schedule_seal(); });
    io_thread_ = std::thread([this] {
        for (;;) {
            try {
                io_.run();
                return;
            } catch (const std::exception& e) {
                log(LogLevel::kError, std::string("io thread: ") + e.what());
            }
        }
    });
    Header head = chain_->head();
    log(LogLevel::kInfo,
        "head " + std::to_string(head.number) + " " + head.hash().hex() + ", signer " +
            (key_ ? key_->address().hex() : std::string("none")) +
            (options_.sim ? ", clock external " + options_.sim->host + ":" + std::to_string(options_.sim->port)
                          : std::string(", clock wall")));
    if (options_.sim) clock_thread_ = std::thread([this] { run_clock(); });
    return {};
}

void Node::stop() {
    if (stopped_.exchange(true)) return;
    head_cv_.notify_all();
    if (clock_thread_.joinable()) clock_thread_.join();
    if (rpc_) rpc_->stop();
    if (gossip_) gossip_->stop();
    asio::post(io_, [this] { seal_timer_.cancel(); });
    work_.reset();
    if (io_thread_.joinable()) {
        // Gossip::stop() closes every socket and timer; give the posted work a moment, then force.
        auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (!io_.stopped() && std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        io_.stop();
        io_thread_.join();
    }
    rpc_.reset();
    dispatcher_.reset();
    gossip_.reset();
    chain_.reset();
    // Every commit was written with sync; closing the store releases the LevelDB lock.
    store_.reset();
    if (sealed_ > 0) log(LogLevel::kInfo, "stopped after sealing " + std::to_string(sealed_.load()) + " blocks");
}

void Node::on_head(const Block& head, const std::vector<Block>& removed) {
    pool_->remove_included(head.transactions);
    std::vector<bytes> readmitted;
    for (const Block& b : removed) {
        pool_->reinject(b.transactions, *accounts_);
        // Flood them again: the peers that followed the winning branch may never have seen them.
        for (const Transaction& tx : b.transactions)
            if (pool_->contains(transaction_hash(tx))) readmitted.push_back(encode_transaction(tx));
    }
    if (!readmitted.empty()) gossip_->broadcast_transactions(std::move(readmitted));
    {
        std::lock_guard lock(head_mutex_);
        ++head_changes_;
    }
    head_cv_.notify_all();
    log(LogLevel::kInfo,
        "head " + std::to_string(head.header.number) + " " + head.hash().hex() + " txs " +
            std::to_string(head.transactions.size()) +
            (removed.empty() ? std::string() : " (reorg, " + std::to_string(removed.size()) + " removed)"));
    asio::post(io_, [this] { schedule_seal(); });
}

void Node::schedule_seal() {
    if (stopped_ || options_.sim || !key_ || !chain_->signers().contains(key_->address())) return;
    Header parent = chain_->head();
    Hash parent_hash = parent.hash();
    uint64_t number = parent.number + 1;
    uint64_t at_ms = (parent.timestamp + chain_->config().clique.period) * 1000;
    bool in_turn = chain_->signers().in_turn(number, key_->address());
    uint64_t wiggle = in_turn ? 0 : clique::wiggle_delay_ms(wiggle_seed_, number, chain_->signers().size());
    uint64_t now = now_ms();
    uint64_t delay = 0;
    if (options_.block_interval_ms > 0) {
        const uint64_t interval = options_.block_interval_ms;
        // The wiggle is defined for second-scale periods (EIP-225: up to (N/2+1) * 500 ms); scale it to the
        // interval so that out-of-turn sealers still back off behind the in-turn one.
        delay = interval + (in_turn ? 0 : interval / 2 + wiggle * interval / 1000);
        if (at_ms > now) delay = std::max(delay, at_ms - now);
    } else {
        // Out of turn: half a period of back-off before the wiggle, as with --block-interval-ms, so that a large
        // in-turn block has time to reach and be imported by the other signers before they compete with it
        // (a wiggle near zero otherwise forks the chain at every slot whose in-turn block is slow to arrive).
        if (!in_turn) at_ms += chain_->config().clique.period * 500 + wiggle;
        delay = at_ms > now ? at_ms - now : 0;
    }
    seal_timer_.expires_after(std::chrono::milliseconds(delay));
    seal_timer_.async_wait([this, parent_hash](const std::error_code& ec) {
        if (ec || stopped_) return;
        try_seal(parent_hash);
    });
}

void Node::try_seal(const Hash& parent_hash) {
    Header parent = chain_->head();
    // A block arrived meanwhile: on_head already re-armed the timer for the new head.
    if (parent.hash() != parent_hash) return;
    uint64_t timestamp = std::max(parent.timestamp + chain_->config().clique.period, now_ms() / 1000);
    auto block = chain_->build_block(pool_->pending(), timestamp, *key_);
    if (!block) {
        log(LogLevel::kDebug,
            "not sealing block " + std::to_string(parent.number + 1) + ": " + std::string(to_string(block.error())));
        // Wait for a peer's block; retry after a period in case none comes (e.g. a peer went away).
        seal_timer_.expires_after(
            options_.block_interval_ms > 0
                ? std::chrono::milliseconds(options_.block_interval_ms)
                : std::chrono::milliseconds(1000 * std::max<uint64_t>(1, chain_->config().clique.period)));
        seal_timer_.async_wait([this, parent_hash](const std::error_code& ec) {
            if (ec || stopped_) return;
            try_seal(parent_hash);
        });
        return;
    }
    auto r = chain_->import_block(*block);
    if (!r) {
        log(LogLevel::kError,
            "own block " + std::to_string(block->header.number) + " rejected: " + to_string(r.error()));
        return;
    }
    ++sealed_;
    log(LogLevel::kInfo,
        "sealed block " + std::to_string(block->header.number) + " " + block->hash().hex() +
            (chain_->signers().in_turn(block->header.number, key_->address()) ? " (in turn)" : " (out of turn)"));
    gossip_->broadcast_block(encode_block(*block));
}

void Node::add_admin_methods() {
    auto peer_arg = [](const std::string& params) -> Result<PeerAddress, std::string> {
        auto j = nlohmann::json::parse(params, nullptr, false);
        if (j.is_discarded() || !j.is_array() || j.size() != 1 || !j[0].is_string())
            return fail(std::string("invalid params: expected [\"ip:port\"]"));
        auto peers = parse_peers(j[0].get<std::string>());
        if (!peers || peers->size() != 1) return fail(std::string("invalid params: expected one ip:port"));
        return peers->front();
    };
    dispatcher_->add_method("admin_addPeer",
                            [this, peer_arg](const std::string& params) -> Result<std::string, std::string> {
                                auto p = peer_arg(params);
                                if (!p) return fail(p.error());
                                if (auto r = gossip_->add_peer(p->host, p->port); !r)
                                    return fail("invalid params: " + std::string(to_string(r.error())));
                                log(LogLevel::kInfo, "admin: add peer " + p->host + ":" + std::to_string(p->port));
                                return std::string("true");
                            });
    dispatcher_->add_method("admin_removePeer",
                            [this, peer_arg](const std::string& params) -> Result<std::string, std::string> {
                                auto p = peer_arg(params);
                                if (!p) return fail(p.error());
                                if (auto r = gossip_->remove_peer(p->host, p->port); !r)
                                    return fail("invalid params: " + std::string(to_string(r.error())));
                                log(LogLevel::kInfo, "admin: remove peer " + p->host + ":" + std::to_string(p->port));
                                return std::string("true");
                            });
    dispatcher_->add_method("admin_peers", [this](const std::string&) -> Result<std::string, std::string> {
        nlohmann::json out = nlohmann::json::array();
        for (const p2p::PeerInfo& p : gossip_->peers()) {
            out.push_back({{"id", p.node_id.hex()},
                           {"remote", p.remote},
                           {"outbound", p.outbound},
                           {"listenPort", p.listen_port},
                           {"headNumber", p.head_number}});
        }
        return out.dump();
    });
}

bool Node::on_io(const std::function<void()>& f) {
    if (stopped_) return false;
    auto done = std::make_shared<std::promise<void>>();
    auto fut = done->get_future();
    asio::post(io_, [this, &f, done] {
        try {
            f();
        } catch (const std::exception& e) {
            log(LogLevel::kError, std::string("clock: ") + e.what());
        }
        done->set_value();
    });
    // Always wait: `f` refers to the caller's frame. stop() keeps the io thread running until the clock thread
    // (the only caller) has been joined, so the posted work does run.
    fut.wait();
    return !stopped_;
}

bool Node::wait_head(const std::function<bool(const Header&)>& pred, std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lock(head_mutex_);
    for (;;) {
        if (stopped_) return false;
        const uint64_t seen = head_changes_;
        lock.unlock();
        const bool ok = pred(chain_->head());
        lock.lock();
        if (ok) return true;
        const auto now = std::chrono::steady_clock::now();
        if (now >= deadline) return false;
        // Capped so that a stop (whose notify may be missed) is noticed soon.
        head_cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(50)),
                            [&] { return stopped_ || head_changes_ != seen; });
    }
}

void Node::run_clock() {
    namespace proto = sim::protocol;
    uint32_t id = 0;
    if (key_)
        if (auto i = chain_->signers().index_of(key_->address())) id = static_cast<uint32_t>(*i);
    // The Hello is signed with the signer key: the simulator admits a clock client whose key is a robot's
    // (PROTOCOL.md, "Authentication"). Connecting is retried for 30 s (the simulator may start later).
    proto::Credential credential;
    if (key_) credential = *key_;
    const std::string where = options_.sim->host + ":" + std::to_string(options_.sim->port);
    auto joined = proto::Client::join(options_.sim->host, options_.sim->port, proto::Role::kClock, id, 0, credential,
                                      std::chrono::seconds(30), &stopped_);
    if (!joined) {
        if (stopped_) return;
        const auto& e = joined.error();
        const std::string what = e.code == proto::ProtocolError::kConnectFailed ? "cannot connect to" : "refused by";
        log(LogLevel::kError, "clock: " + what + " the simulator at " + where + ": " + std::string(to_string(e.code)) +
                                  (e.text.empty() ? "" : " (" + e.text + ")"));
        return;
    }
    proto::Client& client = joined->client;
    log(LogLevel::kInfo, "clock: connected to the simulator as clock client " + std::to_string(id) + ", " +
                             std::to_string(joined->welcome.ticks_per_slot) + " ticks per slot");
    while (!stopped_) {
        auto m = client.receive(200);
        if (!m) {
            if (m.error() == proto::ProtocolError::kTimeout) continue;
            log(m.error() == proto::ProtocolError::kConnectionClosed ? LogLevel::kInfo : LogLevel::kError,
                "clock: simulator connection ended: " + std::string(to_string(m.error())) + " " + client.error_text());
            return;
        }
        if (const auto* slot = std::get_if<proto::Slot>(&*m)) {
            answer_slot(client, *slot);
        } else if (const auto* end = std::get_if<proto::RunEnded>(&*m)) {
            log(LogLevel::kInfo, "clock: run ended (" + std::string(to_string(end->reason)) + ") at tick " +
                                     std::to_string(end->tick) + "; no more sealing");
            return;
        } else if (const auto* err = std::get_if<proto::ErrorNotice>(&*m)) {
            log(LogLevel::kError, "clock: simulator error: " + err->message);
            return;
        }
    }
}

void Node::answer_slot(sim::protocol::Client& client, const sim::protocol::Slot& slot) {
    namespace proto = sim::protocol;
    using std::chrono::steady_clock;
    // Let everything already received (gossiped transactions and blocks) be handled before answering.
    if (!on_io([] {})) return;
    if (slot.phase == proto::SlotPhase::kSeal) {
        const auto deadline = steady_clock::now() + std::chrono::milliseconds(options_.slot_timeout_ms);
        // The slot's block is the one after the head every node agreed on in the sync phase (the in-turn
        // sealer may be faster than our reading of this Slot, so the current head can be past it already).
        const uint64_t base = sync_head_number_.value_or(chain_->head().number);
        sync_head_number_.reset();
        const uint64_t number = base + 1;
        // A peer ahead of us means we missed blocks: sync before deciding who seals.
        uint64_t best_peer = 0;
        for (const p2p::PeerInfo& p : gossip_->peers()) best_peer = std::max(best_peer, p.head_number);
        if (best_peer > base)
            wait_head([&](const Header& h) { return h.number >= std::min(best_peer, number); }, deadline);
        const Header parent = chain_->head();
        const bool sealer = parent.number + 1 == number && key_ && chain_->signers().in_turn(number, key_->address());
        // Deterministic: no wall time. The timestamp follows the block number (and the period rule).
        const uint64_t period = chain_->config().clique.period;
        const uint64_t genesis_ts = chain_->block_by_number(0)->header.timestamp;
        auto seal = [&](const Header& on, const char* how) {
            const uint64_t timestamp = std::max(genesis_ts + number * period, on.timestamp + period);
            on_io([&] {
                if (chain_->head().hash() != on.hash()) return;
                auto block = chain_->build_block(pool_->pending(), timestamp, *key_);
                if (!block) {
                    log(LogLevel::kInfo, "clock: not sealing block " + std::to_string(number) + " " + how + ": " +
                                             std::string(to_string(block.error())));
                    return;
                }
                auto r = chain_->import_block(*block);
                if (!r) {
                    log(LogLevel::kError, "own block " + std::to_string(number) + " rejected: " + to_string(r.error()));
                    return;
                }
                ++sealed_;
                log(LogLevel::kInfo, "sealed block " + std::to_string(number) + " " + block->hash().hex() + " " + how +
                                         " (slot " + std::to_string(slot.slot_number) + ", " +
                                         std::to_string(block->transactions.size()) + " txs)");
                gossip_->broadcast_block(encode_block(*block));
            });
        };
        if (sealer) {
            seal(parent, "(in turn)");
        } else if (key_ && parent.number + 1 == number) {
            // The in-turn signer may be gone (crashed, not connected). Signers take over one after another in
            // signer order, the k-th after k steps of slot_timeout / (N + 1), each only if the block has not
            // arrived and the recents rule lets it (build_block checks). The outcome depends on who is missing,
            // not on timing, as long as a present signer answers within its step.
            if (auto mine = chain_->signers().index_of(key_->address())) {
                const size_t n_signers = chain_->signers().size();
                const size_t k = (*mine + n_signers - number % n_signers) % n_signers;
                const auto step = std::chrono::milliseconds(options_.slot_timeout_ms / (n_signers + 1));
                const auto takeover = steady_clock::now() + step * k;
                if (!wait_head([&](const Header& h) { return h.number >= number; }, takeover) && !stopped_) {
                    const Header now_parent = chain_->head();
                    if (now_parent.hash() == parent.hash()) seal(parent, "(out of turn, in-turn signer missing)");
                }
            }
        }
        if (!wait_head([&](const Header& h) { return h.number >= number; }, deadline) && !stopped_)
            log(LogLevel::kWarn, "clock: slot " + std::to_string(slot.slot_number) + ": block " +
                                     std::to_string(number) + " did not arrive in time; answering with head " +
                                     std::to_string(chain_->head().number));
    }
    if (stopped_) return;
    if (slot.phase == proto::SlotPhase::kSync) sync_head_number_ = chain_->head().number;
    proto::SlotDone done;
    done.slot_number = slot.slot_number;
    done.phase = slot.phase;
    done.attempt = slot.attempt;
    done.head_hash = chain_->head().hash();
    done.pending_tx_count = static_cast<uint32_t>(std::min<size_t>(pool_->pending_count(), UINT32_MAX));
    done.pending_digest = pool_->digest();
    if (auto r = client.send(proto::Message{done}); !r)
        log(LogLevel::kError,
            "clock: cannot answer slot " + std::to_string(slot.slot_number) + ": " + std::string(to_string(r.error())));
}

}  // namespace swarm::chain::node
