// Loopback tests of the gossip layer: real sockets on 127.0.0.1 with ephemeral ports, every node on its own
// io_context thread, bounded waits (short polling against a deadline).
#include "chain/p2p/gossip.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <set>
#include <string>
#include <thread>

#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain::p2p;
using namespace std::chrono_literals;
using asio::ip::tcp;

constexpr uint64_t kChainId = 1337;

bytes to_b(std::string_view s) {
    return bytes(as_bytes(s));
}

/// A test block: rlp([number, parent_hash, tag]); its hash is keccak of the encoding.
bytes make_block(uint64_t number, const Hash& parent, std::string_view tag) {
    rlp::Encoder e;
    e.begin_list().add_uint(number).add_string(parent.view()).add_string(as_bytes(tag)).end_list();
    return std::move(e).finish();
}

/// A linear chain: accepts the next block on its head, reports gaps as unknown parents, and calls any block
/// tagged "bad" or that does not decode invalid.
class FakeChain : public ChainView {
  public:
    explicit FakeChain(std::string_view genesis_tag = "genesis") { append(make_block(0, Hash{}, genesis_tag)); }

    void append(bytes block) {
        std::lock_guard lock(m_);
        hashes_.push_back(keccak256(block));
        blocks_.push_back(std::move(block));
    }
    /// Seals `n` more blocks locally; returns the last.
    bytes extend(size_t n, std::string_view tag = "b") {
        bytes last;
        for (size_t i = 0; i < n; ++i) {
            uint64_t number;
            Hash parent;
            {
                std::lock_guard lock(m_);
                number = blocks_.size();
                parent = hashes_.back();
            }
            last = make_block(number, parent, tag);
            append(last);
        }
        return last;
    }
    uint64_t head_number() const {
        std::lock_guard lock(m_);
        return blocks_.size() - 1;
    }
    Hash hash_at(uint64_t n) const {
        std::lock_guard lock(m_);
        return hashes_.at(n);
    }
    int tx_calls(const bytes& tx) const {
        std::lock_guard lock(m_);
        auto it = tx_calls_.find(keccak256(tx));
        return it == tx_calls_.end() ? 0 : it->second;
    }
    int block_calls(const bytes& b) const {
        std::lock_guard lock(m_);
        auto it = block_calls_.find(keccak256(b));
        return it == block_calls_.end() ? 0 : it->second;
    }

    ChainHead head() const override {
        std::lock_guard lock(m_);
        return {blocks_.size() - 1, hashes_.back(), uint256{2 * (blocks_.size() - 1)}};
    }
    Hash genesis_hash() const override {
        std::lock_guard lock(m_);
        return hashes_.front();
    }
    uint64_t chain_id() const override { return kChainId; }
    std::vector<bytes> blocks_by_range(uint64_t from, uint64_t count) const override {
        std::lock_guard lock(m_);
        std::vector<bytes> out;
        for (uint64_t n = from; n < blocks_.size() && out.size() < count; ++n) out.push_back(blocks_[n]);
        return out;
    }
    bool has_block(const Hash& h) const override {
        std::lock_guard lock(m_);
        return std::find(hashes_.begin(), hashes_.end(), h) != hashes_.end();
    }
    ImportVerdict on_block(bytes_view encoded, PeerId) override {
        std::lock_guard lock(m_);
        const Hash h = keccak256(encoded);
        ++block_calls_[h];
        auto r = rlp::Reader::open_list(encoded);
        if (!r) return {Verdict::kInvalid, "undecodable block"};
        auto number = r->read_uint64();
        auto parent = r->read_hash();
        auto tag = r->read_string();
        if (!number || !parent || !tag || !r->finish()) return {Verdict::kInvalid, "undecodable block"};
        if (*tag == as_bytes("bad")) return {Verdict::kInvalid, "bad block"};
        if (*number < blocks_.size()) return {Verdict::kKnown, {}};
        if (*number > blocks_.size() || *parent != hashes_.back()) return {Verdict::kUnknownParent, {}};
        blocks_.emplace_back(encoded);
        hashes_.push_back(h);
        return {Verdict::kAccepted, {}};
    }
    ImportVerdict on_transaction(bytes_view tx, PeerId) override {
        std::lock_guard lock(m_);
        if (tx == as_bytes("invalid")) return {Verdict::kInvalid, "invalid tx"};
        const int n = ++tx_calls_[keccak256(tx)];
        return {n == 1 ? Verdict::kAccepted : Verdict::kKnown, {}};
    }

