#include "chain/storage/chain_store.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>

#include "chain/block/execute.hpp"
#include "chain/state/state_root.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;
namespace fs = std::filesystem;

class TempDir {
  public:
    TempDir() {
        static int counter = 0;
        path_ = fs::temp_directory_path() /
                ("swarm-store-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(path_);
    }
    ~TempDir() { fs::remove_all(path_); }
    std::string str() const { return path_.string(); }

  private:
    fs::path path_;
};

/// A tiny chain of blocks built by executing transfers (no sealing needed at this layer).
class ChainStoreTest : public ::testing::Test {
  protected:
    ChainStoreTest() : alice(PrivateKey::from_seed("alice")) {
        config.chain_id = 1337;
        state.put_account(alice.address(), 0, uint256{1'000'000'000}, {}, {});
        genesis.header.state_root = state_root(state);
        genesis.header.gas_limit = 30'000'000;
        blocks.push_back(genesis);
        states.push_back(state);
    }

    /// Appends block n+1: a transfer to a fresh address and an SSTORE-free contract deploy every 2nd block.
    void extend() {
        const uint64_t number = blocks.back().header.number + 1;
        Transaction tx;
        if (number % 2 == 0) {
            // Creation whose initcode stores 1 at slot 0 and returns the one-byte code 0x00.
            tx.data = *from_hex("600160005560016000f3");
        } else {
            Address to;
            to.bytes[0] = static_cast<uint8_t>(number);
            tx.to = to;
            tx.value = 7;
        }
        append_block({tx});
    }

    /// Appends block n+1 with one call per (key, value) to `to`, whose code is kSlotWriter.
    void extend_writes(const Address& to, const std::vector<std::pair<uint64_t, uint64_t>>& writes) {
        std::vector<Transaction> txs;
        for (const auto& [key, value] : writes) {
            Transaction tx;
            tx.to = to;
            tx.data = bytes(64, 0);
            store_be(tx.data.data(), uint256{key});
            store_be(tx.data.data() + 32, uint256{value});
            txs.push_back(tx);
        }
        append_block(txs);
    }

    /// Appends block n+1 with the given transactions, filling in type, chain id, nonce, gas and signature.
    void append_block(std::vector<Transaction> txs) {
        Block b;
        b.header.parent_hash = blocks.back().hash();
        b.header.number = blocks.back().header.number + 1;
        b.header.gas_limit = 30'000'000;
        b.header.timestamp = b.header.number * 2;
        for (Transaction& tx : txs) {
            tx.type = TxType::kDynamicFee;
            tx.chain_id = 1337;
            tx.nonce = next_nonce++;
            tx.gas_limit = 100000;
            EXPECT_TRUE(sign_transaction(tx, alice).has_value());
        }
        State s = states.back();
        auto applied = apply_candidates(s, b.header, txs, config, nullptr);
        EXPECT_EQ(applied.included.size(), txs.size());
        b.transactions = applied.included;
        b.header.gas_used = applied.gas_used;
        b.header.transactions_root = transactions_root(b.transactions);
        b.header.receipts_root = receipts_root(applied.receipts);
        b.header.logs_bloom = block_bloom(applied.receipts);
        b.header.state_root = state_root(s);
        blocks.push_back(b);
        states.push_back(std::move(s));
        receipts.push_back(applied.receipts);
    }

    /// Commits block i as the new head on top of block i-1.
    void commit_head(ChainStore& store, size_t i) {
        BlockCommit c;
        c.block = &blocks[i];
        if (i > 0) c.receipts = receipts[i - 1];
        c.total_difficulty = uint256{i + 1};
        HeadUpdate u;
        u.added.push_back(&blocks[i]);
        u.old_state = i > 0 ? &states[i - 1] : nullptr;
        u.new_state = &states[i];
        c.head = std::move(u);
        auto r = store.commit(c);
        ASSERT_TRUE(r.has_value()) << to_string(r.error());
    }

    /// Runtime code: SSTORE(calldata[0:32], calldata[32:64]).
    static constexpr const char* kSlotWriter = "6020356000355500";

    PrivateKey alice;
    uint64_t next_nonce = 0;
    ChainConfig config;
    State state;
    Block genesis;
    std::vector<Block> blocks;
    std::vector<State> states;
    std::vector<std::vector<Receipt>> receipts;
};

TEST_F(ChainStoreTest, ReopenRestoresHeadBlocksAndState) {
    TempDir dir;
    for (int i = 0; i < 6; ++i) extend();
    {
        auto store = ChainStore::open(dir.str());
        ASSERT_TRUE(store.has_value()) << to_string(store.error());
        for (size_t i = 0; i < blocks.size(); ++i) commit_head(**store, i);
    }
    auto store = ChainStore::open(dir.str(), {.create_if_missing = false});
    ASSERT_TRUE(store.has_value()) << to_string(store.error());
    auto head = (*store)->head_hash();
    ASSERT_TRUE(head.has_value() && head->has_value());
    EXPECT_EQ(**head, blocks.back().hash());
    for (size_t i = 0; i < blocks.size(); ++i) {
        auto b = (*store)->read_block(blocks[i].hash());
        ASSERT_TRUE(b.has_value() && b->has_value());
        EXPECT_EQ(**b, blocks[i]);
        auto c = (*store)->canonical_hash(i);
        ASSERT_TRUE(c.has_value() && c->has_value());
        EXPECT_EQ(**c, blocks[i].hash());
        EXPECT_EQ(*(*store)->total_difficulty(blocks[i].hash()).value(), uint256{i + 1});
    }
    auto r = (*store)->read_receipts(blocks[3].hash());
    ASSERT_TRUE(r.has_value() && r->has_value());
    EXPECT_EQ(**r, receipts[2]);
    auto loc = (*store)->tx_location(transaction_hash(blocks[4].transactions[0]));
    ASSERT_TRUE(loc.has_value() && loc->has_value());
    EXPECT_EQ(**loc, (TxLocation{4, 0}));
    auto s = (*store)->load_state();
    ASSERT_TRUE(s.has_value()) << to_string(s.error());
    EXPECT_EQ(state_root(*s), blocks.back().header.state_root) << "state restored without re-execution";
}

TEST_F(ChainStoreTest, PersistsOnlyChangedSlotsOfALargeStorageExactly) {
    // A contract with committed storage whose slots are rewritten, zeroed, re-created and written twice in a
    // block: the persisted head state must equal the executed one slot by slot (the store writes only the
    // slots each block changed, chain/state/state_root.hpp).
    Address writer;
    writer.bytes[19] = 0x77;
    std::map<uint256, uint256> initial;
    for (uint64_t k = 1; k <= 50; ++k) initial[uint256{k}] = uint256{k * 10};
    states[0].put_account(writer, 1, uint256{}, *from_hex(kSlotWriter), initial);
    blocks[0].header.state_root = state_root(states[0]);
    extend_writes(writer, {{1, 9}, {2, 0}, {60, 8}});
    extend_writes(writer, {{60, 0}, {3, 0}, {61, 1}, {61, 2}});
    extend_writes(writer, {{2, 5}, {4, 4}});
    extend();
    extend_writes(writer, {{5, 0}, {62, 3}, {62, 0}});
    TempDir dir;
    {
        auto store = ChainStore::open(dir.str());
        ASSERT_TRUE(store.has_value()) << to_string(store.error());
        for (size_t i = 0; i < blocks.size(); ++i) commit_head(**store, i);
    }
    auto store = ChainStore::open(dir.str(), {.create_if_missing = false});
    ASSERT_TRUE(store.has_value()) << to_string(store.error());
    auto s = (*store)->load_state();
    ASSERT_TRUE(s.has_value()) << to_string(s.error());
    EXPECT_EQ(state_root(*s), blocks.back().header.state_root);
    const State& head = states.back();
    EXPECT_EQ(head.get_storage(writer, uint256{1}), uint256{9});
    EXPECT_EQ(head.get_storage(writer, uint256{2}), uint256{5});
    EXPECT_EQ(head.get_storage(writer, uint256{61}), uint256{2});
    for (uint64_t k = 1; k <= 64; ++k)
        EXPECT_EQ(s->get_storage(writer, uint256{k}), head.get_storage(writer, uint256{k})) << "slot " << k;
}

TEST_F(ChainStoreTest, MissingLastBatchLeavesPreviousHeadIntact) {
    TempDir dir;
    for (int i = 0; i < 4; ++i) extend();
    {
        auto store = ChainStore::open(dir.str());
        ASSERT_TRUE(store.has_value());
        // The process "dies" before the batch of the last block: it is never written.
        for (size_t i = 0; i + 1 < blocks.size(); ++i) commit_head(**store, i);
    }
    auto store = ChainStore::open(dir.str());
    ASSERT_TRUE(store.has_value());
    EXPECT_EQ(*(*store)->head_hash().value(), blocks[blocks.size() - 2].hash());
    auto s = (*store)->load_state();
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(state_root(*s), blocks[blocks.size() - 2].header.state_root);
    EXPECT_FALSE((*store)->read_block(blocks.back().hash()).value().has_value());
    // Resuming writes the missing block on top.
    commit_head(**store, blocks.size() - 1);
    EXPECT_EQ(state_root((*store)->load_state().value()), blocks.back().header.state_root);
}

TEST_F(ChainStoreTest, ReorgMovesCanonicalEntriesAndTxLookups) {
    TempDir dir;
    for (int i = 0; i < 3; ++i) extend();
    auto store = ChainStore::open(dir.str());
    ASSERT_TRUE(store.has_value());
    for (size_t i = 0; i < blocks.size(); ++i) commit_head(**store, i);
    // Reorg back to block 1 as head (a side block on top of genesis would be the same mechanism).
    BlockCommit c;
    c.block = &blocks[1];
    c.receipts = receipts[0];
    c.total_difficulty = 100;
    HeadUpdate u;
    u.removed = {&blocks[2], &blocks[3]};
    u.added = {&blocks[1]};
    u.old_state = &states[3];
    u.new_state = &states[1];
    c.head = u;
    ASSERT_TRUE((*store)->commit(c).has_value());
    EXPECT_EQ(*(*store)->head_hash().value(), blocks[1].hash());
    EXPECT_FALSE((*store)->canonical_hash(3).value().has_value());
    EXPECT_FALSE((*store)->tx_location(transaction_hash(blocks[3].transactions[0])).value().has_value());
    EXPECT_TRUE((*store)->tx_location(transaction_hash(blocks[1].transactions[0])).value().has_value());
    EXPECT_EQ(state_root((*store)->load_state().value()), blocks[1].header.state_root)
        << "accounts and slots created after block 1 were deleted";
    EXPECT_TRUE((*store)->read_block(blocks[3].hash()).value().has_value()) << "side blocks stay readable";
}

TEST_F(ChainStoreTest, ReadOnlyOpensALockedDatabaseAsSnapshot) {
    TempDir dir;
    extend();
    auto writer = ChainStore::open(dir.str());
    ASSERT_TRUE(writer.has_value());
    commit_head(**writer, 0);
    commit_head(**writer, 1);
    auto second = ChainStore::open(dir.str());
    ASSERT_FALSE(second.has_value());
    EXPECT_EQ(second.error(), StorageError::kLocked);

    auto reader = ChainStore::open(dir.str(), {.read_only = true});
    ASSERT_TRUE(reader.has_value()) << to_string(reader.error());
    EXPECT_TRUE((*reader)->read_only());
    EXPECT_EQ(*(*reader)->head_hash().value(), blocks[1].hash());
    BlockCommit c;
    c.block = &blocks[1];
    EXPECT_EQ((*reader)->commit(c).error(), StorageError::kReadOnly);
}

TEST_F(ChainStoreTest, OpenWithoutCreateFailsOnMissingDatabase) {
    TempDir dir;
    auto s = ChainStore::open(dir.str(), {.create_if_missing = false});
    ASSERT_FALSE(s.has_value());
    EXPECT_EQ(s.error(), StorageError::kNotFound);
    auto ro = ChainStore::open(dir.str(), {.read_only = true});
    EXPECT_FALSE(ro.has_value());
}

TEST_F(ChainStoreTest, RejectsInconsistentCommit) {
    TempDir dir;
    auto store = ChainStore::open(dir.str());
    ASSERT_TRUE(store.has_value());
    BlockCommit c;
    EXPECT_EQ((*store)->commit(c).error(), StorageError::kInvalid);
    c.block = &blocks[0];
    c.head = HeadUpdate{};
    EXPECT_EQ((*store)->commit(c).error(), StorageError::kInvalid);
}

}  // namespace
