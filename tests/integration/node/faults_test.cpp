// Faults on a loopback network of real swarm-node processes (sub-second blocks):
// - a signer killed with SIGKILL and restarted on its datadir rejoins and catches up; a node started 50 blocks
//   late syncs the whole chain;
// - with floor(N/2) of N = 3 signers stopped the chain keeps sealing, with one more it halts, and it resumes when
//   they return;
// - a partition of 4 signers into two halves (cut and healed with the test-only admin_removePeer /
//   admin_addPeer RPC methods, `--admin-rpc`) heals onto one chain.
// In each, every transaction sent is sealed exactly once in the final chain of every node.
#include <gtest/gtest.h>

#include <iostream>

#include "tests/integration/node/devnet.hpp"

namespace swarm::test {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

class Sender {
  public:
    Sender(Devnet& net, size_t sender) : net_(net), sender_(sender) {}
    /// Sends `count` transfers through node `via`; fails the test on a rejection.
    void send(size_t via, size_t count) {
        for (size_t k = 0; k < count; ++k) {
            std::string error;
            std::string h = net_.send(via, transfer(net_.sender_keys[sender_], nonce_, sink(), 1), &error);
            ASSERT_FALSE(h.empty()) << "sender " << sender_ << " nonce " << nonce_ << " via " << via << ": " << error;
            ++nonce_;
            sent.push_back(h);
        }
    }
    /// True when node i's state has every transfer of this sender applied.
    bool applied_on(size_t i) {
        return quantity(net_.call(i, "eth_getTransactionCount",
                                  {net_.sender_keys[sender_].address().hex(), "latest"})) == nonce_;
    }
    static Address sink() { return key_from_index(0x77, 0).address(); }
    std::vector<std::string> sent;

