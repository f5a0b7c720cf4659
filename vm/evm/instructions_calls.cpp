// Nested frames: CALL, CALLCODE, DELEGATECALL, STATICCALL, CREATE and CREATE2. The interpreter charges
// the gas, applies the 63/64 rule (EIP-150), the depth limit and the balance check; the host does the rest.
#include "vm/evm/instructions.hpp"

namespace swarm::vm {

namespace {

constexpr OpResult oog(int64_t gas_left) noexcept {
    return {StatusCode::out_of_gas, gas_left};
}
constexpr OpResult ok(int64_t gas_left) noexcept {
    return {StatusCode::success, gas_left};
}

/// EIP-150: a frame can pass on at most all but one 64th of its gas.
constexpr int64_t all_but_one_64th(int64_t gas) noexcept {
    return gas - gas / 64;
}

enum class CallOp { call, callcode, delegatecall, staticcall };

template <CallOp Op>
OpResult call_impl(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    constexpr bool kHasValueArg = Op == CallOp::call || Op == CallOp::callcode;
    const uint256 gas_arg = top[0];
    const Address dst = to_address(top[-1]);
    const uint256 value = kHasValueArg ? top[-2] : uint256{};
    uint256* const args = kHasValueArg ? top - 3 : top - 2;
    const uint256 in_offset = args[0];
    const uint256 in_size = args[-1];
    const uint256 out_offset = args[-2];
    const uint256 out_size = args[-3];
    uint256& result = args[-3];  // the slot that is the stack top afterwards
    result = uint256{};

    // EIP-2929: the warm 100 is the base cost.
    if (st.host.access_account(dst) == AccessStatus::cold) {
        if ((gas_left -= gas::kAdditionalColdAccountAccessCost) < 0) return oog(gas_left);
    }
    if (!check_memory(st, gas_left, in_offset, in_size)) return oog(gas_left);
    if (!check_memory(st, gas_left, out_offset, out_size)) return oog(gas_left);

    const bool has_value = kHasValueArg && static_cast<bool>(value);
    int64_t cost = has_value ? gas::kCallValueCost : 0;
    if constexpr (Op == CallOp::call) {
        if (has_value && st.msg.is_static) return {StatusCode::static_mode_violation, gas_left};
        // EIP-161: a new account is charged only when the call sends value to an empty account.
        if (has_value && !st.host.account_exists(dst)) cost += gas::kNewAccountCost;
    }
    if ((gas_left -= cost) < 0) return oog(gas_left);

    Message msg;
    msg.depth = st.msg.depth + 1;
    msg.code_address = dst;
    msg.input =
        in_size ? bytes_view{st.memory.data() + in_offset.w[0], static_cast<size_t>(in_size.w[0])} : bytes_view{};
    switch (Op) {
        case CallOp::call:
        case CallOp::staticcall:
            msg.kind = CallKind::call;
            msg.recipient = dst;
            msg.sender = st.msg.recipient;
            msg.value = value;
            break;
        case CallOp::callcode:
            msg.kind = CallKind::callcode;
            msg.recipient = st.msg.recipient;
            msg.sender = st.msg.recipient;
            msg.value = value;
            break;
        case CallOp::delegatecall:
            msg.kind = CallKind::delegatecall;
            msg.recipient = st.msg.recipient;
            msg.sender = st.msg.sender;
            msg.value = st.msg.value;
            break;
    }
    msg.is_static = st.msg.is_static || Op == CallOp::staticcall;

    const int64_t limit = all_but_one_64th(gas_left);
    msg.gas =
        gas_arg.fits64() && gas_arg.w[0] < static_cast<uint64_t>(limit) ? static_cast<int64_t>(gas_arg.w[0]) : limit;
    if (has_value) {
        // The stipend is free for the caller: it is returned if the callee does not use it.
        msg.gas += gas::kCallStipend;
        gas_left += gas::kCallStipend;
    }

    st.return_data.clear();
    // A call that cannot start pushes 0 and costs the caller nothing beyond the charges above.
    if (st.msg.depth >= kCallDepthLimit) return ok(gas_left);
    if (has_value && st.host.get_balance(st.msg.recipient) < value) return ok(gas_left);

    ExecResult r = st.host.call(msg);
    result = uint256{r.status == StatusCode::success ? 1u : 0u};
    if (out_size && !r.output.empty()) {
        const size_t n = std::min(static_cast<size_t>(out_size.w[0]), r.output.size());
        std::memcpy(st.memory.data() + out_offset.w[0], r.output.data(), n);
    }
    st.return_data = std::move(r.output);
    gas_left -= msg.gas - r.gas_left;
    if (r.status == StatusCode::success) st.gas_refund += r.gas_refund;
    return ok(gas_left);
}

template <CallKind Kind>
OpResult create_impl(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    if (st.msg.is_static) return {StatusCode::static_mode_violation, gas_left};
    const uint256 endowment = top[0];
    const uint256 init_offset = top[-1];
    const uint256 init_size = top[-2];
    uint256& result = Kind == CallKind::create2 ? top[-3] : top[-2];
    const uint256 salt = Kind == CallKind::create2 ? top[-3] : uint256{};
    result = uint256{};

    if (!check_memory(st, gas_left, init_offset, init_size)) return oog(gas_left);
    // EIP-3860: initcode is limited to 49152 bytes and costs 2 gas per word.
    if (init_size.w[0] > static_cast<uint64_t>(gas::kMaxInitcodeSize)) return oog(gas_left);
    const auto words = static_cast<int64_t>(num_words(init_size.w[0]));
    gas_left -= words * gas::kInitcodeWordCost;
    // EIP-1014: CREATE2 hashes the initcode to derive the address, 6 gas per word.
    if constexpr (Kind == CallKind::create2) gas_left -= words * gas::kKeccakWordCost;
    if (gas_left < 0) return oog(gas_left);

    st.return_data.clear();
    if (st.msg.depth >= kCallDepthLimit) return ok(gas_left);
    if (endowment && st.host.get_balance(st.msg.recipient) < endowment) return ok(gas_left);

    Message msg;
    msg.kind = Kind;
    msg.depth = st.msg.depth + 1;
    msg.gas = all_but_one_64th(gas_left);
    msg.sender = st.msg.recipient;
    msg.value = endowment;
    msg.input =
        init_size ? bytes_view{st.memory.data() + init_offset.w[0], static_cast<size_t>(init_size.w[0])} : bytes_view{};
    if constexpr (Kind == CallKind::create2) msg.create2_salt = to_hash(salt);

    ExecResult r = st.host.call(msg);
    gas_left -= msg.gas - r.gas_left;
    // EIP-211: a create leaves return data only when it reverted.
    if (r.status == StatusCode::revert) st.return_data = std::move(r.output);
    if (r.status == StatusCode::success) {
        result = to_word(r.create_address);
        st.gas_refund += r.gas_refund;
    }
    return ok(gas_left);
}

}  // namespace

OpResult op_call(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    return call_impl<CallOp::call>(st, top, gas_left);
}
OpResult op_callcode(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    return call_impl<CallOp::callcode>(st, top, gas_left);
}
OpResult op_delegatecall(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    return call_impl<CallOp::delegatecall>(st, top, gas_left);
}
OpResult op_staticcall(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    return call_impl<CallOp::staticcall>(st, top, gas_left);
}
OpResult op_create(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    return create_impl<CallKind::create>(st, top, gas_left);
}
OpResult op_create2(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    return create_impl<CallKind::create2>(st, top, gas_left);
}

}  // namespace swarm::vm
