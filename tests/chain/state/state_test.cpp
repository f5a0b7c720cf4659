#include "chain/state/state.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "chain/state/state_root.hpp"
#include "chain/trie/trie.hpp"
#include "vm/crypto/keccak.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;
using vm::AccessStatus;
using vm::StorageStatus;

Address addr(uint8_t last) {
    Address a;
    a.bytes[19] = last;
    return a;
}

const Address kAlice = addr(0xa1);
const Address kBob = addr(0xb0);

State with_alice() {
    State s;
    s.put_account(kAlice, 5, uint256{1000}, bytes{0x60, 0x00}, {{uint256{1}, uint256{11}}});
    return s;
}

TEST(StateTest, PutAccountSetsFieldsAndCodeHash) {
    const State s = with_alice();
    const Account* a = s.find(kAlice);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->nonce, 5u);
    EXPECT_EQ(a->balance, uint256{1000});
    EXPECT_EQ(a->code_hash, keccak256(bytes{0x60, 0x00}));
    EXPECT_EQ(s.get_storage(kAlice, 1), uint256{11});
    EXPECT_EQ(s.get_storage(kAlice, 2), uint256{0});
    EXPECT_EQ(s.find(kBob), nullptr);
    EXPECT_EQ(s.get_storage(kBob, 1), uint256{0});
}

TEST(StateTest, EmptyCodeHashConstantIsKeccakOfNothing) {
    EXPECT_EQ(kEmptyCodeHash, keccak256({}));
}

TEST(StateTest, RevertUndoesEveryKindOfChange) {
    State s = with_alice();
    const size_t cp = s.checkpoint();
    s.add_balance(kAlice, 5);
    ASSERT_TRUE(s.sub_balance(kAlice, 100));
    s.set_nonce(kAlice, 9);
    (void)s.set_storage(kAlice, 1, 12);
    (void)s.set_storage(kAlice, 3, 33);
    s.set_transient(kAlice, 1, 7);
    EXPECT_EQ(s.access_account(kBob), AccessStatus::cold);
    EXPECT_EQ(s.access_storage(kAlice, 1), AccessStatus::cold);
    s.add_balance(kBob, 1);
    s.set_code(kBob, bytes{0x00});
    s.mark_created(kBob);

    EXPECT_EQ(s.find(kAlice)->balance, uint256{905});
    EXPECT_EQ(s.find(kBob)->code->size(), 1u);
    s.revert(cp);

    const Account* a = s.find(kAlice);
    EXPECT_EQ(a->balance, uint256{1000});
    EXPECT_EQ(a->nonce, 5u);
    EXPECT_EQ(s.get_storage(kAlice, 1), uint256{11});
    EXPECT_EQ(s.get_storage(kAlice, 3), uint256{0});
    EXPECT_EQ(s.get_transient(kAlice, 1), uint256{0});
    EXPECT_EQ(s.find(kBob), nullptr) << "a created account disappears on revert";
    EXPECT_EQ(s.access_account(kBob), AccessStatus::cold) << "warm marks are reverted too (EIP-2929)";
    EXPECT_EQ(s.access_storage(kAlice, 1), AccessStatus::cold);
}

TEST(StateTest, NestedCheckpointsRevertInnerOnly) {
    State s = with_alice();
    const size_t outer = s.checkpoint();
    s.add_balance(kAlice, 1);
    const size_t inner = s.checkpoint();
    s.add_balance(kAlice, 10);
    (void)s.set_storage(kAlice, 1, 99);
    const size_t innermost = s.checkpoint();
    s.add_balance(kAlice, 100);
    s.revert(innermost);
    EXPECT_EQ(s.find(kAlice)->balance, uint256{1011});
    s.revert(inner);
    EXPECT_EQ(s.find(kAlice)->balance, uint256{1001});
    EXPECT_EQ(s.get_storage(kAlice, 1), uint256{11});
    s.add_balance(kAlice, 1000);
    s.revert(outer);
    EXPECT_EQ(s.find(kAlice)->balance, uint256{1000});
    // Reverting to the current checkpoint is a no-op.
    s.revert(s.checkpoint());
    EXPECT_EQ(s.find(kAlice)->balance, uint256{1000});
}

TEST(StateTest, SubBalanceRefusesOverdraft) {
    State s = with_alice();
    EXPECT_FALSE(s.sub_balance(kAlice, 1001));
    EXPECT_EQ(s.find(kAlice)->balance, uint256{1000});
    EXPECT_FALSE(s.sub_balance(kBob, 1));
    EXPECT_TRUE(s.sub_balance(kBob, 0));
    EXPECT_EQ(s.find(kBob), nullptr) << "a zero debit does not create the account";
}