  private:
    mutable std::mutex m_;
    std::vector<bytes> blocks_;
    std::vector<Hash> hashes_;
    std::map<Hash, int> tx_calls_;
    std::map<Hash, int> block_calls_;
};

template <class F>
bool eventually(F&& f, std::chrono::milliseconds timeout = 5000ms) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (f()) return true;
        std::this_thread::sleep_for(2ms);
    }
    return f();
}

GossipConfig fast_config() {
    GossipConfig c;
    c.tick = 10ms;
    c.reconnect_initial = 20ms;
    c.reconnect_max = 200ms;
    c.handshake_timeout = 2000ms;
    c.request_timeout = 2000ms;
    return c;
}

/// One gossip node on its own io_context thread, listening on an ephemeral loopback port.
class Node {
  public:
    explicit Node(std::string_view genesis_tag = "genesis", GossipConfig config = fast_config())
        : work_(asio::make_work_guard(io_)), chain(genesis_tag) {
        gossip = Gossip::create(io_, chain, config, [this](LogLevel level, std::string_view line) {
            std::lock_guard lock(log_mutex_);
            logs_.push_back(std::string(to_string(level)) + ": " + std::string(line));
        });
        auto p = gossip->listen("127.0.0.1", 0);
        EXPECT_TRUE(p.has_value());
        port = p.value_or(0);
        thread_ = std::thread([this] { io_.run(); });
    }
    ~Node() {
        gossip->stop();
        work_.reset();
        thread_.join();
    }
    void connect_to(const Node& other) { ASSERT_TRUE(gossip->add_peer("127.0.0.1", other.port).has_value()); }
    size_t peer_count() const { return gossip->peers().size(); }
    bool logged(std::string_view needle) const {
        std::lock_guard lock(log_mutex_);
        for (const auto& l : logs_)
            if (l.find(needle) != std::string::npos) return true;
        return false;
    }
    std::string all_logs() const {
        std::lock_guard lock(log_mutex_);
        std::string out;
        for (const auto& l : logs_) out += l + "\n";
        return out;
    }

  private:
    asio::io_context io_;
    asio::executor_work_guard<asio::io_context::executor_type> work_;

  public:
    FakeChain chain;
    std::shared_ptr<Gossip> gossip;
    uint16_t port = 0;

  private:
    mutable std::mutex log_mutex_;
    std::vector<std::string> logs_;
    std::thread thread_;
};

/// A hand-driven peer for sending malformed input; reads with a deadline.
class RawClient {
  public:
    explicit RawClient(uint16_t port) {
        asio::error_code ec;
        sock_.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port), ec);
        EXPECT_FALSE(ec) << ec.message();
    }
    void send(const bytes& b) {
        asio::error_code ec;
        asio::write(sock_, asio::buffer(b.data(), b.size()), ec);
    }
    /// Everything the server sends until it closes the connection (or the deadline passes).
    bytes read_until_close(std::chrono::milliseconds timeout = 5000ms) {
        bytes out;
        std::array<uint8_t, 4096> buf{};
        bool closed = false;
        std::function<void()> step = [&] {
            sock_.async_read_some(asio::buffer(buf), [&](const asio::error_code& ec, size_t n) {
                out.append(buf.data(), n);
                if (ec) {
                    closed = true;
                    return;
                }
                step();
            });
        };
        step();
        io_.run_for(timeout);
        closed_ = closed;
        return out;
    }
    bool closed() const { return closed_; }

  private:
    asio::io_context io_;
    tcp::socket sock_{io_};
    bool closed_ = false;
};

