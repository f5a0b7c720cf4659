#include "chain/blockchain/blockchain.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>

namespace {

using namespace swarm;
using namespace swarm::chain;
namespace fs = std::filesystem;

/// A 3-signer Clique chain built in-process. Signers are addressed by their sorted index, so "in turn for
/// block n" is index n % 3.
class BlockchainTest : public ::testing::Test {
  protected:
    BlockchainTest() : alice(PrivateKey::from_seed("alice")) {
        for (const char* seed : {"signer-a", "signer-b", "signer-c"}) keys.push_back(PrivateKey::from_seed(seed));
        std::sort(keys.begin(), keys.end(),
                  [](const PrivateKey& a, const PrivateKey& b) { return a.address() < b.address(); });
        genesis.config.chain_id = 1337;
        genesis.config.clique.period = 2;
        genesis.timestamp = 1000;
        for (const auto& k : keys) genesis.signers.push_back(k.address());
        genesis.alloc[alice.address()].balance = uint256{1'000'000'000'000ULL};
        bob.bytes[0] = 0xb0;
        node = open_node();
    }

    std::unique_ptr<Blockchain> open_node(ChainStore* store = nullptr) {
        auto bc = Blockchain::open(genesis, store);
        EXPECT_TRUE(bc.has_value()) << bc.error().message;
        return bc ? std::move(*bc) : nullptr;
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

    /// Builds the next block of `bc` sealed by signer `index`, imports it into `bc`, and returns it.
    Block extend(Blockchain& bc, size_t index, std::vector<Transaction> txs = {}) {
        const Header head = bc.head();
        auto b = bc.build_block(txs, head.timestamp + 2, keys[index]);
        EXPECT_TRUE(b.has_value()) << (b ? "" : to_string(b.error()));
        auto r = bc.import_block(*b);
        EXPECT_TRUE(r.has_value()) << (r ? "" : to_string(r.error()));
        return *b;
    }

    /// Re-seals `b` with signer key `key` after the caller changed its header.
    static Block resealed(Block b, const PrivateKey& key) {
        EXPECT_TRUE(clique::seal(b.header, key).has_value());
        return b;
    }

    ImportError import_error(const Block& b) {
        auto r = node->import_block(b);
        EXPECT_FALSE(r.has_value());
        return r ? ImportError::kStorage : r.error().error;
    }

    PrivateKey alice;
    Address bob;
    std::vector<PrivateKey> keys;
    Genesis genesis;
    std::unique_ptr<Blockchain> node;
};

TEST_F(BlockchainTest, InTurnAndOutOfTurnDifficulties) {
    const Block b1 = extend(*node, 1);  // 1 % 3 == 1: in turn
    EXPECT_EQ(b1.header.difficulty, uint256{2});
    const Block b2 = extend(*node, 0);  // in turn would be index 2
    EXPECT_EQ(b2.header.difficulty, uint256{1});
    EXPECT_EQ(node->head().number, 2u);
    EXPECT_EQ(*node->total_difficulty(b2.hash()), uint256{1 + 2 + 1});
    EXPECT_EQ(*node->sealer(b2.hash()), keys[0].address());
}

TEST_F(BlockchainTest, IncludesValidTransactionsAndSkipsInvalidOnes) {
    Transaction bad_sig = transfer(1, 5);
    bad_sig.r = 0;
    const Block b = extend(*node, 1, {transfer(0, 10), bad_sig, transfer(2, 1), transfer(1, 20)});
    ASSERT_EQ(b.transactions.size(), 2u) << "bad signature and nonce gap skipped, order kept";
    EXPECT_EQ(b.transactions[1].nonce, 1u);
    EXPECT_EQ(node->balance(bob), uint256{30});
    EXPECT_EQ(node->nonce(alice.address()), 2u);
    auto loc = node->tx_lookup(transaction_hash(b.transactions[1]));
    ASSERT_TRUE(loc.has_value());
    EXPECT_EQ(loc->block_hash, b.hash());
    EXPECT_EQ(loc->index, 1u);
    auto receipts = node->receipts(b.hash());
    ASSERT_TRUE(receipts.has_value());
    EXPECT_EQ(receipts->back().cumulative_gas_used, 42000u);
    EXPECT_EQ(node->block_by_number(1)->hash(), b.hash());
}

TEST_F(BlockchainTest, BuiltBlockIsImportedWithoutReexecutionAndOthersAreExecuted) {
    // Built and imported by the same node: the stored result equals a fresh execution on another node.
    auto other = open_node();
    const Block b1 = extend(*node, 1, {transfer(0, 10), transfer(1, 20)});
    ASSERT_TRUE(other->import_block(b1).has_value());
    EXPECT_EQ(node->head().state_root, other->head().state_root);
    EXPECT_EQ(node->balance(bob), uint256{30});
    EXPECT_EQ(*node->receipts(b1.hash()), *other->receipts(b1.hash()));

    // A built block that is not the one imported next must not leak into that import: build a block with a
    // transfer, import a different block (empty, same height) instead, then the built one as a competitor.
    auto built = node->build_block({transfer(2, 5)}, node->head().timestamp + 2, keys[2]);
    ASSERT_TRUE(built.has_value());
    auto empty = other->build_block({}, other->head().timestamp + 2, keys[2]);
    ASSERT_TRUE(empty.has_value());
    ASSERT_NE(empty->hash(), built->hash());
    ASSERT_TRUE(node->import_block(*empty).has_value());
    EXPECT_EQ(node->head().hash(), empty->hash());
    EXPECT_EQ(node->balance(bob), uint256{30}) << "the empty block's state, not the built one's";
    auto r = node->import_block(*built);
    ASSERT_TRUE(r.has_value()) << to_string(r.error());
    EXPECT_EQ(node->nonce(alice.address()), r->status == ImportStatus::kSideChain ? 2u : 3u);
}

TEST_F(BlockchainTest, ImportingTwiceIsAlreadyKnown) {
    const Block b1 = extend(*node, 1);
    auto r = node->import_block(b1);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->status, ImportStatus::kAlreadyKnown);
}

TEST_F(BlockchainTest, EqualForkResolvedByEip3436WhateverTheOrder) {
    // Two out-of-turn blocks at height 1 (total difficulty 2 each): sealer index 0 scores (1 - 0) % 3 = 1,
    // index 2 scores (1 - 2) mod 3 = 2, so EIP-3436 rule 3 prefers index 2's block.
    auto other = open_node();
    const Block by0 = extend(*node, 0);
    const Block by2 = extend(*other, 2);
    ASSERT_EQ(by0.header.difficulty, by2.header.difficulty);

    auto r = node->import_block(by2);
    ASSERT_TRUE(r.has_value()) << to_string(r.error());
    EXPECT_EQ(r->status, ImportStatus::kReorg);
    EXPECT_EQ(node->head().hash(), by2.hash());
    ASSERT_EQ(r->removed.size(), 1u);
    EXPECT_EQ(r->removed[0], by0.hash());

    auto s = other->import_block(by0);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->status, ImportStatus::kSideChain);
    EXPECT_EQ(other->head().hash(), by2.hash()) << "both nodes agree";
}

