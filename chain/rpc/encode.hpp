#pragma once
/// The JSON shapes of Ethereum JSON-RPC results, field for field as geth writes them so that ethers.js v6 and
/// web3 clients parse them: blocks, transactions, receipts and logs. Quantities are minimal 0x-hex, data is
/// 0x-hex. Pure functions, thread-safe.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "chain/block/block.hpp"
#include "chain/types/log.hpp"
#include "chain/types/receipt.hpp"
#include "chain/types/transaction.hpp"

namespace swarm::chain::rpc {

/// "0x..." minimal hex of an unsigned integer ("0x0" for zero).
std::string quantity(uint64_t v);

/// Where a transaction sits, for the block-context fields of transaction and receipt objects.
struct TxPosition {
    Hash block_hash;
    uint64_t block_number = 0;
    uint64_t index = 0;
    /// The block's base fee, for the effective gas price of EIP-1559 transactions.
    uint256 base_fee;
};

/// The effective gas price a transaction pays in a block with `base_fee`:
/// base_fee + min(max_priority_fee, max_fee - base_fee) (EIP-1559); the gas price for legacy and type 1.
uint256 effective_gas_price(const Transaction& tx, const uint256& base_fee) noexcept;

/// A transaction object: hash, nonce, from, to, gas, value, input, type, chainId, v, r, s, the type-specific
/// fee fields, yParity and accessList for typed transactions, and blockHash/blockNumber/transactionIndex
/// (null when `position` is absent, i.e. pending). `from` is the recovered sender (zero when unrecoverable).
nlohmann::json transaction_json(const Transaction& tx, const std::optional<TxPosition>& position);

/// A log object: address, topics, data, blockHash, blockNumber, transactionHash, transactionIndex, logIndex,
/// removed.
nlohmann::json log_json(const Log& log, const Hash& block_hash, uint64_t block_number, const Hash& tx_hash,
                        uint64_t tx_index, uint64_t log_index, bool removed = false);

/// A receipt object for transaction `index` of `block` whose receipts are `receipts` (all of them, for the
/// gas used and log indices).
nlohmann::json receipt_json(const Block& block, std::span<const Receipt> receipts, size_t index);

/// A block object in geth's shape. `full` gives transaction objects, else their hashes. `total_difficulty`
/// is the chain's total difficulty at this block.
nlohmann::json block_json(const Block& block, const uint256& total_difficulty, bool full);

}  // namespace swarm::chain::rpc