/// The messages in a byte stream of frames (stops at the first incomplete or bad frame).
std::vector<Message> split_frames(bytes_view in) {
    std::vector<Message> out;
    while (in.size() >= 4) {
        auto len = parse_frame_length(in, kDefaultMaxFrameBytes);
        if (!len || in.size() < 4 + *len) break;
        auto m = decode_frame(in.substr(0, 4 + *len));
        if (!m) break;
        out.push_back(std::move(*m));
        in = in.substr(4 + *len);
    }
    return out;
}

std::optional<DisconnectReason> disconnect_reason(const bytes& stream) {
    for (const Message& m : split_frames(stream))
        if (auto* d = std::get_if<Disconnect>(&m)) return d->reason;
    return std::nullopt;
}

Hello hello_for(const FakeChain& chain) {
    Hello h;
    h.chain_id = kChainId;
    h.genesis_hash = chain.genesis_hash();
    h.head_number = 0;
    h.head_hash = chain.genesis_hash();
    h.node_id.bytes.fill(0x77);
    return h;
}

/// A line A - B - C, all handshaken.
class LineTest : public ::testing::Test {
  protected:
    void SetUp() override {
        b.connect_to(a);
        c.connect_to(b);
        ASSERT_TRUE(eventually([&] { return a.peer_count() == 1 && b.peer_count() == 2 && c.peer_count() == 1; }))
            << b.all_logs();
    }
    /// After a fault injected into B: A - B - C still carries a transaction end to end.
    void expect_line_still_works(std::string_view tag) {
        EXPECT_EQ(b.peer_count(), 2u) << b.all_logs();
        const bytes tx = to_b(std::string("after fault ") + std::string(tag));
        a.gossip->broadcast_transactions({tx});
        EXPECT_TRUE(eventually([&] { return c.chain.tx_calls(tx) == 1; })) << b.all_logs();
    }
    Node a, b, c;
};

TEST_F(LineTest, TransactionReachesTheEndExactlyOnce) {
    const bytes tx1 = to_b("tx one");
    const bytes fence = to_b("tx fence");
    a.gossip->broadcast_transactions({tx1});
    a.gossip->broadcast_transactions({fence});
    ASSERT_TRUE(eventually([&] { return c.chain.tx_calls(fence) == 1; }));
    // Frames along the line arrive in order, so any duplicate of tx1 would have come before the fence.
    EXPECT_EQ(c.chain.tx_calls(tx1), 1);
    EXPECT_EQ(b.chain.tx_calls(tx1), 1);
    EXPECT_EQ(a.chain.tx_calls(tx1), 0);  // never echoed back to its origin
    // C floods back: B and A see it once; C itself does not get it again.
    const bytes tx2 = to_b("tx from c");
    c.gossip->broadcast_transactions({tx2, tx2});
    ASSERT_TRUE(eventually([&] { return a.chain.tx_calls(tx2) == 1; }));
    EXPECT_EQ(b.chain.tx_calls(tx2), 1);
    EXPECT_EQ(c.chain.tx_calls(tx2), 0);
}

TEST_F(LineTest, BlockFloodsAlongTheLine) {
    const bytes block = a.chain.extend(1);
    a.gossip->broadcast_block(block);
    ASSERT_TRUE(eventually([&] { return c.chain.head_number() == 1; })) << c.all_logs();
    EXPECT_EQ(b.chain.head_number(), 1u);
    EXPECT_EQ(c.chain.hash_at(1), a.chain.hash_at(1));
    EXPECT_EQ(b.chain.block_calls(block), 1);
    EXPECT_EQ(c.chain.block_calls(block), 1);
    EXPECT_EQ(a.chain.block_calls(block), 0);
    // Several blocks in a row keep flowing; the announced heads are tracked.
    for (int i = 0; i < 5; ++i) a.gossip->broadcast_block(a.chain.extend(1));
    ASSERT_TRUE(eventually([&] { return c.chain.head_number() == 6; }));
    EXPECT_EQ(c.chain.hash_at(6), a.chain.hash_at(6));
}

TEST_F(LineTest, MissingParentTriggersRangeRequest) {
    // A seals three blocks but floods only the last: B and C fetch the two missing ones by range.
    a.chain.extend(2);
    const bytes third = a.chain.extend(1);
    a.gossip->broadcast_block(third);
    ASSERT_TRUE(eventually([&] { return c.chain.head_number() == 3; })) << b.all_logs() << c.all_logs();
    EXPECT_EQ(c.chain.hash_at(3), a.chain.hash_at(3));
}