TEST(StateTest, StorageStatusFollowsEip2200) {
    // Original values: slot 1 = 11 (non-zero), slot 2 = 0.
    State s = with_alice();
    EXPECT_EQ(s.set_storage(kAlice, 2, 0), StorageStatus::assigned);            // no-op
    EXPECT_EQ(s.set_storage(kAlice, 2, 5), StorageStatus::added);               // 0 -> 0 -> 5
    EXPECT_EQ(s.set_storage(kAlice, 2, 6), StorageStatus::assigned);            // dirty, 0 -> 5 -> 6
    EXPECT_EQ(s.set_storage(kAlice, 2, 0), StorageStatus::added_deleted);       // 0 -> 6 -> 0
    EXPECT_EQ(s.set_storage(kAlice, 1, 12), StorageStatus::modified);           // 11 -> 11 -> 12
    EXPECT_EQ(s.set_storage(kAlice, 1, 11), StorageStatus::modified_restored);  // 11 -> 12 -> 11
    EXPECT_EQ(s.set_storage(kAlice, 1, 0), StorageStatus::deleted);             // 11 -> 11 -> 0
    EXPECT_EQ(s.set_storage(kAlice, 1, 13), StorageStatus::deleted_added);      // 11 -> 0 -> 13
    EXPECT_EQ(s.set_storage(kAlice, 1, 0), StorageStatus::modified_deleted);    // 11 -> 13 -> 0
    EXPECT_EQ(s.set_storage(kAlice, 1, 11), StorageStatus::deleted_restored);   // 11 -> 0 -> 11
}

TEST(StateTest, FinalizeMakesCurrentValuesOriginal) {
    State s = with_alice();
    (void)s.set_storage(kAlice, 1, 12);
    s.finalize_transaction();
    // Next transaction: 12 is now the original, so writing 13 is a clean modification.
    EXPECT_EQ(s.set_storage(kAlice, 1, 13), StorageStatus::modified);
}

TEST(StateTest, FinalizeDeletesTouchedEmptyAccountsOnly) {
    State s;
    s.put_account(kAlice, 0, 0, {}, {});  // empty and untouched: survives (EIP-161 deletes touched ones)
    s.put_account(kBob, 0, 0, {}, {});
    s.add_balance(kBob, 0);     // touched, still empty
    s.add_balance(addr(3), 0);  // created by the touch, empty
    s.add_balance(addr(4), 1);  // created with a balance
    s.finalize_transaction();
    EXPECT_NE(s.find(kAlice), nullptr);
    EXPECT_EQ(s.find(kBob), nullptr);
    EXPECT_EQ(s.find(addr(3)), nullptr);
    EXPECT_NE(s.find(addr(4)), nullptr);
}

TEST(StateTest, FinalizeDeletesDestructedAndClearsTransactionSets) {
    State s = with_alice();
    s.add_balance(kBob, 50);
    s.set_nonce(kBob, 1);
    s.mark_created(kBob);
    EXPECT_TRUE(s.mark_destructed(kBob));
    EXPECT_FALSE(s.mark_destructed(kBob)) << "only the first SELFDESTRUCT counts";
    s.set_transient(kAlice, 1, 1);
    (void)s.access_account(kAlice);
    s.finalize_transaction();
    EXPECT_EQ(s.find(kBob), nullptr);
    EXPECT_EQ(s.get_transient(kAlice, 1), uint256{0}) << "EIP-1153: transient storage is per transaction";
    EXPECT_EQ(s.access_account(kAlice), AccessStatus::cold);
    EXPECT_FALSE(s.find(kAlice)->created);
}

TEST(StateTest, RevertedDestructionKeepsTheAccount) {
    State s = with_alice();
    s.mark_created(kAlice);
    const size_t cp = s.checkpoint();
    EXPECT_TRUE(s.mark_destructed(kAlice));
    s.revert(cp);
    s.finalize_transaction();
    EXPECT_NE(s.find(kAlice), nullptr);
}

TEST(StateTest, HasStorageSeesNonZeroSlots) {
    State s = with_alice();
    EXPECT_TRUE(s.has_storage(kAlice));
    (void)s.set_storage(kAlice, 1, 0);
    EXPECT_FALSE(s.has_storage(kAlice));
    EXPECT_FALSE(s.has_storage(kBob));
}

/// A committed store in memory, to check that State reads through a StateReader.
class MapReader final : public StateReader {
  public:
    std::optional<AccountData> read_account(const Address& a) const noexcept override {
        ++account_reads;
        if (a != kAlice) return std::nullopt;
        return AccountData{3, uint256{77}, kEmptyCodeHash, true};
    }
    uint256 read_storage(const Address& a, const uint256& key) const noexcept override {
        return a == kAlice && key == 9 ? uint256{99} : uint256{};
    }
    std::shared_ptr<const bytes> read_code(const Hash&) const noexcept override {
        return std::make_shared<const bytes>();
    }
    mutable int account_reads = 0;
};

TEST(StateTest, ReadsThroughTheBackingStoreOnce) {
    MapReader reader;
    State s(&reader);
    ASSERT_NE(s.find(kAlice), nullptr);
    EXPECT_EQ(s.find(kAlice)->balance, uint256{77});
    EXPECT_EQ(s.get_storage(kAlice, 9), uint256{99});
    EXPECT_EQ(s.set_storage(kAlice, 9, 0), StorageStatus::deleted) << "the committed value is the original";
    EXPECT_EQ(s.find(kBob), nullptr);
    EXPECT_EQ(s.find(kBob), nullptr);
    EXPECT_EQ(reader.account_reads, 2) << "hits and misses are both cached";
}

