// Five sealing swarm-node processes on loopback: 200 signed transfers from four senders, each sent through a
// different node's eth_sendRawTransaction, end up in one chain that all five nodes hold, each transaction
// exactly once, with equal block hashes and state roots.
#include <gtest/gtest.h>

#include <iostream>

#include "tests/integration/node/devnet.hpp"

namespace swarm::test {
namespace {

TEST(NodeAgreementTest, FiveNodesInclude200TransactionsExactlyOnce) {
    const auto t0 = Clock::now();
    Devnet net({.signers = 5, .senders = 4});
    for (size_t i = 0; i < 5; ++i) {
        std::vector<size_t> peers;
        for (size_t p = 0; p < i; ++p) peers.push_back(p);
        ASSERT_TRUE(net.start(i, peers));
    }
    ASSERT_TRUE(eventually(
        [&] {
            for (size_t i = 0; i < 5; ++i)
                if (net.peer_count(i) < 4) return false;
            return true;
        },
        after(std::chrono::seconds(15))))
        << net.logs();

    const Address sink = key_from_index(0x77, 0).address();
    std::vector<std::string> sent;
    for (uint64_t nonce = 0; nonce < 50; ++nonce) {
        for (size_t s = 0; s < 4; ++s) {
            const size_t via = (nonce + s) % 5;
            std::string error;
            std::string h = net.send(via, transfer(net.sender_keys[s], nonce, sink, 1 + nonce), &error);
            ASSERT_FALSE(h.empty()) << "sender " << s << " nonce " << nonce << " via node " << via << ": " << error;
            sent.push_back(h);
        }
    }
    ASSERT_EQ(sent.size(), 200u);

    // Every transaction has a receipt on every node.
    ASSERT_TRUE(eventually(
        [&] {
            for (size_t i = 0; i < 5; ++i)
                for (size_t s = 0; s < 4; ++s)
                    if (quantity(net.call(i, "eth_getTransactionCount",
                                          {net.sender_keys[s].address().hex(), "latest"})) != 50)
                        return false;
            return true;
        },
        after(std::chrono::seconds(60)), std::chrono::milliseconds(200)))
        << net.logs();

    const uint64_t tip = net.head(0);
    auto agreed = net.wait_agreement({0, 1, 2, 3, 4}, tip + 1, after(std::chrono::seconds(20)));
    ASSERT_TRUE(agreed) << net.logs();
    json ref = net.block(0, *agreed);
    for (size_t i = 1; i < 5; ++i) {
        json b = net.block(i, *agreed);
        EXPECT_EQ(b["hash"], ref["hash"]) << "node " << i;
        EXPECT_EQ(b["stateRoot"], ref["stateRoot"]) << "node " << i;
    }
    for (size_t i = 0; i < 5; ++i) {
        EXPECT_TRUE(included_exactly_once(sent, net.tx_hashes(i, *agreed))) << "node " << i;
        EXPECT_EQ(quantity(net.call(i, "eth_getBalance", {sink.hex(), "latest"})), 4u * (50u * 51u / 2u));
    }
    for (size_t k = 0; k < sent.size(); k += 37) {
        json r = net.call(static_cast<size_t>(k % 5), "eth_getTransactionReceipt", {sent[k]});
        ASSERT_TRUE(r.is_object()) << sent[k];
        EXPECT_EQ(r["status"], "0x1");
    }
    for (size_t i = 0; i < 5; ++i) EXPECT_EQ(net.stop(i), 0) << net.log(i);
    std::cout << "agreed on block " << *agreed << " (" << ref["hash"].get<std::string>() << ") in "
              << std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count() << " ms\n";
}

}  // namespace
}  // namespace swarm::test
