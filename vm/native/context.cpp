#include "vm/native/context.hpp"

#include "vm/abi/revert.hpp"

namespace swarm::vm::native {

CallContext::CallContext(Host& host, const Message& msg) noexcept
    : host_(host), msg_(msg), gas_left_(msg.gas > 0 ? msg.gas : 0) {}

bool CallContext::charge(int64_t gas) noexcept {
    if (!ok()) return false;
    if (gas < 0 || gas > gas_left_) {
        (void)fail_with(StatusCode::out_of_gas);
        return false;
    }
    gas_left_ -= gas;
    return true;
}

uint256 CallContext::load(const uint256& slot) noexcept {
    if (!ok()) return {};
    const bool cold = host_.access_storage(self(), slot) == AccessStatus::cold;
    if (!charge(cold ? gas::kColdSload : gas::kWarmAccess)) return {};
    return host_.get_storage(self(), slot);
}

void CallContext::store(const uint256& slot, const uint256& value) noexcept {
    if (!ok()) return;
    if (writes_forbidden()) {
        (void)fail_with(StatusCode::static_mode_violation);
        return;
    }
    // EIP-2200: SSTORE with no more than the stipend left fails, whatever it would cost.
    if (gas_left_ <= gas::kSstoreSentry) {
        (void)fail_with(StatusCode::out_of_gas);
        return;
    }
    const bool cold = host_.access_storage(self(), slot) == AccessStatus::cold;
    const StorageStatus st = host_.set_storage(self(), slot, value);
    const gas::SstoreCost cost = gas::sstore_cost(st);
    // If this runs out of gas the write is already in the host's state; the frame fails and the host's
    // snapshot for this frame discards it, exactly as for the interpreter.
    if (!charge(cost.gas + (cold ? gas::kColdSload : 0))) return;
    gas_refund_ += cost.refund;
}

uint256 CallContext::tload(const uint256& slot) noexcept {
    if (!charge(gas::kWarmAccess)) return {};
    return host_.get_transient_storage(self(), slot);
}

void CallContext::tstore(const uint256& slot, const uint256& value) noexcept {
    if (!ok()) return;
    if (writes_forbidden()) {
        (void)fail_with(StatusCode::static_mode_violation);
        return;
    }
    if (!charge(gas::kWarmAccess)) return;
    host_.set_transient_storage(self(), slot, value);
}

uint256 CallContext::balance(const Address& addr) noexcept {
    if (!ok()) return {};
    const bool cold = host_.access_account(addr) == AccessStatus::cold;
    if (!charge(cold ? gas::kColdAccountAccess : gas::kWarmAccess)) return {};
    return host_.get_balance(addr);
}

size_t CallContext::code_size(const Address& addr) noexcept {
    if (!ok()) return 0;
    const bool cold = host_.access_account(addr) == AccessStatus::cold;
    if (!charge(cold ? gas::kColdAccountAccess : gas::kWarmAccess)) return 0;
    return host_.get_code_size(addr);
}

CallResult CallContext::call(const Address& to, const uint256& value, bytes_view input, std::optional<int64_t> gas,
                             bool is_static) noexcept {
    CallResult r;
    if (!ok()) {
        r.status = status_;
        return r;
    }
    const bool has_value = static_cast<bool>(value);
    if (has_value && writes_forbidden()) {
        (void)fail_with(StatusCode::static_mode_violation);
        r.status = status_;
        return r;
    }
    // Yellow Paper / EIP-2929 CALL costs, charged before the callee runs.
    int64_t cost = host_.access_account(to) == AccessStatus::cold ? gas::kColdAccountAccess : gas::kWarmAccess;
    if (has_value) {
        cost += gas::kCallValue;
        if (!host_.account_exists(to)) cost += gas::kNewAccount;
    }
    // Input is passed from memory in the EVM; its words count like return data here.
    cost += gas::kEncodeWord * static_cast<int64_t>((input.size() + 31) / 32);
    if (!charge(cost)) {
        r.status = status_;
        return r;
    }
    // EIP-150: all but one 64th.
    const int64_t available = gas_left_ - gas_left_ / gas::kCallGasRetainDivisor;
    int64_t child_gas = gas && *gas >= 0 && *gas < available ? *gas : available;
    if (has_value) {
        // The stipend is free for the caller: it is given to both, and what the callee does not use returns.
        child_gas += gas::kCallStipend;
        gas_left_ += gas::kCallStipend;
    }
    if (msg_.depth + 1 > gas::kMaxCallDepth) {
        r.status = StatusCode::call_depth_exceeded;
        return r;
    }
    if (has_value && host_.get_balance(self()) < value) {
        r.status = StatusCode::insufficient_balance;
        return r;
    }
    Message m;
    m.kind = CallKind::call;
    // solc compiles external calls in view functions as STATICCALL; a view method here does the same.
    m.is_static = writes_forbidden() || is_static;
    m.depth = msg_.depth + 1;
    m.gas = child_gas;
    m.recipient = to;
    m.code_address = to;
    m.sender = self();
    m.input = input;
    m.value = value;
    ExecResult res = host_.call(m);
    const int64_t left = res.gas_left < 0 ? 0 : (res.gas_left > child_gas ? child_gas : res.gas_left);
    gas_left_ -= child_gas - left;
    gas_refund_ += res.gas_refund;
    r.status = res.status;
    r.output = std::move(res.output);
    r.gas_used = child_gas - left;
    return r;
}

void CallContext::emit_log(std::span<const Hash> topics, bytes_view data) noexcept {
    if (!ok()) return;
    if (writes_forbidden()) {
        (void)fail_with(StatusCode::static_mode_violation);
        return;
    }
    if (topics.size() > 4) {
        (void)fail_with(StatusCode::internal_error);
        return;
    }
    const int64_t cost = gas::kLogBase + gas::kLogTopic * static_cast<int64_t>(topics.size()) +
                         gas::kLogDataByte * static_cast<int64_t>(data.size());
    if (!charge(cost)) return;
    host_.emit_log(self(), data, topics);
}

tl::unexpected<Halt> CallContext::revert(std::string_view reason) noexcept {
    return revert_data(encode_error_string(reason));
}

tl::unexpected<Halt> CallContext::revert_data(bytes data) noexcept {
    if (ok()) {
        status_ = StatusCode::revert;
        output_ = std::move(data);
    }
    return halt();
}

tl::unexpected<Halt> CallContext::panic(uint64_t code) noexcept {
    return revert_data(encode_panic(uint256{code}));
}

tl::unexpected<Halt> CallContext::fail_with(StatusCode status) noexcept {
    if (ok()) {
        status_ = status == StatusCode::success ? StatusCode::internal_error : status;
        output_.clear();
        if (status_ != StatusCode::revert) gas_left_ = 0;
    }
    return halt();
}

}  // namespace swarm::vm::native
