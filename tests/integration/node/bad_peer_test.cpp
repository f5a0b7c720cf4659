// Misbehaving peers against a real swarm-node (3 sealing nodes of a 5-signer chain; the test holds the keys of
// the other two signers and of an outsider). A raw TCP client speaking the frame format sends: garbage frames,
// an oversized frame, a Hello with a wrong genesis, and blocks it builds on the node's own chain (fetched with
// GetBlocks into an in-memory Blockchain) but sealed by a non-signer, with a bad seal, with a wrong state root,
// and by a signer sealing too often. Each is rejected with a logged reason naming it, the peer is dropped, and
// the node keeps sealing.
#include <gtest/gtest.h>

#include <iostream>

#include "chain/block/genesis.hpp"
#include "chain/blockchain/blockchain.hpp"
#include "chain/consensus/clique.hpp"
#include "tests/integration/node/devnet.hpp"
#include "tests/integration/node/raw_peer.hpp"

namespace swarm::test {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
namespace p2p = chain::p2p;

class NodeBadPeerTest : public ::testing::Test {
  protected:
    void SetUp() override {
        net_ = std::make_unique<Devnet>(DevnetOptions{.signers = 5, .senders = 1});
        ASSERT_TRUE(net_->start(0, {}));
        ASSERT_TRUE(net_->start(1, {0}));
        ASSERT_TRUE(net_->start(2, {0, 1}));
        ASSERT_TRUE(net_->wait_agreement({0, 1, 2}, 4, after(seconds(15)))) << net_->logs();
    }

    /// Waits until node 0's log has a line naming our connection (127.0.0.1:<port>) and `reason`.
    ::testing::AssertionResult logged(const RawPeer& peer, const std::string& reason) {
        std::string line;
        bool found = eventually(
            [&] {
                std::istringstream in(net_->log(0));
                for (std::string l; std::getline(in, l);)
                    if (l.find(peer.remote_name()) != std::string::npos && l.find(reason) != std::string::npos) {
                        line = l;
                        return true;
                    }
                return false;
            },
            after(seconds(5)), milliseconds(50));
        if (!found)
            return ::testing::AssertionFailure()
                   << "no log line with '" << reason << "' for " << peer.remote_name() << "\n"
                   << net_->log(0).substr(net_->log(0).size() > 4000 ? net_->log(0).size() - 4000 : 0);
        std::cout << "  logged: " << line << "\n";
        return ::testing::AssertionSuccess();
    }

    /// Syncs an in-memory chain with node 0's canonical chain over a raw connection.
    std::unique_ptr<chain::Blockchain> fetch_chain() {
        auto genesis = chain::parse_genesis(net_->genesis_json.dump());
        if (!genesis) return nullptr;
        auto c = chain::Blockchain::open(*genesis);
        if (!c) return nullptr;
        RawPeer peer(net_->p2p_port(0));
        if (!peer.handshake(after(seconds(5)))) return nullptr;
        uint64_t from = 1;
        for (;;) {
            peer.send(p2p::GetBlocks{from, p2p::kMaxBlocksPerRequest});
            auto blocks = peer.receive_a<p2p::Blocks>(after(seconds(5)));
            if (!blocks) return nullptr;
            for (const bytes& raw : blocks->blocks) {
                auto b = chain::decode_block(raw);
                if (!b || !(*c)->import_block(*b)) return nullptr;
            }
            if (blocks->blocks.size() < p2p::kMaxBlocksPerRequest) break;
            from += blocks->blocks.size();
        }
        return std::move(*c);
    }

    /// Sends `block` as a NewBlock from a fresh connection; expects the drop with `reason` logged.
    void expect_rejected(const chain::Block& block, const std::string& reason) {
        RawPeer peer(net_->p2p_port(0));
        ASSERT_TRUE(peer.handshake(after(seconds(5))));
        ASSERT_TRUE(peer.send(p2p::NewBlock{chain::encode_block(block), block.header.number, uint256{1}}));
        EXPECT_TRUE(peer.closed_by_peer(after(seconds(5)))) << reason << ": the peer was not dropped";
        EXPECT_TRUE(logged(peer, "invalid block: " + reason));
    }

    /// Sends `block` from a fresh connection and expects it to be kept (the connection stays open).
    void expect_accepted(const chain::Block& block) {
        RawPeer peer(net_->p2p_port(0));
        ASSERT_TRUE(peer.handshake(after(seconds(5))));
        ASSERT_TRUE(peer.send(p2p::NewBlock{chain::encode_block(block), block.header.number, uint256{1}}));
        EXPECT_FALSE(peer.closed_by_peer(after(milliseconds(700)))) << net_->log(0);
        json b = net_->call(0, "eth_getBlockByHash", {block.hash().hex(), false});
        EXPECT_TRUE(b.is_object()) << "the valid block was not stored";
    }

    void expect_still_sealing() {
        const uint64_t h = net_->head(0);
        EXPECT_TRUE(eventually([&] { return net_->head(0) >= h + 3; }, after(seconds(10)))) << net_->logs();
        EXPECT_TRUE(net_->wait_agreement({0, 1, 2}, h + 3, after(seconds(10)))) << net_->logs();
    }