TEST(GossipSyncTest, LatePeersRangeSyncFiftyBlocks) {
    Node a;
    a.chain.extend(50);
    Node b;
    b.connect_to(a);
    ASSERT_TRUE(eventually([&] { return b.chain.head_number() == 50; })) << b.all_logs();
    Node c;  // joins later still, and syncs through B
    c.connect_to(b);
    ASSERT_TRUE(eventually([&] { return c.chain.head_number() == 50; })) << c.all_logs();
    for (uint64_t n : {uint64_t{1}, uint64_t{25}, uint64_t{50}}) EXPECT_EQ(c.chain.hash_at(n), a.chain.hash_at(n));
}

TEST(GossipSyncTest, SyncSpansSeveralRequests) {
    GossipConfig small = fast_config();
    small.blocks_per_request = 7;
    Node a;
    a.chain.extend(50);
    Node b("genesis", small);
    b.connect_to(a);
    ASSERT_TRUE(eventually([&] { return b.chain.head_number() == 50; })) << b.all_logs();
}

TEST_F(LineTest, GarbageFrameDropsOnlyThatPeer) {
    RawClient raw(b.port);
    bytes junk{0, 0, 0, 6, static_cast<uint8_t>(MessageType::kPing), 0xb8, 0xff, 0x01, 0x02, 0x03};
    raw.send(junk);
    const bytes got = raw.read_until_close();
    EXPECT_TRUE(raw.closed());
    EXPECT_EQ(disconnect_reason(got), DisconnectReason::kProtocolViolation);
    EXPECT_TRUE(eventually([&] { return b.logged("garbage Ping frame"); })) << b.all_logs();
    expect_line_still_works("garbage");
}

TEST_F(LineTest, OversizedFrameDropsOnlyThatPeer) {
    RawClient raw(b.port);
    raw.send(bytes{0x02, 0x00, 0x00, 0x00, static_cast<uint8_t>(MessageType::kTransactions)});  // 32 MiB
    const bytes got = raw.read_until_close();
    EXPECT_TRUE(raw.closed());
    EXPECT_EQ(disconnect_reason(got), DisconnectReason::kProtocolViolation);
    EXPECT_TRUE(eventually([&] { return b.logged("oversized frame"); })) << b.all_logs();
    expect_line_still_works("oversized");
}

TEST_F(LineTest, UnknownTypeDropsOnlyThatPeer) {
    RawClient raw(b.port);
    raw.send(bytes{0, 0, 0, 2, 0x42, 0xc0});
    (void)raw.read_until_close();
    EXPECT_TRUE(raw.closed());
    EXPECT_TRUE(eventually([&] { return b.logged("unknown message type"); })) << b.all_logs();
    expect_line_still_works("unknown type");
}

TEST_F(LineTest, MessageBeforeHandshakeDropsThatPeer) {
    RawClient raw(b.port);
    raw.send(encode_frame(Transactions{{to_b("sneaky")}}));
    const bytes got = raw.read_until_close();
    EXPECT_EQ(disconnect_reason(got), DisconnectReason::kProtocolViolation);
    EXPECT_TRUE(eventually([&] { return b.logged("message before handshake"); })) << b.all_logs();
    EXPECT_EQ(b.chain.tx_calls(to_b("sneaky")), 0);
    expect_line_still_works("early message");
}

TEST_F(LineTest, WrongGenesisIsRefused) {
    Node stranger("another genesis");
    stranger.connect_to(b);
    EXPECT_TRUE(eventually([&] { return b.logged("wrong genesis"); })) << b.all_logs();
    EXPECT_TRUE(eventually([&] { return stranger.logged("wrong genesis"); })) << stranger.all_logs();
    EXPECT_EQ(stranger.peer_count(), 0u);
    expect_line_still_works("wrong genesis");
}