TEST_F(BlockchainTest, HeavierBranchReorgsAndReportsRemovedBlocks) {
    Transaction tx = transfer(0, 99);
    const Block b1 = extend(*node, 1, {tx});  // td 3
    const Block b2 = extend(*node, 0);        // td 4
    std::vector<Hash> removed_seen;
    Hash new_head_seen;
    node->on_new_head([&](const Block& head, const std::vector<Block>& removed) {
        new_head_seen = head.hash();
        removed_seen.clear();
        for (const Block& b : removed) removed_seen.push_back(b.hash());
    });

    auto other = open_node();
    const Block c1 = extend(*other, 0);  // td 2
    const Block c2 = extend(*other, 2);  // td 4 (in turn)
    const Block c3 = extend(*other, 0);  // td 6 (in turn)

    auto r1 = node->import_block(c1);
    ASSERT_TRUE(r1.has_value());
    EXPECT_EQ(r1->status, ImportStatus::kSideChain);
    // Equal total difficulty and number: b2's sealer (index 0) scores (2 - 0) % 3 = 2 > c2's 0.
    auto r2 = node->import_block(c2);
    ASSERT_TRUE(r2.has_value());
    EXPECT_EQ(r2->status, ImportStatus::kSideChain);
    EXPECT_EQ(node->head().hash(), b2.hash());

    auto r3 = node->import_block(c3);
    ASSERT_TRUE(r3.has_value()) << to_string(r3.error());
    EXPECT_EQ(r3->status, ImportStatus::kReorg);
    EXPECT_EQ(r3->old_head, b2.hash());
    EXPECT_EQ(r3->new_head, c3.hash());
    EXPECT_EQ(r3->removed, (std::vector<Hash>{b2.hash(), b1.hash()}));
    EXPECT_EQ(new_head_seen, c3.hash());
    EXPECT_EQ(removed_seen, (std::vector<Hash>{b2.hash(), b1.hash()}));
    EXPECT_EQ(node->block_by_number(1)->hash(), c1.hash());
    EXPECT_FALSE(node->tx_lookup(transaction_hash(tx)).has_value()) << "b1's transaction left the chain";
    EXPECT_EQ(node->balance(bob), uint256{0}) << "state follows the new branch";
    EXPECT_TRUE(node->block_by_hash(b1.hash()).has_value()) << "side blocks stay known";
}

