#include "chain/block/execute.hpp"

#include <gtest/gtest.h>

#include "chain/state/state_root.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;

class ExecuteBlockTest : public ::testing::Test {
  protected:
    ExecuteBlockTest() : alice(PrivateKey::from_seed("alice")) {
        bob.bytes[0] = 0xb0;
        config.chain_id = 1337;
        parent.put_account(alice.address(), 0, uint256{1'000'000'000}, {}, {});
    }

    Transaction transfer(uint64_t nonce, uint64_t value) const {
        Transaction tx;
        tx.type = TxType::kDynamicFee;
        tx.chain_id = 1337;
        tx.nonce = nonce;
        tx.gas_limit = 21000;
        tx.to = bob;
        tx.value = value;
        EXPECT_TRUE(sign_transaction(tx, alice).has_value());
        return tx;
    }

    /// A block whose header commitments are filled in from a trial execution.
    Block make_block(std::vector<Transaction> txs) const {
        Block b;
        b.header.number = 1;
        b.header.gas_limit = 30'000'000;
        b.header.timestamp = 10;
        b.transactions = std::move(txs);
        State s = parent;
        auto applied = apply_candidates(s, b.header, b.transactions, config, nullptr);
        EXPECT_EQ(applied.included.size(), b.transactions.size());
        b.header.transactions_root = transactions_root(b.transactions);
        b.header.receipts_root = receipts_root(applied.receipts);
        b.header.logs_bloom = block_bloom(applied.receipts);
        b.header.gas_used = applied.gas_used;
        b.header.state_root = state_root(s);
        return b;
    }

    PrivateKey alice;
    Address bob;
    ChainConfig config;
    State parent;
};

TEST_F(ExecuteBlockTest, ValidBlockExecutes) {
    const Block b = make_block({transfer(0, 10), transfer(1, 20)});
    State s = parent;
    auto r = execute_block(s, b, config, nullptr);
    ASSERT_TRUE(r.has_value()) << to_string(r.error());
    EXPECT_EQ(r->gas_used, 42000u);
    ASSERT_EQ(r->receipts.size(), 2u);
    EXPECT_EQ(r->receipts[1].cumulative_gas_used, 42000u);
    EXPECT_EQ(r->senders[0], alice.address());
    EXPECT_EQ(s.find(bob)->balance, uint256{30});
    EXPECT_EQ(r->state_root, b.header.state_root);
}

TEST_F(ExecuteBlockTest, ReportsEachMismatch) {
    const Block good = make_block({transfer(0, 10)});
    auto run = [&](const Block& b) {
        State s = parent;
        return execute_block(s, b, config, nullptr);
    };
    Block b = good;
    b.header.state_root.bytes[0] ^= 1;
    EXPECT_EQ(run(b).error().error, BlockError::kBadStateRoot);
    b = good;
    b.header.gas_used += 1;
    EXPECT_EQ(run(b).error().error, BlockError::kBadGasUsed);
    b = good;
    b.header.receipts_root.bytes[0] ^= 1;
    EXPECT_EQ(run(b).error().error, BlockError::kBadReceiptsRoot);
    b = good;
    b.header.logs_bloom.bytes[0] ^= 1;
    EXPECT_EQ(run(b).error().error, BlockError::kBadLogsBloom);
    b = good;
    b.header.transactions_root.bytes[0] ^= 1;
    EXPECT_EQ(run(b).error().error, BlockError::kBadTransactionsRoot);
}

TEST_F(ExecuteBlockTest, ReportsTheOffendingTransactionIndex) {
    Block b = make_block({transfer(0, 10)});
    b.transactions.push_back(transfer(5, 1));  // nonce gap
    b.header.transactions_root = transactions_root(b.transactions);
    State s = parent;
    auto r = execute_block(s, b, config, nullptr);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().error, BlockError::kTransactionRejected);
    EXPECT_EQ(r.error().tx_index, 1u);
    EXPECT_EQ(r.error().validation, TxValidationError::kNonceTooHigh);
    EXPECT_NE(to_string(r.error()).find("index 1"), std::string::npos);
}

TEST_F(ExecuteBlockTest, ApplyCandidatesSkipsInvalidInOrder) {
    Header h;
    h.number = 1;
    h.gas_limit = 30'000'000;
    State s = parent;
    Transaction wrong_chain = transfer(1, 1);
    wrong_chain.chain_id = 1;
    ASSERT_TRUE(sign_transaction(wrong_chain, alice).has_value());
    const std::vector<Transaction> c{transfer(0, 1), transfer(0, 2), wrong_chain, transfer(1, 3)};
    auto a = apply_candidates(s, h, c, config, nullptr);
    ASSERT_EQ(a.included.size(), 2u);
    EXPECT_EQ(a.included[0], c[0]);
    EXPECT_EQ(a.included[1], c[3]);
    EXPECT_EQ(s.find(bob)->balance, uint256{4});
}

}  // namespace
