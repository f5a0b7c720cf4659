#pragma once
/// Executing a block on top of its parent's state: every transaction in order (senders recovered, EIP-2
/// low-s), then the header's gas used, receipts root, logs bloom and state root are compared with what
/// execution produced. The first mismatch is reported with the transaction index where there is one.
/// Pure given its inputs (deterministic); not thread-safe per State.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "chain/block/block.hpp"
#include "chain/block/genesis.hpp"
#include "chain/execution/host.hpp"
#include "chain/execution/transition.hpp"
#include "chain/state/state.hpp"
#include "chain/types/receipt.hpp"

namespace swarm::chain {

/// Why a block's body does not match its header.
enum class [[nodiscard]] BlockError : uint8_t{
    kBadTransactionsRoot,  ///< header.transactions_root != root of the body's transactions
    kBadSignature,         ///< a transaction's sender cannot be recovered (tx_index set)
    kInvalidTransaction,   ///< a transaction fails the stateless checks (tx_index, tx_error set)
    kTransactionRejected,  ///< a transaction fails validation against the state (tx_index, validation set)
    kBadGasUsed,           ///< header.gas_used != gas used by execution
    kBadBlobGasUsed,       ///< header.blob_gas_used != blob gas used by execution
    kBadReceiptsRoot,      ///< header.receipts_root != root of the receipts
    kBadLogsBloom,         ///< header.logs_bloom != OR of the receipts' blooms
    kBadStateRoot,         ///< header.state_root != post-state root
};

/// A short English name of the rule that failed.
std::string_view to_string(BlockError e) noexcept;

/// A failed block execution: the rule, and for a transaction-level failure which transaction and why.
struct BlockFailure {
    BlockError error;
    /// The index of the offending transaction, when the failure is a transaction's.
    std::optional<size_t> tx_index;
    std::optional<TxError> tx_error;
    std::optional<TxValidationError> validation;
};

/// "bad state root", "transaction rejected at index 3: nonce too low", ...
std::string to_string(const BlockFailure& f);

/// What executing a valid block produced.
struct BlockOutcome {
    std::vector<Receipt> receipts;
    /// The recovered sender of each transaction, in block order.
    std::vector<Address> senders;
    uint64_t gas_used = 0;
    uint64_t blob_gas_used = 0;
    Bloom logs_bloom;
    Hash state_root;
};

/// The execution environment of a block described by `header`.
BlockEnv block_env(const Header& header, const ChainConfig& config, const BlockHashSource* block_hashes) noexcept;

/// Executes `block` on `state` (which must hold the parent's post-state, purely in memory) and checks the
/// header against the outcome. On success `state` holds the block's post-state. On failure `state` is left
/// partially modified: callers execute on a copy. `block_hashes` may be null (every BLOCKHASH is zero).
Result<BlockOutcome, BlockFailure> execute_block(State& state, const Block& block, const ChainConfig& config,
                                                 const BlockHashSource* block_hashes);

/// The result of applying candidate transactions while building a block.
struct AppliedTransactions {
    std::vector<Transaction> included;
    std::vector<Receipt> receipts;
    uint64_t gas_used = 0;
    uint64_t blob_gas_used = 0;
};

/// Applies `candidates` in the order given on `state` in the environment of `header` (whose gas_limit bounds
/// the block), skipping every transaction that cannot be included (bad signature, stateless checks, state
/// validation, not enough block gas left). Deterministic. For building blocks.
AppliedTransactions apply_candidates(State& state, const Header& header, std::span<const Transaction> candidates,
                                     const ChainConfig& config, const BlockHashSource* block_hashes);

}  // namespace swarm::chain
