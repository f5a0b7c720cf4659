#pragma once
/// An account as the execution layer sees it: nonce, balance, code and a storage cache with the original
/// (start-of-transaction) value of every slot touched, plus the per-transaction flags that EIP-161 and
/// EIP-6780 need. Plain data; State owns every Account and is the only writer.

#include <cstdint>
#include <memory>
#include <vector>

#include "chain/state/slot_map.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::chain {

/// The storage trie of an account as of the last state root computation (defined in state_root.hpp).
struct StorageTrieMemo;

/// keccak256 of the empty string: the code hash of an account without code.
inline constexpr Hash kEmptyCodeHash = [] {
    Hash h;
    constexpr uint8_t k[32] = {0xc5, 0xd2, 0x46, 0x01, 0x86, 0xf7, 0x23, 0x3c, 0x92, 0x7e, 0x7d,
                               0xb2, 0xdc, 0xc7, 0x03, 0xc0, 0xe5, 0x00, 0xb6, 0x53, 0xca, 0x82,
                               0x27, 0x3b, 0x7b, 0xfa, 0xd8, 0x04, 0x5d, 0x85, 0xa4, 0x70};
    for (size_t i = 0; i < 32; ++i) h.bytes[i] = k[i];
    return h;
}();

/// Account data and its cached storage. Slots absent from `storage` hold their committed value in the
/// backing store (zero when there is none).
struct Account {
    uint64_t nonce = 0;
    uint256 balance;
    /// Shared so a running frame can keep its code alive while the state changes under it; never null.
    std::shared_ptr<const bytes> code = std::make_shared<const bytes>();
    Hash code_hash = kEmptyCodeHash;
    /// Ordered so that root computation and dumps never depend on hash-table iteration order; copies share
    /// the unwritten part (slot_map.hpp), so copying a state does not cost the size of its storage.
    SlotMap storage;

    /// True when storage slots missing from `storage` must be read from the backing store. False for
    /// accounts created in this process (their storage starts empty).
    bool storage_in_backing = false;
    /// Per-transaction: created in the current transaction (EIP-6780 lets SELFDESTRUCT delete only these).
    bool created = false;
    /// Per-transaction: SELFDESTRUCT ran for this account and it was created in this transaction.
    bool destructed = false;
    /// Per-transaction: modified or touched; if empty at the end of the transaction it is deleted (EIP-161).
    bool touched = false;

    /// The storage trie as of the last state_root() over this account; null before the first. Immutable once
    /// made, so copies of a State share it; state_root() replaces it (hence mutable) and only re-inserts the
    /// slots listed in `storage_dirty`, so an account whose storage did not change costs nothing.
    mutable std::shared_ptr<const StorageTrieMemo> storage_memo;
    /// Slots written (or reverted) since storage_memo was made; may repeat a slot.
    mutable std::vector<uint256> storage_dirty;

    /// EIP-161: no code, zero nonce, zero balance.
    bool is_empty() const noexcept { return nonce == 0 && !balance && code->empty(); }
};

}  // namespace swarm::chain
