#pragma once
/// Transaction receipts (EIP-658 status form, EIP-2718 typed envelope). Pure functions, thread-safe.

#include <cstdint>
#include <vector>

#include "chain/types/log.hpp"
#include "chain/types/transaction.hpp"
#include "vm/base/bytes.hpp"

namespace swarm::chain {

struct Receipt {
    TxType type = TxType::kLegacy;
    /// EIP-658: true when the top-level frame succeeded.
    bool success = false;
    /// Gas used by this and every earlier transaction of the block.
    uint64_t cumulative_gas_used = 0;
    Bloom bloom;
    std::vector<Log> logs;

    friend bool operator==(const Receipt&, const Receipt&) = default;
};

/// The consensus encoding: rlp([status, cumulative_gas_used, bloom, logs]), prefixed by the type byte for
/// typed transactions (the receipts trie stores exactly these bytes).
bytes encode_receipt(const Receipt& receipt);

}  // namespace swarm::chain
