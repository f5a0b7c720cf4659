#pragma once
/// The Merkle-Patricia roots of the state (Yellow Paper 4.1): the state trie maps keccak256(address) to
/// RLP([nonce, balance, storage_root, code_hash]); each storage trie maps keccak256(slot key, 32 bytes) to
/// RLP(value as a big-endian integer). Zero-valued slots are absent. Pure functions, thread-safe for
/// concurrent readers of the same State.

#include "chain/state/account.hpp"
#include "chain/state/state.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"

namespace swarm::chain {

/// The storage root of an account's current storage (every slot must be in the account's cache, which is
/// the case for accounts without a backing store).
Hash storage_root(const Account& account);

/// RLP([nonce, balance, storage_root, code_hash]) of an account.
bytes encode_account(const Account& account, const Hash& storage_root);

/// The state root of every account held by `state`. Exact for a purely in-memory State (no StateReader);
/// a backed State needs the committed trie and is out of this function's scope.
Hash state_root(const State& state);

}  // namespace swarm::chain
