#pragma once
/// Message calls for eth_call and eth_estimateGas: a transaction without signature or nonce checks executed
/// on a private copy of the head state, in the environment of the head block. Nothing is ever written back.
/// Thread-safe (each call copies the state it runs on).

#include <cstdint>
#include <optional>
#include <string>

#include "chain/blockchain/blockchain.hpp"
#include "chain/types/transaction.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::chain::rpc {

/// The fields of an eth_call / eth_estimateGas request object.
struct CallRequest {
    /// CALLER and ORIGIN; the zero address when absent (as geth).
    std::optional<Address> from;
    /// nullopt: a contract creation with `data` as initcode.
    std::optional<Address> to;
    /// Gas limit; nullopt means the head block's gas limit, which also caps it.
    std::optional<uint64_t> gas;
    /// Legacy gas price, or the EIP-1559 caps. All absent: a zero price and a zero base fee (geth's NoBaseFee
    /// rule for calls), so a call never needs funds for gas.
    std::optional<uint256> gas_price;
    std::optional<uint256> max_fee_per_gas;
    std::optional<uint256> max_priority_fee_per_gas;
    uint256 value;
    bytes data;
    AccessList access_list;
};

/// What a message call did.
struct CallOutcome {
    vm::StatusCode status = vm::StatusCode::success;
    /// Return data, or revert data when status is revert.
    bytes output;
    uint64_t gas_used = 0;
};

/// Runs `request` on a copy of the head state with `gas_limit` (or request.gas, or the block gas limit).
/// Fails with a human-readable reason when the call cannot start at all (insufficient funds for value,
/// intrinsic gas too low, gas above the block limit, sender has code, ...). A failing execution is a
/// successful CallOutcome with a non-success status.
Result<CallOutcome, std::string> call(const Blockchain& chain, const CallRequest& request,
                                      std::optional<uint64_t> gas_limit = std::nullopt);

/// Why estimate_gas found no gas limit.
struct EstimateFailure {
    /// The reason ("execution reverted", "gas required exceeds allowance (30000000)", ...).
    std::string message;
    /// True when the call reverts at the allowance: `revert_data` holds its output.
    bool reverted = false;
    bytes revert_data;
};

/// The smallest gas limit in [intrinsic gas, allowance] at which `request` succeeds, by binary search; the
/// allowance is request.gas or the head block's gas limit.
Result<uint64_t, EstimateFailure> estimate_gas(const Blockchain& chain, const CallRequest& request);

}  // namespace swarm::chain::rpc