TEST_F(BlockchainTest, RejectsBlockFromNonSigner) {
    const PrivateKey mallory = PrivateKey::from_seed("mallory");
    auto built = node->build_block({}, genesis.timestamp + 2, mallory);
    ASSERT_FALSE(built.has_value());
    EXPECT_EQ(built.error(), BuildError::kNotASigner);
    auto other = open_node();
    Block b = extend(*other, 0);
    EXPECT_EQ(import_error(resealed(b, mallory)), ImportError::kNotASigner);
}

TEST_F(BlockchainTest, RejectsBadSeal) {
    auto other = open_node();
    Block b = extend(*other, 1);
    b.header.extra_data.back() = 9;
    EXPECT_EQ(import_error(b), ImportError::kBadSeal);
    Block cut = extend(*open_node(), 1);
    cut.header.extra_data.resize(clique::kExtraVanity + 10);
    EXPECT_EQ(import_error(cut), ImportError::kBadSeal);
}

TEST_F(BlockchainTest, RejectsSignerSealingTooOften) {
    extend(*node, 1);
    auto built = node->build_block({}, node->head().timestamp + 2, keys[1]);
    ASSERT_FALSE(built.has_value());
    EXPECT_EQ(built.error(), BuildError::kSignedRecently);
    // A block 2 by the same signer, crafted from a valid one (index 0 and 1 are both out of turn at 2).
    auto other = open_node();
    ASSERT_TRUE(other->import_block(*node->block_by_number(1)).has_value());
    Block b2 = extend(*other, 0);
    EXPECT_EQ(import_error(resealed(b2, keys[1])), ImportError::kSignedRecently);
    // With N = 3 the window is 2 blocks: index 1 may seal again at block 3.
    ASSERT_TRUE(node->import_block(b2).has_value());
    EXPECT_TRUE(node->build_block({}, node->head().timestamp + 2, keys[1]).has_value());
}

TEST_F(BlockchainTest, RejectsWrongStateRootAndOtherRoots) {
    auto other = open_node();
    const Block good = extend(*other, 1, {transfer(0, 10)});
    Block b = good;
    b.header.state_root.bytes[0] ^= 1;
    auto r = node->import_block(resealed(b, keys[1]));
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().error, ImportError::kBadStateRoot);
    EXPECT_EQ(r.error().execution->error, BlockError::kBadStateRoot);
    b = good;
    b.header.receipts_root.bytes[0] ^= 1;
    EXPECT_EQ(import_error(resealed(b, keys[1])), ImportError::kBadReceiptsRoot);
    b = good;
    b.transactions.clear();
    EXPECT_EQ(import_error(resealed(b, keys[1])), ImportError::kBadTxRoot);
    EXPECT_EQ(node->head().number, 0u) << "nothing imported";
    EXPECT_TRUE(node->import_block(good).has_value());
}

TEST_F(BlockchainTest, RejectsInvalidTransactionWithIndex) {
    auto other = open_node();
    Block b = extend(*other, 1, {transfer(0, 10)});
    b.transactions.push_back(transfer(7, 1));
    b.header.transactions_root = transactions_root(b.transactions);
    auto r = node->import_block(resealed(b, keys[1]));
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error().error, ImportError::kInvalidTx);
    EXPECT_EQ(r.error().tx_index, 1u);
    EXPECT_NE(to_string(r.error()).find("index 1"), std::string::npos);
}

TEST_F(BlockchainTest, RejectsWrongDifficultyTimestampAndUnknownParent) {
    auto other = open_node();
    Block b = extend(*other, 1);
    Block d = b;
    d.header.difficulty = 1;  // in turn must claim 2
    EXPECT_EQ(import_error(resealed(d, keys[1])), ImportError::kBadDifficulty);
    Block t = b;
    t.header.timestamp = genesis.timestamp + 1;
    EXPECT_EQ(import_error(resealed(t, keys[1])), ImportError::kBadTimestamp);
    Block p = b;
    p.header.parent_hash.bytes[0] ^= 1;
    EXPECT_EQ(import_error(resealed(p, keys[1])), ImportError::kUnknownParent);
    auto early = node->build_block({}, genesis.timestamp + 1, keys[1]);
    ASSERT_FALSE(early.has_value());
    EXPECT_EQ(early.error(), BuildError::kBadTimestamp);
}

TEST_F(BlockchainTest, CheckpointBlocksCarryTheSignerList) {
    genesis.config.clique.epoch = 2;
    node = open_node();
    extend(*node, 1);
    const Block b2 = extend(*node, 2);
    EXPECT_EQ(b2.header.extra_data, [&] {
        bytes e = checkpoint_extra_data(genesis.signers);
        std::copy(b2.header.extra_data.end() - 65, b2.header.extra_data.end(), e.end() - 65);
        return e;
    }());
    const Block b3 = extend(*node, 0);
    EXPECT_EQ(b3.header.extra_data.size(), clique::kExtraVanity + clique::kExtraSeal);
    EXPECT_EQ(node->head().number, 3u);
}

