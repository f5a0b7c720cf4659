#include "vm/native/contract.hpp"

namespace swarm::vm::native {

const Method* NativeContract::find_method(uint32_t selector) const noexcept {
    const auto it = std::lower_bound(methods_.begin(), methods_.end(), selector,
                                     [](const Method& m, uint32_t s) { return m.selector < s; });
    return it != methods_.end() && it->selector == selector ? &*it : nullptr;
}

void NativeContract::add_method(Method m) {
    const auto it = std::lower_bound(methods_.begin(), methods_.end(), m.selector,
                                     [](const Method& a, uint32_t s) { return a.selector < s; });
    if (it != methods_.end() && it->selector == m.selector) {
        set_error(m.function.canonical() + ": selector already used by " + it->function.canonical());
        return;
    }
    methods_.insert(it, std::move(m));
}

void NativeContract::event(const EventDeclaration& e) {
    if (!e.valid())
        set_error(e.error());
    else
        events_.push_back(e.abi());
}

void NativeContract::error(const ErrorDeclaration& e) {
    if (!e.valid())
        set_error(e.error());
    else
        errors_.push_back(e.abi());
}

void NativeContract::fallback(StateMutability mutability,
                              std::function<Outcome<bytes>(CallContext&, bytes_view)> handler) {
    if (mutability == StateMutability::pure || mutability == StateMutability::view) {
        set_error("fallback: must be nonpayable or payable");
        return;
    }
    fallback_mutability_ = mutability;
    fallback_ = std::move(handler);
}

void NativeContract::receive(std::function<Outcome<void>(CallContext&)> handler) {
    receive_ = std::move(handler);
}

void NativeContract::dispatch(CallContext& ctx, bytes& out) const {
    const bytes_view input = ctx.calldata();
    const Method* m = nullptr;
    if (input.size() >= 4) {
        const uint32_t selector =
            (uint32_t{input[0]} << 24) | (uint32_t{input[1]} << 16) | (uint32_t{input[2]} << 8) | uint32_t{input[3]};
        m = find_method(selector);
    }
    if (m != nullptr) {
        const StateMutability mut = m->function.state_mutability;
        // solc: a non-payable function starts with `if callvalue() { revert(0, 0) }`.
        if (mut != StateMutability::payable && ctx.value()) {
            (void)ctx.revert_data({});
            return;
        }
        if (mut == StateMutability::view || mut == StateMutability::pure) ctx.set_read_only();
        m->invoke(ctx, input.substr(4), out);
        return;
    }
    if (input.empty() && receive_) {
        auto r = receive_(ctx);
        if (ctx.ok() && !r) (void)ctx.revert_data({});
        return;
    }
    if (fallback_) {
        if (fallback_mutability_ != StateMutability::payable && ctx.value()) {
            (void)ctx.revert_data({});
            return;
        }
        auto r = fallback_(ctx, input);
        if (!ctx.ok()) return;
        if (!r) {
            (void)ctx.revert_data({});
            return;
        }
        out = std::move(*r);
        return;
    }
    // No such function and no fallback: solc reverts with empty data.
    (void)ctx.revert_data({});
}

ContractAbi NativeContract::abi() const {
    ContractAbi abi;
    for (const Method& m : methods_) abi.functions.push_back(m.function);
    abi.events = events_;
    abi.errors = errors_;
    if (fallback_) abi.fallback = fallback_mutability_;
    abi.receive = static_cast<bool>(receive_);
    return abi;
}

}  // namespace swarm::vm::native
