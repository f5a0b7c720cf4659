#pragma once
/// The Merkle-Patricia roots of the state (Yellow Paper 4.1): the state trie maps keccak256(address) to
/// RLP([nonce, balance, storage_root, code_hash]); each storage trie maps keccak256(slot key, 32 bytes) to
/// RLP(value as a big-endian integer). Zero-valued slots are absent.
///
/// Incremental: storage_root() keeps each account's storage trie in Account::storage_memo and afterwards
/// re-inserts only the slots written since (Account::storage_dirty), so a block that touches a few slots of a
/// contract with a large storage rehashes a few trie paths instead of the whole trie; copies of a State share
/// the memos. The results are exactly those of a rebuild (a trie's root depends only on its contents).
/// Thread safety: the memos are written, so concurrent calls on the same State (or on copies made before the
/// first call) must be serialized by the caller; distinct States are independent.

#include "chain/state/account.hpp"
#include "chain/state/state.hpp"
#include "chain/trie/trie.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"

namespace swarm::chain {

/// An account's storage trie and its root, as of one state_root() call.
struct StorageTrieMemo {
    SecureTrie trie;
    Hash root;
    /// Unique per memo (never reused, unlike an address), so "made from that memo" can be checked later.
    uint64_t id = 0;
    /// The id of the memo this one was made from (0: built from the whole storage), and the slots written in
    /// between, sorted and unique. A store that persisted the state of the base memo writes only these.
    uint64_t base_id = 0;
    std::vector<uint256> changed;
};

/// The storage root of an account's current storage (every slot must be in the account's cache, which is
/// the case for accounts without a backing store). Uses and refreshes the account's storage memo.
Hash storage_root(const Account& account);

/// RLP([nonce, balance, storage_root, code_hash]) of an account.
bytes encode_account(const Account& account, const Hash& storage_root);

/// The state root of every account held by `state`. Exact for a purely in-memory State (no StateReader);
/// a backed State needs the committed trie and is out of this function's scope.
Hash state_root(const State& state);

}  // namespace swarm::chain
