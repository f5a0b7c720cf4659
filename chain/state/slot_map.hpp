#pragma once
/// The storage of one account: an ordered map from slot key to StorageSlot whose copies share their data.
///
/// Every block executes on a copy of its parent's state, so copying an account with a large storage (the
/// task tree holds every report) must not cost the size of that storage. SlotMap is a two-level B-tree:
/// sorted leaves of at most kMaxLeaf entries, each held by a shared pointer. A copy duplicates only the
/// leaf pointers (about size/48 of them); a write makes the one leaf it touches private first (copy on
/// write), so a block costs its writes, not the contract's size, and states of recent blocks share the
/// leaves nobody wrote.
///
/// Iteration is in key order, as with std::map. Unlike std::map, a reference returned by a mutating call
/// is valid only until the next mutating call on the same map.
/// Thread safety: like a std::map, const use from several threads is safe and mutation needs exclusive use
/// of this object. Distinct copies may be used by distinct threads: a shared leaf is never written in place.

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "vm/base/uint256.hpp"

namespace swarm::chain {

/// One storage slot. `original` is the committed value at the start of the current transaction
/// (EIP-2200 net gas metering compares against it); `current` is the live value.
struct StorageSlot {
    uint256 current;
    uint256 original;
    friend bool operator==(const StorageSlot&, const StorageSlot&) = default;
};

class SlotMap {
  public:
    using value_type = std::pair<uint256, StorageSlot>;

    /// A forward iterator in key order over const entries.
    class const_iterator {
      public:
        const value_type& operator*() const noexcept { return map_->leaves_[leaf_]->items[pos_]; }
        const value_type* operator->() const noexcept { return &**this; }
        const_iterator& operator++() noexcept;
        friend bool operator==(const const_iterator& a, const const_iterator& b) noexcept {
            return a.leaf_ == b.leaf_ && a.pos_ == b.pos_;
        }

      private:
        friend class SlotMap;
        const_iterator(const SlotMap* map, size_t leaf, size_t pos) noexcept : map_(map), leaf_(leaf), pos_(pos) {}
        const SlotMap* map_;
        size_t leaf_;
        size_t pos_;
    };

    const_iterator begin() const noexcept { return {this, 0, 0}; }
    const_iterator end() const noexcept { return {this, leaves_.size(), 0}; }
    /// The entry with this key, or end().
    const_iterator find(const uint256& key) const noexcept;
    /// The slot with this key, or null. Valid until the next mutating call.
    const StorageSlot* get(const uint256& key) const noexcept;

    /// The slot with this key, inserted as `init` when absent.
    StorageSlot& emplace(const uint256& key, const StorageSlot& init);
    /// The slot with this key, inserted zero when absent (as std::map::operator[]).
    StorageSlot& operator[](const uint256& key) { return emplace(key, StorageSlot{}); }

    size_t size() const noexcept { return size_; }
    bool empty() const noexcept { return size_ == 0; }

    /// Entries per leaf at most; a full leaf splits in two halves.
    static constexpr size_t kMaxLeaf = 64;

  private:
    struct Leaf {
        std::vector<value_type> items;  ///< sorted by key, never empty
    };

    /// The index of the leaf that holds `key` or would receive it; leaves_ must not be empty.
    size_t leaf_for(const uint256& key) const noexcept;

    std::vector<std::shared_ptr<Leaf>> leaves_;
    /// firsts_[i] is the smallest key of leaves_[i] (searched without touching the leaves).
    std::vector<uint256> firsts_;
    size_t size_ = 0;
};

}  // namespace swarm::chain