TEST(StateRootTest, EmptyStateHasTheEmptyTrieRoot) {
    EXPECT_EQ(state_root(State{}), kEmptyTrieRoot);
    EXPECT_EQ(storage_root(Account{}), kEmptyTrieRoot);
}

TEST(StateRootTest, ZeroSlotsDoNotCount) {
    State a = with_alice();
    State b = with_alice();
    (void)b.set_storage(kAlice, 5, 1);
    (void)b.set_storage(kAlice, 5, 0);
    EXPECT_EQ(state_root(a), state_root(b));
    (void)b.set_storage(kAlice, 5, 1);
    EXPECT_NE(state_root(a), state_root(b));
}

/// The pre-state of a state test whose transaction is invalid must hash to the post `hash` of that case (the
/// state is unchanged), which gives real-world vectors for the state root.
TEST(StateRootTest, MatchesFixturePreStateRoots) {
    namespace fs = std::filesystem;
    const fs::path file =
        fs::path(SWARM_FIXTURES_DIR) /
        "ethereum-tests/GeneralStateTests/stEIP3607/transactionCollidingWithNonEmptyAccount_init_Paris.json";
    std::ifstream in(file);
    ASSERT_TRUE(in.good()) << file;
    std::stringstream ss;
    ss << in.rdbuf();
    const auto doc = nlohmann::json::parse(ss.str());
    size_t checked = 0;
    for (const auto& [name, t] : doc.items()) {
        State s;
        for (const auto& [a, acc] : t.at("pre").items()) {
            std::map<uint256, uint256> storage;
            for (const auto& [k, v] : acc.at("storage").items())
                storage[*parse_uint256(k)] = *parse_uint256(v.get<std::string>());
            s.put_account(*Address::from_hex(a), parse_uint256(acc.at("nonce").get<std::string>())->low64(),
                          *parse_uint256(acc.at("balance").get<std::string>()),
                          *from_hex(acc.at("code").get<std::string>()), storage);
        }
        for (const auto& post : t.at("post").at("Cancun")) {
            if (!post.contains("expectException")) continue;
            EXPECT_EQ(state_root(s).hex(), post.at("hash").get<std::string>()) << name;
            ++checked;
        }
    }
    EXPECT_GT(checked, 0u);
}

}  // namespace

namespace {

/// The same accounts and current storage in a fresh State (no storage memos): the reference root.
Hash rebuilt_root(const State& s) {
    State fresh;
    for (const auto& [a, acc] : s.accounts()) {
        std::map<uint256, uint256> storage;
        for (const auto& [k, slot] : acc.storage) storage[k] = slot.current;
        fresh.put_account(a, acc.nonce, acc.balance, bytes(*acc.code), storage);
    }
    return state_root(fresh);
}

TEST(StateRootMemoTest, IncrementalRootsMatchARebuildThroughWritesRevertsAndCopies) {
    State s = with_alice();
    s.put_account(kBob, 0, uint256{1}, bytes{0x00}, {});
    for (uint64_t k = 0; k < 200; ++k) (void)s.set_storage(kBob, uint256{k}, uint256{k + 1});
    s.finalize_transaction();
    const Hash r0 = state_root(s);
    EXPECT_EQ(r0, rebuilt_root(s));
    ASSERT_NE(s.find(kBob)->storage_memo, nullptr);
    EXPECT_TRUE(s.find(kBob)->storage_dirty.empty());

    // A copy shares the memos; writing the copy leaves the original's root alone.
    State child = s;
    EXPECT_EQ(child.find(kBob)->storage_memo, s.find(kBob)->storage_memo);
    (void)child.set_storage(kBob, uint256{7}, uint256{});      // delete a slot
    (void)child.set_storage(kBob, uint256{500}, uint256{42});  // add one
    (void)child.set_storage(kBob, uint256{8}, uint256{9});     // modify one
    child.finalize_transaction();
    EXPECT_EQ(state_root(child), rebuilt_root(child));
    EXPECT_NE(state_root(child), r0);
    EXPECT_EQ(state_root(s), r0);

    // A reverted write is re-inserted with its restored value.
    const Hash before = state_root(child);
    const size_t cp = child.checkpoint();
    (void)child.set_storage(kBob, uint256{9}, uint256{999});
    (void)child.set_storage(kAlice, uint256{1}, uint256{});
    EXPECT_EQ(state_root(child), rebuilt_root(child));
    child.revert(cp);
    EXPECT_EQ(state_root(child), before);
    EXPECT_EQ(state_root(child), rebuilt_root(child));

    // Writing a value and writing it back is a no-op for the root.
    (void)child.set_storage(kBob, uint256{10}, uint256{1});
    (void)child.set_storage(kBob, uint256{10}, uint256{11});
    child.finalize_transaction();
    EXPECT_EQ(state_root(child), before);
}

}  // namespace
