#include "chain/mempool/mempool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <string>
#include <thread>

#include "chain/execution/sender_cache.hpp"
#include "vm/crypto/keccak.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;

constexpr uint64_t kChainId = 1337;

class FakeAccounts : public AccountSource {
  public:
    uint64_t nonce(const Address& a) const override {
        auto it = nonces.find(a);
        return it == nonces.end() ? 0 : it->second;
    }
    uint256 balance(const Address& a) const override {
        auto it = balances.find(a);
        return it == balances.end() ? uint256{} : it->second;
    }
    std::map<Address, uint64_t> nonces;
    std::map<Address, uint256> balances;
};

PrivateKey key(int i) { return PrivateKey::from_seed("mempool test key " + std::to_string(i)); }

Address to_addr() {
    Address a;
    a.bytes[19] = 0x42;
    return a;
}

Transaction make_tx(const PrivateKey& k, uint64_t nonce, uint64_t max_fee = 0, uint64_t tip = 0,
                    uint64_t gas = 21000, uint64_t value = 0) {
    Transaction tx;
    tx.type = TxType::kDynamicFee;
    tx.chain_id = kChainId;
    tx.nonce = nonce;
    tx.max_fee_per_gas = uint256{max_fee};
    tx.max_priority_fee_per_gas = uint256{tip};
    tx.gas_limit = gas;
    tx.to = to_addr();
    tx.value = uint256{value};
    EXPECT_TRUE(sign_transaction(tx, k).has_value());
    return tx;
}

MempoolConfig config() {
    MempoolConfig c;
    c.chain_id = kChainId;
    c.block_gas_limit = 1'000'000;
    c.max_nonce_gap = 8;
    c.max_per_sender = 4;
    c.max_total = 10;
    return c;
}

class MempoolTest : public ::testing::Test {
  protected:
    MempoolTest() : pool(config()) {
        for (int i = 0; i < 8; ++i) accounts.balances[key(i).address()] = uint256{1'000'000'000'000ULL};
    }
    Result<AddOutcome, MempoolError> add(const Transaction& tx) { return pool.add(tx, accounts); }
    Mempool pool;
    FakeAccounts accounts;
};

TEST_F(MempoolTest, AddsAndListsExecutable) {
    auto r = add(make_tx(key(0), 0));
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(*r, AddOutcome::kAdded);
    EXPECT_EQ(pool.size(), 1u);
    EXPECT_EQ(pool.pending_count(), 1u);
    EXPECT_TRUE(pool.contains(transaction_hash(make_tx(key(0), 0))));
    ASSERT_TRUE(pool.get(transaction_hash(make_tx(key(0), 0))).has_value());
}

TEST_F(MempoolTest, AlreadyKnownIsAnOutcome) {
    const Transaction tx = make_tx(key(0), 0);
    ASSERT_EQ(*add(tx), AddOutcome::kAdded);
    auto r = add(tx);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(*r, AddOutcome::kAlreadyKnown);
    EXPECT_EQ(pool.size(), 1u);
}

TEST_F(MempoolTest, RejectsBadSignature) {
    Transaction tx = make_tx(key(0), 0);
    tx.r = uint256{};
    EXPECT_EQ(add(tx).error(), MempoolError::kBadSignature);
    Transaction high_s = make_tx(key(0), 0);
    high_s.s = kSecp256k1N - high_s.s;  // EIP-2: high s is not valid
    EXPECT_EQ(add(high_s).error(), MempoolError::kBadSignature);
}

TEST_F(MempoolTest, RejectsWrongChainId) {
    Transaction tx;
    tx.type = TxType::kDynamicFee;
    tx.chain_id = kChainId + 1;
    tx.gas_limit = 21000;
    tx.to = to_addr();
    ASSERT_TRUE(sign_transaction(tx, key(0)).has_value());
    EXPECT_EQ(add(tx).error(), MempoolError::kWrongChainId);

    Transaction unprotected;
    unprotected.type = TxType::kLegacy;
    unprotected.chain_id = std::nullopt;
    unprotected.gas_limit = 21000;
    unprotected.to = to_addr();
    ASSERT_TRUE(sign_transaction(unprotected, key(0)).has_value());
    EXPECT_EQ(add(unprotected).error(), MempoolError::kWrongChainId);
}