  private:
    Devnet& net_;
    size_t sender_;
    uint64_t nonce_ = 0;
};

std::vector<std::string> concat(const std::vector<Sender*>& senders) {
    std::vector<std::string> all;
    for (Sender* s : senders) all.insert(all.end(), s->sent.begin(), s->sent.end());
    return all;
}

/// True when every node of `group` has the same head block h and has logged, after byte `from[k]` of its log,
/// that it cannot seal block h + 1 (each build_block attempt that fails is logged at debug level and retried every
/// interval). With no blocks arriving from outside the group this is a stall, not a slow sealer.
bool stalled(Devnet& net, const std::vector<size_t>& group, const std::vector<size_t>& from) {
    const uint64_t h = net.head(group[0]);
    if (h == UINT64_MAX) return false;
    const std::string hash = net.block_hash(group[0], h);
    for (size_t k = 0; k < group.size(); ++k) {
        if (net.head(group[k]) != h || net.block_hash(group[k], h) != hash) return false;
        if (!net.log_contains(group[k], "not sealing block " + std::to_string(h + 1) + ":", from[k])) return false;
    }
    return !hash.empty();
}

bool all_applied(const std::vector<Sender*>& senders, const std::vector<size_t>& nodes) {
    for (Sender* s : senders)
        for (size_t i : nodes)
            if (!s->applied_on(i)) return false;
    return true;
}

TEST(NodeFaultsTest, KilledNodeRejoinsAndLateNodeSyncs) {
    const auto t0 = Clock::now();
    Devnet net({.signers = 3, .senders = 2});
    ASSERT_TRUE(net.start(0, {}));
    ASSERT_TRUE(net.start(1, {0}));
    ASSERT_TRUE(net.start(2, {0, 1}));
    Sender a(net, 0), b(net, 1);
    a.send(0, 10);
    b.send(2, 10);
    ASSERT_TRUE(eventually(
        [&] {
            return all_applied({&a, &b}, {0, 1, 2}) && net.head(2) >= 4;
        },
        after(seconds(20))))
        << net.logs();

    net.kill(2);
    const uint64_t at_kill = net.head(0);
    a.send(1, 10);
    b.send(0, 10);
    // Two of three signers keep sealing.
    ASSERT_TRUE(eventually(
        [&] {
            return net.head(0) >= at_kill + 5 && all_applied({&a, &b}, {0, 1});
        },
        after(seconds(20))))
        << net.logs();

    // Restarted with no peers first, so that it cannot have caught up before its head is read; then it dials both.
    ASSERT_TRUE(net.start(2, {}));
    const uint64_t at_restart = net.head(0);
    EXPECT_LT(net.head(2), at_restart) << "the restarted node should start behind";
    ASSERT_EQ(net.call(2, "admin_addPeer", {net.p2p_address(0)}), json(true));
    ASSERT_EQ(net.call(2, "admin_addPeer", {net.p2p_address(1)}), json(true));
    auto agreed = net.wait_agreement({0, 1, 2}, at_restart + 2, after(seconds(20)));
    ASSERT_TRUE(agreed) << net.logs();
    a.send(2, 5);

    // A follower (no key) started 50 blocks late syncs from one peer.
    ASSERT_TRUE(eventually([&] { return net.head(0) >= 55; }, after(seconds(40)), milliseconds(200))) << net.logs();
    // Again started alone (it holds only genesis), then dialing node 1.
    ASSERT_TRUE(net.start(3, {}));
    EXPECT_EQ(net.head(3), 0u);
    ASSERT_EQ(net.call(3, "admin_addPeer", {net.p2p_address(1)}), json(true));
    agreed = net.wait_agreement({0, 1, 2, 3}, 56, after(seconds(20)));
    ASSERT_TRUE(agreed) << net.logs();
    ASSERT_TRUE(eventually([&] { return all_applied({&a, &b}, {0, 1, 2, 3}); }, after(seconds(15)))) << net.logs();
    agreed = net.wait_agreement({0, 1, 2, 3}, net.head(0) + 1, after(seconds(15)));
    ASSERT_TRUE(agreed) << net.logs();
    for (size_t i = 0; i < 4; ++i)
        EXPECT_TRUE(included_exactly_once(concat({&a, &b}), net.tx_hashes(i, *agreed))) << "node " << i;
    std::cout << "kill/restart/late join: agreed on block " << *agreed << " after "
              << std::chrono::duration_cast<milliseconds>(Clock::now() - t0).count() << " ms\n";
}

TEST(NodeFaultsTest, SealsWithoutFloorHalfOfSignersHaltsWithOneMoreAndResumes) {
    const auto t0 = Clock::now();
    Devnet net({.signers = 3, .senders = 1});
    ASSERT_TRUE(net.start(0, {}));
    ASSERT_TRUE(net.start(1, {0}));
    ASSERT_TRUE(net.start(2, {0, 1}));
    Sender a(net, 0);
    ASSERT_TRUE(net.wait_agreement({0, 1, 2}, 3, after(seconds(15)))) << net.logs();

    // floor(3/2) = 1 signer stopped: the other two keep sealing.
    EXPECT_EQ(net.stop(2), 0);
    const uint64_t one_down = net.head(0);
    a.send(0, 5);
    ASSERT_TRUE(eventually(
        [&] {
            return net.head(0) >= one_down + 6 && all_applied({&a}, {0, 1});
        },
        after(seconds(15))))
        << net.logs();

    // One more: a lone signer may seal at most one of any 2 consecutive blocks, so the chain halts.
    // Node 0 may still seal one block (when node 1 sealed the head); wait until it reports that it cannot seal
    // the next one, rather than for a fixed time that a loaded machine can exceed.
    const size_t log_at_stop = net.log_size(0);
    EXPECT_EQ(net.stop(1), 0);
    ASSERT_TRUE(eventually([&] { return stalled(net, {0}, {log_at_stop}); }, after(seconds(15)))) << net.log(0);
    const uint64_t halted = net.head(0);
    a.send(0, 3);
    std::this_thread::sleep_for(milliseconds(2500));
    EXPECT_EQ(net.head(0), halted) << "the chain should halt with 2 of 3 signers stopped\n" << net.log(0);

    // They return: sealing resumes and the waiting transactions are sealed.
    ASSERT_TRUE(net.start(1, {0}));
    ASSERT_TRUE(net.start(2, {0, 1}));
    auto agreed = net.wait_agreement({0, 1, 2}, halted + 4, after(seconds(20)));
    ASSERT_TRUE(agreed) << net.logs();
    ASSERT_TRUE(eventually([&] { return all_applied({&a}, {0, 1, 2}); }, after(seconds(10)))) << net.logs();
    agreed = net.wait_agreement({0, 1, 2}, net.head(0) + 1, after(seconds(10)));
    ASSERT_TRUE(agreed) << net.logs();
    for (size_t i = 0; i < 3; ++i)
        EXPECT_TRUE(included_exactly_once(a.sent, net.tx_hashes(i, *agreed))) << "node " << i;
    std::cout << "quorum: halted at " << halted << ", resumed to " << *agreed << " after "
              << std::chrono::duration_cast<milliseconds>(Clock::now() - t0).count() << " ms\n";
}

TEST(NodeFaultsTest, PartitionIntoHalvesHealsOntoOneChain) {
    const auto t0 = Clock::now();
    Devnet net({.signers = 4, .senders = 2});
    ASSERT_TRUE(net.start(0, {}));
    ASSERT_TRUE(net.start(1, {0}));
    ASSERT_TRUE(net.start(2, {}));
    ASSERT_TRUE(net.start(3, {2}));
    // The only link between the halves {0, 1} and {2, 3}: node 2 dials node 0.
    ASSERT_EQ(net.call(2, "admin_addPeer", {net.p2p_address(0)}), json(true));
    ASSERT_TRUE(net.wait_agreement({0, 1, 2, 3}, 4, after(seconds(15)))) << net.logs();

    ASSERT_EQ(net.call(2, "admin_removePeer", {net.p2p_address(0)}), json(true));
    ASSERT_TRUE(eventually([&] { return net.peer_count(0) == 1 && net.peer_count(2) == 1; }, after(seconds(5))))
        << net.logs();
    const uint64_t cut = net.head(0);
    std::vector<size_t> log_at_cut;
    for (size_t i = 0; i < 4; ++i) log_at_cut.push_back(net.log_size(i));
    Sender a(net, 0), b(net, 1);
    a.send(0, 5);  // into the left half
    b.send(3, 5);  // into the right half
    // Each half has 2 of 4 signers: it seals at most two blocks (EIP-225 recents) and stalls. Wait for both halves
    // to report the stall (a fixed sleep lets a loaded machine read a half while a block is still in flight).
    ASSERT_TRUE(eventually(
        [&] {
            return stalled(net, {0, 1}, {log_at_cut[0], log_at_cut[1]}) &&
                   stalled(net, {2, 3}, {log_at_cut[2], log_at_cut[3]});
        },
        after(seconds(20))))
        << net.logs();
    const uint64_t left = net.head(0), right = net.head(2);
    std::cout << "partition at " << cut << ": left head " << left << ", right head " << right << "\n";
    EXPECT_EQ(net.head(1), left);
    EXPECT_EQ(net.head(3), right);
    EXPECT_LE(left, cut + 3);
    EXPECT_LE(right, cut + 3);

    ASSERT_EQ(net.call(2, "admin_addPeer", {net.p2p_address(0)}), json(true));
    auto agreed = net.wait_agreement({0, 1, 2, 3}, std::max(left, right) + 3, after(seconds(20)));
    ASSERT_TRUE(agreed) << net.logs();
    ASSERT_TRUE(eventually([&] { return all_applied({&a, &b}, {0, 1, 2, 3}); }, after(seconds(15)))) << net.logs();
    agreed = net.wait_agreement({0, 1, 2, 3}, net.head(0) + 1, after(seconds(10)));
    ASSERT_TRUE(agreed) << net.logs();
    for (size_t i = 0; i < 4; ++i)
        EXPECT_TRUE(included_exactly_once(concat({&a, &b}), net.tx_hashes(i, *agreed))) << "node " << i;
    std::cout << "partition healed onto block " << *agreed << " after "
              << std::chrono::duration_cast<milliseconds>(Clock::now() - t0).count() << " ms\n";
}

}  // namespace
}  // namespace swarm::test
