#include "chain/state/state_root.hpp"

#include <algorithm>
#include <atomic>

#include "chain/trie/trie.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

namespace {

void put_slot(SecureTrie& trie, const uint256& key, const uint256& value) {
    uint8_t k[32];
    store_be(k, key);
    if (value)
        trie.insert(bytes_view{k, 32}, rlp::encode_uint(value));
    else
        trie.erase(bytes_view{k, 32});
}

std::atomic<uint64_t> g_next_memo_id{1};

}  // namespace

Hash storage_root(const Account& account) {
    if (account.storage_memo && account.storage_dirty.empty()) return account.storage_memo->root;
    auto memo = std::make_shared<StorageTrieMemo>();
    memo->id = g_next_memo_id.fetch_add(1, std::memory_order_relaxed);
    if (account.storage_memo) {
        // Copying keeps every cached node hash: only the dirty paths are rehashed by root().
        memo->trie = account.storage_memo->trie;
        memo->base_id = account.storage_memo->id;
        memo->changed = account.storage_dirty;
        std::sort(memo->changed.begin(), memo->changed.end());
        memo->changed.erase(std::unique(memo->changed.begin(), memo->changed.end()), memo->changed.end());
        for (const uint256& key : memo->changed) {
            auto it = account.storage.find(key);
            put_slot(memo->trie, key, it == account.storage.end() ? uint256{} : it->second.current);
        }
    } else {
        for (const auto& [key, slot] : account.storage)
            if (slot.current) put_slot(memo->trie, key, slot.current);
    }
    memo->root = memo->trie.root();
    account.storage_dirty.clear();
    account.storage_memo = std::move(memo);
    return account.storage_memo->root;
}

bytes encode_account(const Account& account, const Hash& storage_root) {
    rlp::Encoder e;
    e.begin_list()
        .add_uint(account.nonce)
        .add_uint(account.balance)
        .add_string(storage_root.view())
        .add_string(account.code_hash.view())
        .end_list();
    return std::move(e).finish();
}

Hash state_root(const State& state) {
    // A trie's root does not depend on insertion order, so the hash-map iteration order cannot leak into it.
    SecureTrie trie;
    for (const auto& [addr, account] : state.accounts())
        trie.insert(addr.view(), encode_account(account, storage_root(account)));
    return trie.root();
}

}  // namespace swarm::chain
