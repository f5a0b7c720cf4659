#pragma once
/// A bounded set of recently seen hashes with least-recently-used eviction: the gossip layer's memory of which
/// payloads it (or a peer) already has, so each is flooded at most once per peer. Not thread-safe (the gossip
/// layer uses it from its io_context thread only).

#include <cstddef>
#include <list>
#include <unordered_map>

#include "vm/base/types.hpp"

namespace swarm::chain::p2p {

class SeenCache {
  public:
    /// Holds at most `capacity` hashes (at least 1).
    explicit SeenCache(size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}

    /// True when `h` is held. Does not refresh its age.
    bool contains(const Hash& h) const { return index_.contains(h); }

    /// Inserts `h` (evicting the least recently inserted or refreshed hash when full) or refreshes it.
    /// Returns true when `h` was not held before.
    bool insert(const Hash& h) {
        if (auto it = index_.find(h); it != index_.end()) {
            order_.splice(order_.begin(), order_, it->second);
            return false;
        }
        if (order_.size() >= capacity_) {
            index_.erase(order_.back());
            order_.pop_back();
        }
        order_.push_front(h);
        index_.emplace(h, order_.begin());
        return true;
    }

    /// Forgets `h` if held.
    void erase(const Hash& h) {
        if (auto it = index_.find(h); it != index_.end()) {
            order_.erase(it->second);
            index_.erase(it);
        }
    }

    size_t size() const noexcept { return order_.size(); }
    size_t capacity() const noexcept { return capacity_; }

  private:
    size_t capacity_;
    std::list<Hash> order_;  ///< most recent first
    std::unordered_map<Hash, std::list<Hash>::iterator, FixedBytesHasher> index_;
};

}  // namespace swarm::chain::p2p