    chain::Header reseal(chain::Header h, const PrivateKey& key) {
        EXPECT_TRUE(chain::clique::seal(h, key));
        return h;
    }

    std::unique_ptr<Devnet> net_;
};

TEST_F(NodeBadPeerTest, GarbageFramesAreDropped) {
    {
        RawPeer peer(net_->p2p_port(0));
        ASSERT_TRUE(peer.handshake(after(seconds(5))));
        // A Transactions frame (type 4) whose payload is not RLP.
        const bytes garbage = {0x00, 0x00, 0x00, 0x05, 0x04, 0xff, 0x13, 0x37, 0x00};
        ASSERT_TRUE(peer.send_raw(garbage));
        EXPECT_TRUE(peer.closed_by_peer(after(seconds(5))));
        EXPECT_TRUE(logged(peer, "protocol violation: garbage Transactions frame"));
    }
    {
        RawPeer peer(net_->p2p_port(0));
        ASSERT_TRUE(peer.handshake(after(seconds(5))));
        const bytes unknown_type = {0x00, 0x00, 0x00, 0x02, 0x63, 0xc0};
        ASSERT_TRUE(peer.send_raw(unknown_type));
        EXPECT_TRUE(peer.closed_by_peer(after(seconds(5))));
        EXPECT_TRUE(logged(peer, "unknown message type"));
    }
    {
        // Garbage before any handshake.
        RawPeer peer(net_->p2p_port(0));
        const bytes junk = {'G', 'E', 'T', ' ', '/', ' ', 'H', 'T', 'T', 'P', '/', '1', '.', '1', '\r', '\n'};
        ASSERT_TRUE(peer.send_raw(junk));
        EXPECT_TRUE(peer.closed_by_peer(after(seconds(5))));
        EXPECT_TRUE(logged(peer, "protocol violation"));
    }
    expect_still_sealing();
}

TEST_F(NodeBadPeerTest, OversizedFrameIsDroppedBeforeItsBodyIsRead) {
    RawPeer peer(net_->p2p_port(0));
    ASSERT_TRUE(peer.handshake(after(seconds(5))));
    // Announces 2 GiB; the cap is 16 MiB.
    const bytes header = {0x7f, 0xff, 0xff, 0xff, 0x05};
    ASSERT_TRUE(peer.send_raw(header));
    EXPECT_TRUE(peer.closed_by_peer(after(seconds(5))));
    EXPECT_TRUE(logged(peer, "oversized frame (length 2147483647, cap 16777216)"));
    expect_still_sealing();
}

TEST_F(NodeBadPeerTest, WrongGenesisIsRefusedInTheHandshake) {
    RawPeer peer(net_->p2p_port(0));
    Hash other;
    other.bytes[0] = 0xde;
    ASSERT_TRUE(peer.handshake(after(seconds(5)), other));
    auto bye = peer.receive_a<p2p::Disconnect>(after(seconds(5)));
    ASSERT_TRUE(bye);
    EXPECT_EQ(bye->reason, p2p::DisconnectReason::kWrongGenesis);
    EXPECT_TRUE(peer.closed_by_peer(after(seconds(5))));
    EXPECT_TRUE(logged(peer, "wrong genesis " + other.hex()));
    expect_still_sealing();
}

TEST_F(NodeBadPeerTest, InvalidBlocksAreRejectedWithTheirReason) {
    auto local = fetch_chain();
    ASSERT_TRUE(local) << "could not fetch the node's chain\n" << net_->log(0);
    const PrivateKey& d = net_->signer_keys[3];  // a signer no node runs
    const PrivateKey& e = net_->signer_keys[4];  // another one
    const PrivateKey outsider = key_from_index(0x99, 0);
    const chain::Header parent = local->head();
    const uint64_t ts = std::max<uint64_t>(parent.timestamp, static_cast<uint64_t>(std::time(nullptr)));
    auto valid = local->build_block({}, ts, d);
    ASSERT_TRUE(valid);

    {
        chain::Block b = *valid;
        b.header = reseal(b.header, outsider);
        expect_rejected(b, "not a signer");
    }
    {
        chain::Block b = *valid;
        // v = 7 (EIP-225 seals carry v in {0, 1}).
        b.header.extra_data.back() = 7;
        expect_rejected(b, "bad seal");
    }
    {
        chain::Block b = *valid;
        b.header.state_root.bytes[0] ^= 0x01;
        b.header = reseal(b.header, d);
        expect_rejected(b, "bad state root");
    }
    {
        // A valid block by signer D, then D again on top of it: EIP-225 allows one of any floor(5/2)+1 blocks.
        expect_accepted(*valid);
        ASSERT_TRUE(local->import_block(*valid));
        auto next = local->build_block({}, ts, e);
        ASSERT_TRUE(next);
        chain::Block b = *next;
        b.header.difficulty = uint256{local->signers().difficulty(b.header.number, d.address())};
        b.header = reseal(b.header, d);
        expect_rejected(b, "signed recently");
    }
    expect_still_sealing();
}

}  // namespace
}  // namespace swarm::test