TEST_F(LineTest, WrongChainIdIsRefused) {
    RawClient raw(b.port);
    Hello h = hello_for(b.chain);
    h.chain_id = kChainId + 1;
    raw.send(encode_frame(h));
    const bytes got = raw.read_until_close();
    EXPECT_EQ(disconnect_reason(got), DisconnectReason::kWrongChainId);
    EXPECT_TRUE(eventually([&] { return b.logged("wrong chain id"); })) << b.all_logs();
    expect_line_still_works("wrong chain id");
}

TEST_F(LineTest, RejectedBlockIsAViolation) {
    RawClient raw(b.port);
    raw.send(encode_frame(hello_for(b.chain)));
    raw.send(encode_frame(NewBlock{make_block(1, b.chain.genesis_hash(), "bad"), 1, uint256{2}}));
    const bytes got = raw.read_until_close();
    EXPECT_EQ(disconnect_reason(got), DisconnectReason::kProtocolViolation);
    EXPECT_TRUE(eventually([&] { return b.logged("invalid block: bad block"); })) << b.all_logs();
    EXPECT_EQ(b.chain.head_number(), 0u);
    expect_line_still_works("bad block");
}

TEST_F(LineTest, RejectedTransactionIsAViolationAndNotRelayed) {
    RawClient raw(b.port);
    raw.send(encode_frame(hello_for(b.chain)));
    raw.send(encode_frame(Transactions{{to_b("invalid")}}));
    (void)raw.read_until_close();
    EXPECT_TRUE(eventually([&] { return b.logged("invalid transaction"); })) << b.all_logs();
    EXPECT_EQ(c.chain.tx_calls(to_b("invalid")), 0);
    expect_line_still_works("bad tx");
}

TEST_F(LineTest, UnsolicitedBlocksIsAViolation) {
    RawClient raw(b.port);
    raw.send(encode_frame(hello_for(b.chain)));
    raw.send(encode_frame(Blocks{{make_block(1, b.chain.genesis_hash(), "x")}}));
    (void)raw.read_until_close();
    EXPECT_TRUE(eventually([&] { return b.logged("unsolicited Blocks"); })) << b.all_logs();
    expect_line_still_works("unsolicited");
}

TEST_F(LineTest, ServesRangeRequestsToAHandshakenPeer) {
    b.chain.extend(3);
    RawClient raw(b.port);
    raw.send(encode_frame(hello_for(b.chain)));
    raw.send(encode_frame(GetBlocks{2, 5}));
    raw.send(encode_frame(Disconnect{DisconnectReason::kRequested, "bye"}));
    const bytes got = raw.read_until_close();
    const auto msgs = split_frames(got);
    const Blocks* reply = nullptr;
    for (const auto& m : msgs)
        if (auto* bl = std::get_if<Blocks>(&m)) reply = bl;
    ASSERT_NE(reply, nullptr);
    ASSERT_EQ(reply->blocks.size(), 2u);  // blocks 2 and 3 exist
    EXPECT_EQ(keccak256(reply->blocks[0]), b.chain.hash_at(2));
    EXPECT_TRUE(eventually([&] { return b.logged("peer disconnected: requested: bye"); })) << b.all_logs();
}

TEST(GossipLimitsTest, RateLimitDropsAFloodingPeer) {
    GossipConfig c = fast_config();
    c.frames_per_second = 1;
    c.frame_burst = 5;
    Node b("genesis", c);
    RawClient raw(b.port);
    raw.send(encode_frame(hello_for(b.chain)));
    bytes pings;
    for (uint64_t i = 0; i < 20; ++i) pings += encode_frame(Ping{i});
    raw.send(pings);
    const bytes got = raw.read_until_close();
    EXPECT_EQ(disconnect_reason(got), DisconnectReason::kRateLimited);
    EXPECT_TRUE(eventually([&] { return b.logged("frame rate limit exceeded"); })) << b.all_logs();
}

TEST(GossipLimitsTest, PeerLimitRefusesExtraPeers) {
    GossipConfig c = fast_config();
    c.max_peers = 1;
    Node hub("genesis", c);
    Node first, second;
    first.connect_to(hub);
    ASSERT_TRUE(eventually([&] { return hub.peer_count() == 1 && first.peer_count() == 1; }));
    second.connect_to(hub);
    EXPECT_TRUE(eventually([&] { return hub.logged("peer limit 1 reached"); })) << hub.all_logs();
    EXPECT_TRUE(eventually([&] { return second.logged("peer disconnected: too many peers"); })) << second.all_logs();
    const auto peers = hub.gossip->peers();
    ASSERT_EQ(peers.size(), 1u);
    EXPECT_EQ(peers[0].node_id, first.gossip->node_id());
}

