// Storage instructions: SLOAD/SSTORE (EIP-2200 net metering with EIP-2929 access costs and EIP-3529
// refunds) and EIP-1153 transient storage.
#include "vm/evm/instructions.hpp"

namespace swarm::vm {

namespace {

struct SstoreCost {
    int16_t gas;     ///< warm cost
    int32_t refund;  ///< change of the refund counter
};

/// Indexed by StorageStatus. Derived from EIP-2200 with SLOAD_GAS = 100 (EIP-2929),
/// SSTORE_RESET_GAS = 5000 - 2100 (EIP-2929) and SSTORE_CLEARS_SCHEDULE = 4800 (EIP-3529).
constexpr SstoreCost kSstoreCosts[] = {
    /* assigned          */ {gas::kWarmStorageReadCost, 0},
    /* added             */ {gas::kSstoreSetCost, 0},
    /* deleted           */ {gas::kSstoreResetCost, gas::kSstoreClearsRefund},
    /* modified          */ {gas::kSstoreResetCost, 0},
    /* deleted_added     */ {gas::kWarmStorageReadCost, -gas::kSstoreClearsRefund},
    /* modified_deleted  */ {gas::kWarmStorageReadCost, gas::kSstoreClearsRefund},
    /* deleted_restored  */
    {gas::kWarmStorageReadCost, -gas::kSstoreClearsRefund + (gas::kSstoreResetCost - gas::kWarmStorageReadCost)},
    /* added_deleted     */ {gas::kWarmStorageReadCost, gas::kSstoreSetCost - gas::kWarmStorageReadCost},
    /* modified_restored */ {gas::kWarmStorageReadCost, gas::kSstoreResetCost - gas::kWarmStorageReadCost},
};
static_assert(std::size(kSstoreCosts) == static_cast<size_t>(StorageStatus::modified_restored) + 1);

}  // namespace

OpResult op_sload(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const uint256 key = top[0];
    // EIP-2929: the warm 100 is the base cost; a cold slot adds 2000.
    if (st.host.access_storage(st.msg.recipient, key) == AccessStatus::cold) {
        if ((gas_left -= gas::kAdditionalColdSloadCost) < 0) return {StatusCode::out_of_gas, gas_left};
    }
    top[0] = st.host.get_storage(st.msg.recipient, key);
    return {StatusCode::success, gas_left};
}

OpResult op_sstore(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    if (st.msg.is_static) return {StatusCode::static_mode_violation, gas_left};
    // EIP-2200: fail when not more than the call stipend is left, so a 2300-gas callee never writes.
    if (gas_left <= gas::kSstoreSentry) return {StatusCode::out_of_gas, gas_left};
    const uint256 key = top[0];
    const uint256 value = top[-1];
    int64_t cost = 0;
    if (st.host.access_storage(st.msg.recipient, key) == AccessStatus::cold) cost = gas::kColdSloadCost;
    const StorageStatus status = st.host.set_storage(st.msg.recipient, key, value);
    const auto index = static_cast<size_t>(status);
    if (index >= std::size(kSstoreCosts)) return {StatusCode::internal_error, gas_left};
    cost += kSstoreCosts[index].gas;
    if ((gas_left -= cost) < 0) return {StatusCode::out_of_gas, gas_left};
    st.gas_refund += kSstoreCosts[index].refund;
    return {StatusCode::success, gas_left};
}

OpResult op_tload(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    top[0] = st.host.get_transient_storage(st.msg.recipient, top[0]);
    return {StatusCode::success, gas_left};
}

OpResult op_tstore(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    if (st.msg.is_static) return {StatusCode::static_mode_violation, gas_left};
    st.host.set_transient_storage(st.msg.recipient, top[0], top[-1]);
    return {StatusCode::success, gas_left};
}

}  // namespace swarm::vm
