#pragma once
/// Applying one transaction to the state (Cancun rules): validation against the state and the block,
/// buying gas, EIP-2929 pre-warming, the top-level call or creation, EIP-3529 refunds, the priority fee to
/// the coinbase and the EIP-161/EIP-6780 clean-up. A transaction that fails validation is not included
/// and leaves the state unchanged; one that is included yields a receipt, successful or not.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "chain/execution/host.hpp"
#include "chain/state/state.hpp"
#include "chain/types/receipt.hpp"
#include "chain/types/transaction.hpp"
#include "vm/base/result.hpp"

namespace swarm::chain {

/// Why a transaction cannot be included. fixture_name() gives the ethereum/tests spelling.
enum class [[nodiscard]] TxValidationError : uint8_t{
    kNonceTooLow,
    kNonceTooHigh,
    kNonceMax,      ///< EIP-2681: the sender's nonce is 2^64-1
    kSenderNotEoa,  ///< EIP-3607: the sender has code
    kWrongChainId,
    kPriorityFeeAboveMaxFee,  ///< EIP-1559: max_priority_fee_per_gas > max_fee_per_gas
    kMaxFeeBelowBaseFee,      ///< EIP-1559: max_fee_per_gas (or gas_price) < base fee
    kBlobCreation,            ///< EIP-4844: a blob transaction must have a recipient
    kBlobNone,                ///< EIP-4844: a blob transaction needs at least one blob
    kBlobTooMany,             ///< EIP-4844: more blob gas than the block allows
    kBlobBadVersionedHash,    ///< EIP-4844: versioned hash version byte is not 0x01
    kMaxFeePerBlobGasTooLow,  ///< EIP-4844: max_fee_per_blob_gas < blob base fee
    kInsufficientFunds,       ///< balance < gas_limit * max fee + value (+ blob gas * max blob fee)
    kGasLimitAboveBlock,      ///< the block's remaining gas cannot cover gas_limit
    kIntrinsicGasTooLow,      ///< gas_limit < intrinsic gas
    kInitcodeTooLarge,        ///< EIP-3860: creation initcode over 49,152 bytes
};

/// A short English description.
std::string_view to_string(TxValidationError e) noexcept;

/// The ethereum/tests name ("INSUFFICIENT_ACCOUNT_FUNDS", ...), as in "TransactionException.<name>".
std::string_view fixture_name(TxValidationError e) noexcept;

/// The block a transaction executes in.
struct BlockEnv {
    int64_t number = 0;
    int64_t timestamp = 0;
    int64_t gas_limit = 0;
    Address coinbase;
    uint256 prev_randao;
    uint256 base_fee;
    uint64_t excess_blob_gas = 0;
    uint256 chain_id{1};
    /// For BLOCKHASH; null means every BLOCKHASH is zero. Must outlive the call to transition().
    const BlockHashSource* block_hashes = nullptr;
    /// Native contracts callable in this block; null means none. Must outlive the call to transition().
    const vm::native::NativeRegistry* natives = nullptr;
};

/// EIP-4844 constants (Cancun).
inline constexpr uint64_t kGasPerBlob = 131072;
inline constexpr uint64_t kMaxBlobGasPerBlock = 786432;
inline constexpr uint64_t kBlobBaseFeeUpdateFraction = 3338477;
inline constexpr uint8_t kBlobVersionedHashVersion = 0x01;

/// EIP-4844 fake_exponential(1, excess_blob_gas, 3338477): the blob base fee.
uint256 blob_base_fee(uint64_t excess_blob_gas) noexcept;

/// EIP-3529: the refund is at most a fifth of the gas used.
inline constexpr int64_t kMaxRefundQuotient = 5;

/// The outcome of an included transaction.
struct TransitionResult {
    Receipt receipt;
    /// Gas the sender paid for after refunds (receipt.cumulative_gas_used equals it for a lone transaction).
    uint64_t gas_used = 0;
    /// Blob gas used (EIP-4844).
    uint64_t blob_gas_used = 0;
    /// The status of the top-level frame.
    vm::StatusCode status = vm::StatusCode::success;
    /// The output (or revert data) of the top-level frame.
    bytes output;
    /// The new contract's address for a successful creation.
    std::optional<Address> contract_address;
};

/// Applies `tx` sent by `sender` (already recovered) on top of `state`. `block_gas_left` is the gas still
/// available in the block (env.gas_limit for the first transaction). On success the state holds the
/// post-transaction state, finalized (State::finalize_transaction). On failure the state is unchanged.
/// The receipt's cumulative_gas_used is this transaction's gas only; the block executor accumulates it.
Result<TransitionResult, TxValidationError> transition(State& state, const BlockEnv& env, const Transaction& tx,
                                                       const Address& sender, int64_t block_gas_left);

/// transition() with the whole block gas limit available.
inline Result<TransitionResult, TxValidationError> transition(State& state, const BlockEnv& env, const Transaction& tx,
                                                              const Address& sender) {
    return transition(state, env, tx, sender, env.gas_limit);
}

}  // namespace swarm::chain