TEST(GossipLimitsTest, SelfAndDuplicateConnectionsAreRefused) {
    Node a, b;
    a.connect_to(a);
    EXPECT_TRUE(eventually([&] { return a.logged("connected to ourselves"); })) << a.all_logs();
    a.connect_to(b);
    b.connect_to(a);
    EXPECT_TRUE(eventually([&] { return a.logged("already connected") || b.logged("already connected"); }));
    EXPECT_TRUE(eventually([&] { return a.peer_count() == 1 && b.peer_count() == 1; }));
}

TEST(GossipLimitsTest, HandshakeTimeoutDropsSilentPeer) {
    GossipConfig c = fast_config();
    c.handshake_timeout = 100ms;
    Node b("genesis", c);
    RawClient raw(b.port);
    const bytes got = raw.read_until_close();
    EXPECT_TRUE(raw.closed());
    EXPECT_EQ(disconnect_reason(got), DisconnectReason::kTimeout);
    EXPECT_TRUE(b.logged("handshake timeout"));
}

TEST(GossipReconnectTest, RedialsWithBackoffUntilThePeerListens) {
    // Reserve a free port, release it, and point a dialer at it before anyone listens there.
    uint16_t port = 0;
    {
        asio::io_context io;
        tcp::acceptor acc(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
        port = acc.local_endpoint().port();
    }
    Node dialer;
    ASSERT_TRUE(dialer.gossip->add_peer("127.0.0.1", port).has_value());
    EXPECT_EQ(dialer.peer_count(), 0u);
    asio::io_context io;
    auto work = asio::make_work_guard(io);
    FakeChain chain;
    auto late = Gossip::create(io, chain, fast_config());
    ASSERT_TRUE(late->listen("127.0.0.1", port).has_value());
    std::thread t([&] { io.run(); });
    EXPECT_TRUE(eventually([&] { return dialer.peer_count() == 1; })) << dialer.all_logs();
    late->stop();
    work.reset();
    t.join();
    // The peer went away: the dialer notices.
    EXPECT_TRUE(eventually([&] { return dialer.peer_count() == 0; }));
}

TEST(GossipApiTest, BadAddressesAreErrors) {
    asio::io_context io;
    FakeChain chain;
    auto g = Gossip::create(io, chain, fast_config());
    EXPECT_EQ(g->listen("not an ip", 0).error(), P2pError::kBadAddress);
    EXPECT_EQ(g->add_peer("localhost.invalid", 1).error(), P2pError::kBadAddress);
    auto p = g->listen("127.0.0.1", 0);
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(g->listen("127.0.0.1", *p).error(), P2pError::kBindFailed);
    g->stop();
    io.run_for(1s);
}

TEST(GossipTest, RemovePeerDisconnectsStopsRedialingAndAddPeerRestores) {
    Node a, b;
    b.connect_to(a);
    ASSERT_TRUE(eventually([&] { return a.peer_count() == 1 && b.peer_count() == 1; }));
    ASSERT_TRUE(b.gossip->remove_peer("127.0.0.1", a.port).has_value());
    ASSERT_TRUE(eventually([&] { return a.peer_count() == 0 && b.peer_count() == 0; })) << b.all_logs();
    // The backoff is at most 200 ms here: a removed target would have been redialed by now.
    std::this_thread::sleep_for(400ms);
    EXPECT_EQ(b.peer_count(), 0u);
    EXPECT_EQ(a.peer_count(), 0u);
    EXPECT_TRUE(b.logged("peer removed locally"));
    EXPECT_FALSE(b.gossip->remove_peer("not-an-ip", a.port).has_value());
    b.connect_to(a);
    EXPECT_TRUE(eventually([&] { return a.peer_count() == 1 && b.peer_count() == 1; })) << b.all_logs();
}

}  // namespace