TEST_F(BlockchainTest, ReadersRunConcurrentlyWithImports) {
    auto other = open_node();
    std::vector<Block> blocks;
    for (uint64_t i = 0; i < 12; ++i) blocks.push_back(extend(*other, (i + 1) % 3, {transfer(i, 1)}));
    std::atomic<bool> done{false};
    std::atomic<uint64_t> max_seen{0};
    std::thread reader([&] {
        while (!done.load()) {
            const uint64_t n = node->head().number;
            const uint256 bal = node->balance(bob);
            EXPECT_LE(bal, uint256{12});
            max_seen = std::max<uint64_t>(max_seen.load(), n);
        }
    });
    for (const Block& b : blocks) ASSERT_TRUE(node->import_block(b).has_value());
    done = true;
    reader.join();
    EXPECT_EQ(node->head().number, 12u);
    EXPECT_EQ(node->balance(bob), uint256{12});
    EXPECT_LE(max_seen.load(), 12u);
}

TEST_F(BlockchainTest, OldBlocksLeaveMemoryButStayReadableFromTheStore) {
    const fs::path dir = fs::temp_directory_path() / ("swarm-blockchain-window-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    {
        StorageOptions options;
        options.sync = false;
        auto store = ChainStore::open(dir.string(), options);
        ASSERT_TRUE(store.has_value());
        auto bc = open_node(store->get());
        ASSERT_NE(bc, nullptr);
        const uint64_t blocks = Blockchain::kMemoryWindow + 40;
        std::vector<Block> made;
        for (uint64_t n = 1; n <= blocks; ++n) {
            std::vector<Transaction> txs;
            if (n % 50 == 1) txs.push_back(transfer(n / 50, 1));
            made.push_back(extend(*bc, n % 3, txs));
        }
        ASSERT_EQ(bc->head().number, blocks);
        // Block 1 and its transaction are far below the memory window: served by the store.
        auto b1 = bc->block_by_number(1);
        ASSERT_TRUE(b1.has_value());
        EXPECT_EQ(b1->hash(), made[0].hash());
        EXPECT_TRUE(bc->block_by_hash(made[0].hash()).has_value());
        EXPECT_TRUE(bc->receipts(made[0].hash()).has_value());
        EXPECT_TRUE(bc->total_difficulty(made[0].hash()).has_value());
        auto loc = bc->tx_lookup(transaction_hash(made[0].transactions.at(0)));
        ASSERT_TRUE(loc.has_value());
        EXPECT_EQ(loc->block_number, 1u);
        EXPECT_EQ(loc->block_hash, made[0].hash());
        EXPECT_EQ(bc->blocks_by_range(1, 3).size(), 3u);
        EXPECT_EQ(bc->balance(bob), uint256{(blocks + 49) / 50});
    }
    fs::remove_all(dir);
}

TEST_F(BlockchainTest, ResumesFromStoreWithoutReexecution) {
    const fs::path dir = fs::temp_directory_path() / ("swarm-blockchain-test-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    Hash head;
    {
        auto store = ChainStore::open(dir.string());
        ASSERT_TRUE(store.has_value());
        auto bc = open_node(store->get());
        ASSERT_NE(bc, nullptr);
        extend(*bc, 1, {transfer(0, 10)});
        extend(*bc, 2, {transfer(1, 20)});
        extend(*bc, 0);
        head = bc->head().hash();
    }
    {
        auto store = ChainStore::open(dir.string());
        ASSERT_TRUE(store.has_value());
        auto bc = open_node(store->get());
        ASSERT_NE(bc, nullptr);
        EXPECT_EQ(bc->head().hash(), head);
        EXPECT_EQ(bc->balance(bob), uint256{30});
        EXPECT_EQ(bc->nonce(alice.address()), 2u);
        ASSERT_TRUE(bc->tx_lookup(transaction_hash(bc->block_by_number(2)->transactions[0])).has_value());
        // The recents rule survives the restart: index 0 sealed block 3.
        EXPECT_EQ(bc->build_block({}, bc->head().timestamp + 2, keys[0]).error(), BuildError::kSignedRecently);
        extend(*bc, 1);
        EXPECT_EQ(bc->head().number, 4u);
    }
    {
        Genesis other_chain = genesis;
        other_chain.timestamp += 1;
        auto store = ChainStore::open(dir.string());
        ASSERT_TRUE(store.has_value());
        EXPECT_FALSE(Blockchain::open(other_chain, store->get()).has_value()) << "another genesis is refused";
    }
    fs::remove_all(dir);
}

}  // namespace
