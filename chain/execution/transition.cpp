#include "chain/execution/transition.hpp"

#include <algorithm>

#include "vm/evm/host.hpp"

namespace swarm::chain {

std::string_view to_string(TxValidationError e) noexcept {
    switch (e) {
        case TxValidationError::kNonceTooLow:
            return "nonce too low";
        case TxValidationError::kNonceTooHigh:
            return "nonce too high";
        case TxValidationError::kNonceMax:
            return "sender nonce is at its maximum";
        case TxValidationError::kSenderNotEoa:
            return "sender has code";
        case TxValidationError::kWrongChainId:
            return "wrong chain id";
        case TxValidationError::kPriorityFeeAboveMaxFee:
            return "max priority fee above max fee";
        case TxValidationError::kMaxFeeBelowBaseFee:
            return "max fee below base fee";
        case TxValidationError::kBlobCreation:
            return "blob transaction without recipient";
        case TxValidationError::kBlobNone:
            return "blob transaction without blobs";
        case TxValidationError::kBlobTooMany:
            return "too many blobs";
        case TxValidationError::kBlobBadVersionedHash:
            return "bad blob versioned hash";
        case TxValidationError::kMaxFeePerBlobGasTooLow:
            return "max fee per blob gas below blob base fee";
        case TxValidationError::kInsufficientFunds:
            return "insufficient funds for gas * price + value";
        case TxValidationError::kGasLimitAboveBlock:
            return "gas limit above the block's remaining gas";
        case TxValidationError::kIntrinsicGasTooLow:
            return "intrinsic gas too low";
        case TxValidationError::kInitcodeTooLarge:
            return "initcode too large";
    }
    return "unknown validation error";
}

std::string_view fixture_name(TxValidationError e) noexcept {
    switch (e) {
        case TxValidationError::kNonceTooLow:
            return "NONCE_MISMATCH_TOO_LOW";
        case TxValidationError::kNonceTooHigh:
            return "NONCE_MISMATCH_TOO_HIGH";
        case TxValidationError::kNonceMax:
            return "NONCE_IS_MAX";
        case TxValidationError::kSenderNotEoa:
            return "SENDER_NOT_EOA";
        case TxValidationError::kWrongChainId:
            return "INVALID_CHAINID";
        case TxValidationError::kPriorityFeeAboveMaxFee:
            return "PRIORITY_GREATER_THAN_MAX_FEE_PER_GAS";
        case TxValidationError::kMaxFeeBelowBaseFee:
            return "INSUFFICIENT_MAX_FEE_PER_GAS";
        case TxValidationError::kBlobCreation:
            return "TYPE_3_TX_CONTRACT_CREATION";
        case TxValidationError::kBlobNone:
            return "TYPE_3_TX_ZERO_BLOBS";
        case TxValidationError::kBlobTooMany:
            return "TYPE_3_TX_BLOB_COUNT_EXCEEDED";
        case TxValidationError::kBlobBadVersionedHash:
            return "TYPE_3_TX_INVALID_BLOB_VERSIONED_HASH";
        case TxValidationError::kMaxFeePerBlobGasTooLow:
            return "INSUFFICIENT_MAX_FEE_PER_BLOB_GAS";
        case TxValidationError::kInsufficientFunds:
            return "INSUFFICIENT_ACCOUNT_FUNDS";
        case TxValidationError::kGasLimitAboveBlock:
            return "GAS_ALLOWANCE_EXCEEDED";
        case TxValidationError::kIntrinsicGasTooLow:
            return "INTRINSIC_GAS_TOO_LOW";
        case TxValidationError::kInitcodeTooLarge:
            return "INITCODE_SIZE_EXCEEDED";
    }
    return "UNKNOWN";
}

namespace {

bool fits256(const uint512& v) noexcept {
    return (v.w[4] | v.w[5] | v.w[6] | v.w[7]) == 0;
}

uint256 low256(const uint512& v) noexcept {
    return {v.w[0], v.w[1], v.w[2], v.w[3]};
}

/// a * b + c, or nullopt when it does not fit in 256 bits.
std::optional<uint256> mul_add(const uint256& a, const uint256& b, const uint256& c) noexcept {
    const uint512 p = mul_full(a, b);
    if (!fits256(p)) return std::nullopt;
    bool carry = false;
    const uint256 r = add_with_carry(low256(p), c, carry);
    if (carry) return std::nullopt;
    return r;
}

/// Number of precompiles in Cancun: 0x01..0x0a (EIP-4844 added the point evaluation at 0x0a).
constexpr uint8_t kPrecompileCount = 10;

}  // namespace

uint256 blob_base_fee(uint64_t excess_blob_gas) noexcept {
    // EIP-4844 fake_exponential(factor = 1, numerator = excess, denominator = 3338477).
    const uint256 denominator{kBlobBaseFeeUpdateFraction};
    const uint256 numerator{excess_blob_gas};
    uint256 output;
    uint256 accum = denominator;  // factor * denominator
    for (uint64_t i = 1; accum; ++i) {
        bool carry = false;
        output = add_with_carry(output, accum, carry);
        const uint512 p = mul_full(accum, numerator);
        if (carry || !fits256(p)) return uint256::max();
        accum = low256(p) / (denominator * uint256{i});
    }
    return output / denominator;
}

Result<TransitionResult, TxValidationError> transition(State& state, const BlockEnv& env, const Transaction& tx,
                                                       const Address& sender, int64_t block_gas_left) {
    using E = TxValidationError;
    const Account* acc = state.find(sender);
    const uint64_t sender_nonce = acc != nullptr ? acc->nonce : 0;
    const uint256 sender_balance = acc != nullptr ? acc->balance : uint256{};

    if (tx.chain_id && uint256{*tx.chain_id} != env.chain_id) return fail(E::kWrongChainId);
    if (tx.nonce < sender_nonce) return fail(E::kNonceTooLow);
    if (tx.nonce > sender_nonce) return fail(E::kNonceTooHigh);
    // EIP-2681: the nonce must stay below 2^64 - 1 after the increment.
    if (sender_nonce == UINT64_MAX) return fail(E::kNonceMax);
    // EIP-3607: only externally owned accounts send transactions.
    if (acc != nullptr && !acc->code->empty()) return fail(E::kSenderNotEoa);
    // EIP-1559 fee caps (a legacy gas price stands for both caps).
    if (tx.max_priority_fee_per_gas > tx.max_fee_per_gas) return fail(E::kPriorityFeeAboveMaxFee);
    if (tx.max_fee_per_gas < env.base_fee) return fail(E::kMaxFeeBelowBaseFee);

    uint64_t blob_gas = 0;
    const uint256 blob_fee_per_gas = blob_base_fee(env.excess_blob_gas);
    if (tx.type == TxType::kBlob) {
        if (tx.is_create()) return fail(E::kBlobCreation);
        if (tx.blob_versioned_hashes.empty()) return fail(E::kBlobNone);
        if (tx.blob_versioned_hashes.size() > kMaxBlobGasPerBlock / kGasPerBlob) return fail(E::kBlobTooMany);
        for (const Hash& h : tx.blob_versioned_hashes)
            if (h.bytes[0] != kBlobVersionedHashVersion) return fail(E::kBlobBadVersionedHash);
        if (tx.max_fee_per_blob_gas < blob_fee_per_gas) return fail(E::kMaxFeePerBlobGasTooLow);
        blob_gas = kGasPerBlob * tx.blob_versioned_hashes.size();
    }

    // The sender must afford the worst case: gas_limit * max fee + value + blob gas * max blob fee.
    {
        auto need = mul_add(uint256{tx.gas_limit}, tx.max_fee_per_gas, tx.value);
        if (need) need = mul_add(uint256{blob_gas}, tx.max_fee_per_blob_gas, *need);
        if (!need || *need > sender_balance) return fail(E::kInsufficientFunds);
    }
    if (block_gas_left < 0 || tx.gas_limit > static_cast<uint64_t>(block_gas_left)) return fail(E::kGasLimitAboveBlock);
    const uint64_t intrinsic = intrinsic_gas(tx);
    if (intrinsic > tx.gas_limit) return fail(E::kIntrinsicGasTooLow);
    if (tx.is_create() && tx.data.size() > kMaxInitcodeSize) return fail(E::kInitcodeTooLarge);

    // Valid: from here on the transaction is included whatever its execution does.
    const uint256 priority_fee = std::min(tx.max_priority_fee_per_gas, tx.max_fee_per_gas - env.base_fee);
    const uint256 gas_price = env.base_fee + priority_fee;

    state.set_nonce(sender, sender_nonce + 1);
    const uint256 upfront = uint256{tx.gas_limit} * gas_price + uint256{blob_gas} * blob_fee_per_gas;
    if (!state.sub_balance(sender, upfront)) return fail(E::kInsufficientFunds);  // unreachable: checked above

    // EIP-2929 pre-warming: sender, recipient, precompiles, EIP-3651 coinbase, EIP-2930 access list.
    (void)state.access_account(sender);
    if (tx.to) (void)state.access_account(*tx.to);
    for (uint8_t i = 1; i <= kPrecompileCount; ++i) {
        Address p;
        p.bytes[19] = i;
        (void)state.access_account(p);
    }
    (void)state.access_account(env.coinbase);
    for (const auto& entry : tx.access_list) {
        (void)state.access_account(entry.address);
        for (const auto& key : entry.storage_keys) (void)state.access_storage(entry.address, load_be32(key.data()));
    }

    vm::TxContext ctx;
    ctx.gas_price = gas_price;
    ctx.origin = sender;
    ctx.coinbase = env.coinbase;
    ctx.block_number = env.number;
    ctx.timestamp = env.timestamp;
    ctx.gas_limit = env.gas_limit;
    ctx.prev_randao = env.prev_randao;
    ctx.chain_id = env.chain_id;
    ctx.base_fee = env.base_fee;
    ctx.blob_base_fee = blob_fee_per_gas;
    ctx.blob_hashes = tx.blob_versioned_hashes;

    ExecutionHost host(state, ctx, env.block_hashes, env.natives);
    vm::Message msg;
    msg.kind = tx.is_create() ? vm::CallKind::create : vm::CallKind::call;
    msg.depth = 0;
    msg.gas = static_cast<int64_t>(tx.gas_limit - intrinsic);
    msg.sender = sender;
    if (tx.to) {
        msg.recipient = *tx.to;
        msg.code_address = *tx.to;
    }
    msg.input = tx.data;
    msg.value = tx.value;
    vm::ExecResult result = host.call(msg);

    const int64_t gas_limit = static_cast<int64_t>(tx.gas_limit);
    int64_t gas_left = std::clamp<int64_t>(result.gas_left, 0, msg.gas);
    const int64_t refund_counter =
        result.status == vm::StatusCode::success ? std::max<int64_t>(result.gas_refund, 0) : 0;
    // EIP-3529: the refund is capped at gas_used / 5.
    const int64_t refund = std::min(refund_counter, (gas_limit - gas_left) / kMaxRefundQuotient);
    gas_left += refund;
    const int64_t gas_used = gas_limit - gas_left;

    state.add_balance(sender, uint256{static_cast<uint64_t>(gas_left)} * gas_price);
    // EIP-1559: the base fee is burned, the coinbase gets the priority fee (touching it even when zero).
    state.add_balance(env.coinbase, uint256{static_cast<uint64_t>(gas_used)} * priority_fee);
    state.finalize_transaction();

    TransitionResult out;
    out.status = result.status;
    out.output = std::move(result.output);
    if (tx.is_create() && result.status == vm::StatusCode::success) out.contract_address = result.create_address;
    out.gas_used = static_cast<uint64_t>(gas_used);
    out.blob_gas_used = blob_gas;
    out.receipt.type = tx.type;
    out.receipt.success = result.status == vm::StatusCode::success;
    out.receipt.cumulative_gas_used = out.gas_used;
    out.receipt.logs = host.take_logs();
    out.receipt.bloom = logs_bloom(out.receipt.logs);
    return out;
}

}  // namespace swarm::chain
