#include "chain/execution/sender_cache.hpp"

namespace swarm::chain {

Result<Address, TxError> SenderCache::recover(const Transaction& tx, const Hash& tx_hash) {
    if (auto hit = find(tx_hash)) return *hit;
    auto sender = recover_sender(tx);
    if (!sender) return sender;
    remember(tx_hash, *sender);
    return sender;
}

void SenderCache::remember(const Hash& tx_hash, const Address& sender) {
    std::lock_guard lock(mutex_);
    remember_locked(tx_hash, sender);
}

void SenderCache::remember_locked(const Hash& tx_hash, const Address& sender) {
    if (current_.size() >= capacity_) {
        previous_ = std::move(current_);
        current_ = {};
    }
    current_.insert_or_assign(tx_hash, sender);
}

std::optional<Address> SenderCache::find(const Hash& tx_hash) const {
    std::lock_guard lock(mutex_);
    if (auto it = current_.find(tx_hash); it != current_.end()) return it->second;
    if (auto it = previous_.find(tx_hash); it != previous_.end()) return it->second;
    return std::nullopt;
}

size_t SenderCache::size() const {
    std::lock_guard lock(mutex_);
    return current_.size() + previous_.size();
}

SenderCache& SenderCache::global() {
    static SenderCache cache;
    return cache;
}

}  // namespace swarm::chain
