#include "chain/state/state_root.hpp"

#include "chain/trie/trie.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

Hash storage_root(const Account& account) {
    SecureTrie trie;
    for (const auto& [key, slot] : account.storage) {
        if (!slot.current) continue;
        uint8_t k[32];
        store_be(k, key);
        trie.insert(bytes_view{k, 32}, rlp::encode_uint(slot.current));
    }
    return trie.root();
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