TEST_F(MempoolTest, RejectsStatelessInvalid) {
    EXPECT_EQ(add(make_tx(key(0), 0, 0, 0, 20'999)).error(), MempoolError::kInvalid);  // below intrinsic gas
    EXPECT_EQ(add(make_tx(key(0), 0, 1, 2)).error(), MempoolError::kInvalid);          // tip above fee cap
}

TEST_F(MempoolTest, RejectsNonceTooLow) {
    accounts.nonces[key(0).address()] = 5;
    EXPECT_EQ(add(make_tx(key(0), 4)).error(), MempoolError::kNonceTooLow);
    EXPECT_TRUE(add(make_tx(key(0), 5)).has_value());
}

TEST_F(MempoolTest, RejectsNonceGapBeyondLimit) {
    accounts.nonces[key(0).address()] = 2;
    EXPECT_TRUE(add(make_tx(key(0), 2 + 7)).has_value());  // gap 7 < 8: queued
    EXPECT_EQ(add(make_tx(key(0), 2 + 8)).error(), MempoolError::kNonceGap);
    EXPECT_EQ(pool.pending_count(), 0u);
    EXPECT_EQ(pool.size(), 1u);
}

TEST_F(MempoolTest, RejectsGasAboveBlockLimit) {
    EXPECT_TRUE(add(make_tx(key(0), 0, 0, 0, 1'000'000)).has_value());
    EXPECT_EQ(add(make_tx(key(0), 1, 0, 0, 1'000'001)).error(), MempoolError::kGasAboveBlockLimit);
}

TEST_F(MempoolTest, RejectsOversized) {
    MempoolConfig c = config();
    c.block_gas_limit = 30'000'000;
    Mempool big(c);
    Transaction tx;
    tx.type = TxType::kDynamicFee;
    tx.chain_id = kChainId;
    tx.gas_limit = 10'000'000;
    tx.to = to_addr();
    tx.data = bytes(128 * 1024, 0x01);
    ASSERT_TRUE(sign_transaction(tx, key(0)).has_value());
    EXPECT_EQ(big.add(tx, accounts).error(), MempoolError::kOversized);
    tx.data.resize(100 * 1024);
    ASSERT_TRUE(sign_transaction(tx, key(0)).has_value());
    EXPECT_TRUE(big.add(tx, accounts).has_value());
}

TEST_F(MempoolTest, RejectsInsufficientFunds) {
    const Address a = key(0).address();
    accounts.balances[a] = uint256{21000 * 10 + 5};
    EXPECT_EQ(add(make_tx(key(0), 0, 10, 0, 21000, 6)).error(), MempoolError::kInsufficientFunds);
    EXPECT_TRUE(add(make_tx(key(0), 0, 10, 0, 21000, 5)).has_value());
    // Zero gas price is allowed on a swarm chain: an empty account can send a zero-value transaction.
    const Address empty = key(9).address();
    EXPECT_EQ(accounts.balance(empty), uint256{});
    EXPECT_TRUE(add(make_tx(key(9), 0)).has_value());
    EXPECT_EQ(add(make_tx(key(9), 1, 1)).error(), MempoolError::kInsufficientFunds);
}

TEST_F(MempoolTest, ReplacementNeedsTenPercentOnBothFees) {
    ASSERT_EQ(*add(make_tx(key(0), 0, 100, 50)), AddOutcome::kAdded);
    EXPECT_EQ(add(make_tx(key(0), 0, 109, 60)).error(), MempoolError::kReplacementUnderpriced);
    EXPECT_EQ(add(make_tx(key(0), 0, 200, 54)).error(), MempoolError::kReplacementUnderpriced);
    auto r = add(make_tx(key(0), 0, 110, 55));
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(*r, AddOutcome::kReplaced);
    EXPECT_EQ(pool.size(), 1u);
    EXPECT_FALSE(pool.contains(transaction_hash(make_tx(key(0), 0, 100, 50))));
    const auto p = pool.pending();
    ASSERT_EQ(p.size(), 1u);
    EXPECT_EQ(p[0].max_fee_per_gas, uint256{110});
}

TEST_F(MempoolTest, ZeroPricedReplacementNeedsAStrictRaise) {
    ASSERT_TRUE(add(make_tx(key(0), 0, 0, 0, 21000)).has_value());
    EXPECT_EQ(add(make_tx(key(0), 0, 0, 0, 21001)).error(), MempoolError::kReplacementUnderpriced);
    EXPECT_EQ(*add(make_tx(key(0), 0, 1, 1, 21000)), AddOutcome::kReplaced);
}

TEST_F(MempoolTest, SenderLimit) {
    for (uint64_t n = 0; n < 4; ++n) ASSERT_TRUE(add(make_tx(key(0), n)).has_value());
    EXPECT_EQ(add(make_tx(key(0), 4)).error(), MempoolError::kSenderLimit);
    // A replacement does not grow the sender's count.
    EXPECT_EQ(*add(make_tx(key(0), 3, 10, 10)), AddOutcome::kReplaced);
    EXPECT_TRUE(add(make_tx(key(1), 0)).has_value());
}

TEST_F(MempoolTest, PoolFullRejectsNewButAcceptsReplacement) {
    for (int s = 0; s < 3; ++s)
        for (uint64_t n = 0; n < 3; ++n) ASSERT_TRUE(add(make_tx(key(s), n)).has_value());
    ASSERT_TRUE(add(make_tx(key(3), 0)).has_value());
    ASSERT_EQ(pool.size(), 10u);
    EXPECT_EQ(add(make_tx(key(4), 0)).error(), MempoolError::kPoolFull);
    EXPECT_EQ(*add(make_tx(key(0), 0, 5, 5)), AddOutcome::kReplaced);
    EXPECT_EQ(pool.size(), 10u);
}

TEST_F(MempoolTest, PendingStopsAtGapAndFillsLater) {
    ASSERT_TRUE(add(make_tx(key(0), 0)).has_value());
    ASSERT_TRUE(add(make_tx(key(0), 2)).has_value());
    EXPECT_EQ(pool.pending_count(), 1u);
    ASSERT_TRUE(add(make_tx(key(0), 1)).has_value());
    EXPECT_EQ(pool.pending_count(), 3u);
    const auto p = pool.pending();
    ASSERT_EQ(p.size(), 3u);
    for (uint64_t i = 0; i < 3; ++i) EXPECT_EQ(p[i].nonce, i);
    EXPECT_EQ(pool.pending(2).size(), 2u);
    EXPECT_TRUE(pool.pending(0).empty());
}

TEST_F(MempoolTest, PendingOrderIsIndependentOfArrivalOrder) {
    std::vector<Transaction> txs;
    for (int s = 0; s < 3; ++s)
        for (uint64_t n = 0; n < 3; ++n) txs.push_back(make_tx(key(s), n));
    std::vector<Transaction> reference;
    Hash reference_digest;
    std::mt19937 rng(7);
    for (int round = 0; round < 5; ++round) {
        std::shuffle(txs.begin(), txs.end(), rng);
        Mempool p(config());
        for (const auto& tx : txs) ASSERT_TRUE(p.add(tx, accounts).has_value());
        auto pending = p.pending();
        ASSERT_EQ(pending.size(), 9u);
        if (round == 0) {
            reference = pending;
            reference_digest = p.digest();
            for (size_t i = 1; i < pending.size(); ++i) {
                const Address a = *recover_sender(pending[i - 1]);
                const Address b = *recover_sender(pending[i]);
                EXPECT_TRUE(a < b || (a == b && pending[i - 1].nonce + 1 == pending[i].nonce));
            }
        } else {
            EXPECT_EQ(pending, reference);
            EXPECT_EQ(p.digest(), reference_digest);
        }
    }
}

TEST_F(MempoolTest, DigestTracksPendingSet) {
    const Hash empty = pool.digest();
    EXPECT_EQ(empty, keccak256(bytes_view{}));
    const Transaction t0 = make_tx(key(0), 0);
    ASSERT_TRUE(add(t0).has_value());
    const Hash one = pool.digest();
    EXPECT_NE(one, empty);
    EXPECT_EQ(one, keccak256(transaction_hash(t0).view()));
    ASSERT_TRUE(add(make_tx(key(0), 5)).has_value());  // queued: not in the digest
    EXPECT_EQ(pool.digest(), one);
}

TEST_F(MempoolTest, RemoveIncludedDropsUsedNonces) {
    for (uint64_t n = 0; n < 3; ++n) ASSERT_TRUE(add(make_tx(key(0), n)).has_value());
    ASSERT_TRUE(add(make_tx(key(1), 0)).has_value());
    // The block carries key(0)'s nonce 0 and 1 (one of them a different transaction than ours) and a
    // transaction of a sender the pool does not know.
    const std::vector<Transaction> block{make_tx(key(0), 0), make_tx(key(0), 1, 7, 7), make_tx(key(5), 0)};
    EXPECT_EQ(pool.remove_included(block), 2u);
    EXPECT_EQ(pool.size(), 2u);
    const auto p = pool.pending();
    ASSERT_EQ(p.size(), 2u);
    EXPECT_EQ(p[0].nonce + p[1].nonce, 2u);  // key(0) nonce 2 and key(1) nonce 0 are executable
}

TEST_F(MempoolTest, ReinjectAfterReorg) {
    const std::vector<Transaction> removed{make_tx(key(0), 0), make_tx(key(0), 1), make_tx(key(1), 0)};
    // The new branch used key(1)'s nonce 0.
    accounts.nonces[key(1).address()] = 1;
    EXPECT_EQ(pool.reinject(removed, accounts), 2u);
    EXPECT_EQ(pool.pending_count(), 2u);
    EXPECT_EQ(pool.reinject(removed, accounts), 0u);
}

TEST_F(MempoolTest, AccountNonceAdvanceMakesQueuedPending) {
    ASSERT_TRUE(add(make_tx(key(0), 3)).has_value());
    EXPECT_EQ(pool.pending_count(), 0u);
    accounts.nonces[key(0).address()] = 3;
    ASSERT_TRUE(add(make_tx(key(0), 4)).has_value());
    EXPECT_EQ(pool.pending_count(), 2u);
}

TEST_F(MempoolTest, AddWithKnownSenderSkipsRecovery) {
    const Transaction tx = make_tx(key(0), 0);
    EXPECT_EQ(*pool.add(tx, key(0).address(), accounts), AddOutcome::kAdded);
    EXPECT_EQ(*pool.add(tx, accounts), AddOutcome::kAlreadyKnown);
}

TEST_F(MempoolTest, ConcurrentAddsAreSafe) {
    MempoolConfig c = config();
    c.max_total = 1000;
    c.max_per_sender = 64;
    c.max_nonce_gap = 64;
    Mempool p(c);
    std::vector<std::vector<Transaction>> per_thread(4);
    for (int t = 0; t < 4; ++t)
        for (uint64_t n = 0; n < 20; ++n) per_thread[t].push_back(make_tx(key(t), n));
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
        threads.emplace_back([&, t] {
            for (const auto& tx : per_thread[t]) {
                EXPECT_TRUE(p.add(tx, key(t).address(), accounts).has_value());
                (void)p.pending_count();
            }
        });
    }
    for (auto& th : threads) th.join();
    EXPECT_EQ(p.size(), 80u);
    EXPECT_EQ(p.pending_count(), 80u);
}

TEST_F(MempoolTest, FullPoolEvictsFarthestQueuedForExecutable) {
    for (int s = 0; s < 2; ++s)
        for (uint64_t n = 0; n < 4; ++n) ASSERT_TRUE(add(make_tx(key(s), n)).has_value());
    const Transaction near = make_tx(key(3), 2);
    const Transaction far = make_tx(key(3), 5);
    ASSERT_TRUE(add(near).has_value());
    ASSERT_TRUE(add(far).has_value());
    ASSERT_EQ(pool.size(), 10u);
    ASSERT_EQ(pool.pending_count(), 8u);

    // A queued newcomer never evicts.
    EXPECT_EQ(add(make_tx(key(4), 3)).error(), MempoolError::kPoolFull);
    // An executable one evicts key(3)'s nonce 5 (distance 5), then nonce 2.
    EXPECT_EQ(*add(make_tx(key(4), 0)), AddOutcome::kAdded);
    EXPECT_FALSE(pool.contains(transaction_hash(far)));
    EXPECT_TRUE(pool.contains(transaction_hash(near)));
    EXPECT_EQ(*add(make_tx(key(4), 1)), AddOutcome::kAdded);
    EXPECT_FALSE(pool.contains(transaction_hash(near)));
    EXPECT_EQ(pool.size(), 10u);
    EXPECT_EQ(pool.pending_count(), 10u);
    EXPECT_EQ(pool.evicted(), 2u);
    // Nothing queued and nobody cheaper: full.
    EXPECT_EQ(add(make_tx(key(4), 2)).error(), MempoolError::kPoolFull);
}

TEST_F(MempoolTest, FullPoolEvictsCheapestTailOfAnotherSender) {
    // key(0): nonces 0..3 at tip 5; key(1): 0..3 at tip 1 (its tail, nonce 3, is the cheapest); key(2): 0..1 at tip 3.
    for (uint64_t n = 0; n < 4; ++n) ASSERT_TRUE(add(make_tx(key(0), n, 10, 5)).has_value());
    for (uint64_t n = 0; n < 4; ++n) ASSERT_TRUE(add(make_tx(key(1), n, 10, 1)).has_value());
    for (uint64_t n = 0; n < 2; ++n) ASSERT_TRUE(add(make_tx(key(2), n, 10, 3)).has_value());
    ASSERT_EQ(pool.size(), 10u);
    // Paying no more than the cheapest tail: rejected.
    EXPECT_EQ(add(make_tx(key(5), 0, 10, 1)).error(), MempoolError::kPoolFull);
    EXPECT_EQ(*add(make_tx(key(5), 0, 10, 2)), AddOutcome::kAdded);
    EXPECT_FALSE(pool.contains(transaction_hash(make_tx(key(1), 3, 10, 1))));
    EXPECT_TRUE(pool.contains(transaction_hash(make_tx(key(1), 2, 10, 1))));
    EXPECT_EQ(pool.pending_count(), 10u);
    // key(2)'s own cheaper predecessor is never its victim: key(1)'s new tail (nonce 2, tip 1) goes instead.
    EXPECT_EQ(*add(make_tx(key(2), 2, 10, 9)), AddOutcome::kAdded);
    EXPECT_FALSE(pool.contains(transaction_hash(make_tx(key(1), 2, 10, 1))));
    EXPECT_TRUE(pool.contains(transaction_hash(make_tx(key(2), 1, 10, 3))));
    EXPECT_EQ(pool.pending_count(), 10u);
    EXPECT_EQ(pool.evicted(), 2u);
}

TEST_F(MempoolTest, EvictionTieGoesToTheHighestSenderAddress) {
    // Two senders each with one queued transaction at the same distance: the higher address loses it,
    // whichever arrived first.
    for (int order = 0; order < 2; ++order) {
        Mempool p(config());
        for (uint64_t n = 0; n < 4; ++n) ASSERT_TRUE(p.add(make_tx(key(0), n), accounts).has_value());
        for (uint64_t n = 0; n < 4; ++n) ASSERT_TRUE(p.add(make_tx(key(1), n), accounts).has_value());
        const Transaction qa = make_tx(key(2), 3);
        const Transaction qb = make_tx(key(3), 3);
        ASSERT_TRUE(p.add(order == 0 ? qa : qb, accounts).has_value());
        ASSERT_TRUE(p.add(order == 0 ? qb : qa, accounts).has_value());
        ASSERT_EQ(*p.add(make_tx(key(4), 0), accounts), AddOutcome::kAdded);
        const bool a_higher = key(3).address() < key(2).address();
        EXPECT_EQ(p.contains(transaction_hash(qa)), !a_higher) << "order " << order;
        EXPECT_EQ(p.contains(transaction_hash(qb)), a_higher) << "order " << order;
    }
}

TEST_F(MempoolTest, PendingNonceFollowsTheExecutableRun) {
    EXPECT_FALSE(pool.pending_nonce(key(0).address()).has_value());
    ASSERT_TRUE(add(make_tx(key(0), 2)).has_value());
    EXPECT_FALSE(pool.pending_nonce(key(0).address()).has_value()) << "only queued";
    ASSERT_TRUE(add(make_tx(key(0), 0)).has_value());
    EXPECT_EQ(pool.pending_nonce(key(0).address()), 1u);
    ASSERT_TRUE(add(make_tx(key(0), 1)).has_value());
    EXPECT_EQ(pool.pending_nonce(key(0).address()), 3u);
    EXPECT_FALSE(pool.pending_nonce(key(1).address()).has_value());
}

TEST_F(MempoolTest, AdmissionRemembersTheSenderForBlockExecution) {
    const Transaction tx = make_tx(key(6), 0);
    ASSERT_TRUE(add(tx).has_value());
    const auto cached = SenderCache::global().find(transaction_hash(tx));
    ASSERT_TRUE(cached.has_value());
    EXPECT_EQ(*cached, key(6).address());
}

TEST(SenderCacheTest, RecoversOnMissAndKeepsTwoGenerations) {
    SenderCache cache(2);
    std::vector<Transaction> txs;
    for (uint64_t n = 0; n < 5; ++n) txs.push_back(make_tx(key(0), n));
    for (const auto& tx : txs) {
        auto r = cache.recover(tx, transaction_hash(tx));
        ASSERT_TRUE(r.has_value());
        EXPECT_EQ(*r, key(0).address());
    }
    EXPECT_LE(cache.size(), 4u);
    EXPECT_TRUE(cache.find(transaction_hash(txs[4])).has_value());
    EXPECT_FALSE(cache.find(transaction_hash(txs[0])).has_value());
    Transaction bad = txs[0];
    bad.r = uint256{};
    EXPECT_FALSE(cache.recover(bad, transaction_hash(bad)).has_value());
    EXPECT_FALSE(cache.find(transaction_hash(bad)).has_value());
}

TEST(MempoolErrorTest, EveryErrorHasAName) {
    for (int e = 0; e <= static_cast<int>(MempoolError::kInsufficientFunds); ++e) {
        EXPECT_NE(to_string(static_cast<MempoolError>(e)), "unknown mempool error");
    }
    EXPECT_EQ(to_string(AddOutcome::kAlreadyKnown), "already known");
}

}  // namespace
