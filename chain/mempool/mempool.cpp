#include "chain/mempool/mempool.hpp"

#include <algorithm>

#include "chain/execution/sender_cache.hpp"
#include "vm/crypto/keccak.hpp"

namespace swarm::chain {

namespace {

/// EIP-4844: gas per blob.
constexpr uint64_t kGasPerBlob = 131072;

/// a * b, or nullopt when it does not fit in 256 bits.
std::optional<uint256> checked_mul(const uint256& a, const uint256& b) noexcept {
    if (!a || !b) return uint256{};
    if (b > uint256::max() / a) return std::nullopt;
    return a * b;
}

std::optional<uint256> checked_add(const uint256& a, const uint256& b) noexcept {
    bool carry = false;
    const uint256 s = add_with_carry(a, b, carry);
    if (carry) return std::nullopt;
    return s;
}

/// The most the transaction can take from its sender: gas_limit * max_fee + value + blob gas * blob fee cap.
std::optional<uint256> max_cost(const Transaction& tx) noexcept {
    auto gas = checked_mul(uint256{tx.gas_limit}, tx.max_fee_per_gas);
    if (!gas) return std::nullopt;
    auto cost = checked_add(*gas, tx.value);
    if (!cost) return std::nullopt;
    if (!tx.blob_versioned_hashes.empty()) {
        auto blob_gas = checked_mul(uint256{kGasPerBlob}, uint256{tx.blob_versioned_hashes.size()});
        if (!blob_gas) return std::nullopt;
        auto blob_fee = checked_mul(*blob_gas, tx.max_fee_per_blob_gas);
        if (!blob_fee) return std::nullopt;
        cost = checked_add(*cost, *blob_fee);
    }
    return cost;
}

/// True when `fresh` exceeds `old` strictly and by at least `percent` percent (rounded up).
bool bumped_enough(const uint256& old, const uint256& fresh, uint64_t percent) noexcept {
    if (fresh <= old) return false;
    auto scaled_old = checked_mul(old, uint256{100 + percent});
    if (!scaled_old) return false;
    auto scaled_new = checked_mul(fresh, uint256{100});
    // fresh * 100 overflowing means fresh is astronomically larger than old: bumped enough.
    return !scaled_new || *scaled_new >= *scaled_old;
}

}  // namespace

std::string_view to_string(MempoolError e) noexcept {
    switch (e) {
        case MempoolError::kBadSignature: return "bad signature";
        case MempoolError::kWrongChainId: return "wrong chain id";
        case MempoolError::kInvalid: return "invalid transaction";
        case MempoolError::kNonceTooLow: return "nonce too low";
        case MempoolError::kNonceGap: return "nonce too far ahead";
        case MempoolError::kGasAboveBlockLimit: return "gas limit above block gas limit";
        case MempoolError::kOversized: return "transaction too large";
        case MempoolError::kReplacementUnderpriced: return "replacement transaction underpriced";
        case MempoolError::kSenderLimit: return "too many transactions from sender";
        case MempoolError::kPoolFull: return "transaction pool full";
        case MempoolError::kInsufficientFunds: return "insufficient funds for gas * price + value";
    }
    return "unknown mempool error";
}

std::string_view to_string(AddOutcome o) noexcept {
    switch (o) {
        case AddOutcome::kAdded: return "added";
        case AddOutcome::kReplaced: return "replaced";
        case AddOutcome::kAlreadyKnown: return "already known";
    }
    return "unknown outcome";
}

Result<void, MempoolError> Mempool::check_stateless(const Transaction& tx, size_t encoded_size) const {
    if (encoded_size > config_.max_tx_bytes) return fail(MempoolError::kOversized);
    if (!tx.chain_id || *tx.chain_id != config_.chain_id) return fail(MempoolError::kWrongChainId);
    if (auto ok = check_transaction(tx, config_.chain_id); !ok) {
        return fail(ok.error() == TxError::kWrongChainId ? MempoolError::kWrongChainId : MempoolError::kInvalid);
    }
    return {};
}

Result<AddOutcome, MempoolError> Mempool::add(const Transaction& tx, const AccountSource& accounts) {
    const bytes encoded = encode_transaction(tx);
    if (auto ok = check_stateless(tx, encoded.size()); !ok) return fail(ok.error());
    const Hash hash = keccak256(encoded);
    auto sender = SenderCache::global().recover(tx, hash);
    if (!sender) return fail(MempoolError::kBadSignature);
    std::lock_guard lock(mutex_);
    return add_locked(tx, *sender, hash, accounts);
}

Result<AddOutcome, MempoolError> Mempool::add(const Transaction& tx, const Address& sender,
                                              const AccountSource& accounts) {
    const bytes encoded = encode_transaction(tx);
    if (auto ok = check_stateless(tx, encoded.size()); !ok) return fail(ok.error());
    const Hash hash = keccak256(encoded);
    SenderCache::global().remember(hash, sender);
    std::lock_guard lock(mutex_);
    return add_locked(tx, sender, hash, accounts);
}

uint64_t Mempool::pending_end(const SenderTxs& s) noexcept {
    uint64_t expect = s.account_nonce;
    for (auto it = s.by_nonce.find(expect); it != s.by_nonce.end() && it->first == expect; ++it) ++expect;
    return expect;
}

void Mempool::erase_locked(std::map<Address, SenderTxs>::iterator sit, uint64_t nonce) {
    auto it = sit->second.by_nonce.find(nonce);
    by_hash_.erase(it->second.hash);
    sit->second.by_nonce.erase(it);
    --total_;
    if (sit->second.by_nonce.empty()) senders_.erase(sit);
}

bool Mempool::evict_for_locked(const Address& sender, const uint256& tip) {
    // Step 2: the queued entry farthest ahead. Each sender's last entry is its farthest; it is queued when it
    // lies beyond the executable run. `>=` while scanning ascending addresses makes the highest address win ties.
    auto victim = senders_.end();
    uint64_t victim_distance = 0;
    for (auto sit = senders_.begin(); sit != senders_.end(); ++sit) {
        const SenderTxs& s = sit->second;
        const uint64_t last = s.by_nonce.rbegin()->first;
        if (last < pending_end(s)) continue;
        const uint64_t distance = last - s.account_nonce;
        if (victim == senders_.end() || distance >= victim_distance) {
            victim = sit;
            victim_distance = distance;
        }
    }
    if (victim == senders_.end()) {
        // Step 3: every entry is executable; the cheapest tail, if strictly cheaper than the newcomer.
        uint256 victim_tip;
        for (auto sit = senders_.begin(); sit != senders_.end(); ++sit) {
            // The newcomer's own tail is its predecessor: evicting it would leave the newcomer queued.
            if (sit->first == sender) continue;
            const uint256& t = sit->second.by_nonce.rbegin()->second.tx.max_priority_fee_per_gas;
            if (t < tip && (victim == senders_.end() || t <= victim_tip)) {
                victim = sit;
                victim_tip = t;
            }
        }
        if (victim == senders_.end()) return false;
    }
    erase_locked(victim, victim->second.by_nonce.rbegin()->first);
    ++evicted_;
    return true;
}

Result<AddOutcome, MempoolError> Mempool::add_locked(const Transaction& tx, const Address& sender,
                                                     const Hash& hash, const AccountSource& accounts) {
    if (tx.gas_limit > config_.block_gas_limit) return fail(MempoolError::kGasAboveBlockLimit);
    if (by_hash_.contains(hash)) return AddOutcome::kAlreadyKnown;

    const uint64_t account_nonce = accounts.nonce(sender);
    if (tx.nonce < account_nonce) return fail(MempoolError::kNonceTooLow);
    if (tx.nonce - account_nonce >= config_.max_nonce_gap) return fail(MempoolError::kNonceGap);
    const auto cost = max_cost(tx);
    if (!cost || accounts.balance(sender) < *cost) return fail(MempoolError::kInsufficientFunds);

    // The account moved on since the sender's entries were added (a block we were not told about, or a
    // reorg): forget used nonces and remember the new base for pending().
    drop_below_locked(sender, account_nonce);
    SenderTxs& s = senders_[sender];
    s.account_nonce = account_nonce;

    if (auto it = s.by_nonce.find(tx.nonce); it != s.by_nonce.end()) {
        const Transaction& old = it->second.tx;
        if (!bumped_enough(old.max_fee_per_gas, tx.max_fee_per_gas, config_.replace_bump_percent) ||
            !bumped_enough(old.max_priority_fee_per_gas, tx.max_priority_fee_per_gas, config_.replace_bump_percent)) {
            return fail(MempoolError::kReplacementUnderpriced);
        }
        by_hash_.erase(it->second.hash);
        it->second = Entry{tx, hash};
        by_hash_[hash] = HashRef{sender, tx.nonce};
        return AddOutcome::kReplaced;
    }
    if (s.by_nonce.size() >= config_.max_per_sender) {
        if (s.by_nonce.empty()) senders_.erase(sender);
        return fail(MempoolError::kSenderLimit);
    }
    if (total_ >= config_.max_total) {
        const bool executable = tx.nonce == pending_end(s);
        if (s.by_nonce.empty()) senders_.erase(sender);
        if (!executable || !evict_for_locked(sender, tx.max_priority_fee_per_gas)) return fail(MempoolError::kPoolFull);
    }
    // Eviction may have erased this sender's map entry (when its only entry went): look it up again.
    SenderTxs& target = senders_[sender];
    target.account_nonce = account_nonce;
    target.by_nonce.emplace(tx.nonce, Entry{tx, hash});
    by_hash_[hash] = HashRef{sender, tx.nonce};
    ++total_;
    return AddOutcome::kAdded;
}

size_t Mempool::drop_below_locked(const Address& sender, uint64_t nonce) {
    auto sit = senders_.find(sender);
    if (sit == senders_.end()) return 0;
    SenderTxs& s = sit->second;
    size_t dropped = 0;
    for (auto it = s.by_nonce.begin(); it != s.by_nonce.end() && it->first < nonce;) {
        by_hash_.erase(it->second.hash);
        it = s.by_nonce.erase(it);
        ++dropped;
    }
    total_ -= dropped;
    s.account_nonce = std::max(s.account_nonce, nonce);
    if (s.by_nonce.empty()) senders_.erase(sit);
    return dropped;
}

template <class F>
void Mempool::for_each_pending_locked(F&& f) const {
    for (const auto& [sender, s] : senders_) {
        uint64_t expect = s.account_nonce;
        for (auto it = s.by_nonce.find(expect); it != s.by_nonce.end() && it->first == expect; ++it, ++expect) {
            if (!f(it->second)) return;
        }
    }
}

std::vector<Transaction> Mempool::pending(size_t limit) const {
    std::lock_guard lock(mutex_);
    std::vector<Transaction> out;
    if (limit == 0) return out;
    for_each_pending_locked([&](const Entry& e) {
        out.push_back(e.tx);
        return out.size() < limit;
    });
    return out;
}

size_t Mempool::pending_count() const {
    std::lock_guard lock(mutex_);
    size_t n = 0;
    for_each_pending_locked([&](const Entry&) {
        ++n;
        return true;
    });
    return n;
}

size_t Mempool::size() const {
    std::lock_guard lock(mutex_);
    return total_;
}

std::optional<uint64_t> Mempool::pending_nonce(const Address& sender) const {
    std::lock_guard lock(mutex_);
    auto it = senders_.find(sender);
    if (it == senders_.end()) return std::nullopt;
    const uint64_t end = pending_end(it->second);
    if (end == it->second.account_nonce) return std::nullopt;
    return end;
}

size_t Mempool::evicted() const {
    std::lock_guard lock(mutex_);
    return evicted_;
}

Hash Mempool::digest() const {
    std::vector<Hash> hashes;
    {
        std::lock_guard lock(mutex_);
        for_each_pending_locked([&](const Entry& e) {
            hashes.push_back(e.hash);
            return true;
        });
    }
    std::sort(hashes.begin(), hashes.end());
    Keccak256 k;
    for (const Hash& h : hashes) k.update(h.view());
    return k.finalize();
}

bool Mempool::contains(const Hash& tx_hash) const {
    std::lock_guard lock(mutex_);
    return by_hash_.contains(tx_hash);
}

std::optional<Transaction> Mempool::get(const Hash& tx_hash) const {
    std::lock_guard lock(mutex_);
    auto it = by_hash_.find(tx_hash);
    if (it == by_hash_.end()) return std::nullopt;
    return senders_.at(it->second.sender).by_nonce.at(it->second.nonce).tx;
}

size_t Mempool::remove_included(std::span<const Transaction> included) {
    // Hash and recover outside the lock: they are the expensive part.
    std::vector<Hash> hashes;
    hashes.reserve(included.size());
    for (const Transaction& tx : included) hashes.push_back(transaction_hash(tx));
    std::vector<std::pair<Address, uint64_t>> used;
    used.reserve(included.size());
    std::vector<size_t> unknown;
    {
        std::lock_guard lock(mutex_);
        for (size_t i = 0; i < included.size(); ++i) {
            if (auto it = by_hash_.find(hashes[i]); it != by_hash_.end())
                used.emplace_back(it->second.sender, included[i].nonce);
            else
                unknown.push_back(i);
        }
    }
    for (size_t i : unknown) {
        auto r = SenderCache::global().recover(included[i], hashes[i]);
        if (r) used.emplace_back(*r, included[i].nonce);
    }
    std::lock_guard lock(mutex_);
    size_t dropped = 0;
    for (const auto& [sender, nonce] : used) {
        if (nonce == UINT64_MAX) continue;
        dropped += drop_below_locked(sender, nonce + 1);
    }
    return dropped;
}

size_t Mempool::reinject(std::span<const Transaction> txs, const AccountSource& accounts) {
    size_t added = 0;
    for (const Transaction& tx : txs) {
        auto r = add(tx, accounts);
        if (r && *r == AddOutcome::kAdded) ++added;
    }
    return added;
}

}  // namespace swarm::chain
