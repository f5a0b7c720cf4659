#include "chain/state/slot_map.hpp"

#include <algorithm>

namespace swarm::chain {

namespace {

bool key_less(const SlotMap::value_type& e, const uint256& key) noexcept {
    return e.first < key;
}

}  // namespace

SlotMap::const_iterator& SlotMap::const_iterator::operator++() noexcept {
    if (++pos_ == map_->leaves_[leaf_]->items.size()) {
        ++leaf_;
        pos_ = 0;
    }
    return *this;
}

size_t SlotMap::leaf_for(const uint256& key) const noexcept {
    // The last leaf whose first key is <= key; the first leaf for keys below every first key.
    const auto it = std::upper_bound(firsts_.begin(), firsts_.end(), key);
    return it == firsts_.begin() ? 0 : static_cast<size_t>(it - firsts_.begin()) - 1;
}

SlotMap::const_iterator SlotMap::find(const uint256& key) const noexcept {
    if (leaves_.empty()) return end();
    const size_t i = leaf_for(key);
    const auto& items = leaves_[i]->items;
    const auto it = std::lower_bound(items.begin(), items.end(), key, key_less);
    if (it == items.end() || it->first != key) return end();
    return {this, i, static_cast<size_t>(it - items.begin())};
}

const StorageSlot* SlotMap::get(const uint256& key) const noexcept {
    const const_iterator it = find(key);
    return it == end() ? nullptr : &it->second;
}

StorageSlot& SlotMap::emplace(const uint256& key, const StorageSlot& init) {
    if (leaves_.empty()) {
        leaves_.push_back(std::make_shared<Leaf>());
        leaves_.back()->items.emplace_back(key, init);
        firsts_.push_back(key);
        size_ = 1;
        return leaves_.back()->items.back().second;
    }
    size_t i = leaf_for(key);
    // Copy on write: a leaf another map (a copy of this state) still holds is replaced by a private copy.
    // use_count() == 1 cannot change under us: only this map, used exclusively here, holds the pointer.
    if (leaves_[i].use_count() != 1) leaves_[i] = std::make_shared<Leaf>(*leaves_[i]);
    auto* items = &leaves_[i]->items;
    auto it = std::lower_bound(items->begin(), items->end(), key, key_less);
    if (it != items->end() && it->first == key) return it->second;
    it = items->emplace(it, key, init);
    ++size_;
    if (it == items->begin()) firsts_[i] = key;
    if (items->size() <= kMaxLeaf) return it->second;
    // Split the full leaf in two halves and return the slot from whichever half holds it.
    const size_t at = static_cast<size_t>(it - items->begin());
    const size_t half = items->size() / 2;
    auto upper = std::make_shared<Leaf>();
    upper->items.assign(items->begin() + static_cast<std::ptrdiff_t>(half), items->end());
    items->erase(items->begin() + static_cast<std::ptrdiff_t>(half), items->end());
    const uint256 upper_first = upper->items.front().first;
    leaves_.insert(leaves_.begin() + static_cast<std::ptrdiff_t>(i) + 1, std::move(upper));
    firsts_.insert(firsts_.begin() + static_cast<std::ptrdiff_t>(i) + 1, upper_first);
    if (at < half) return (*items)[at].second;
    return leaves_[i + 1]->items[at - half].second;
}

}  // namespace swarm::chain
