#include "vm/native/execute.hpp"

namespace swarm::vm::native {

ExecResult execute_native(const NativeContract& contract, Host& host, const Message& msg) noexcept {
    ExecResult result;
    if (msg.kind == CallKind::create || msg.kind == CallKind::create2) {
        result.status = StatusCode::internal_error;
        return result;
    }
    CallContext ctx(host, msg);
    bytes out;
    if (ctx.charge(gas::kCallBase)) contract.dispatch(ctx, out);
    if (ctx.status() == StatusCode::success)
        (void)ctx.charge(gas::kEncodeWord * static_cast<int64_t>((out.size() + 31) / 32));
    else if (ctx.status() == StatusCode::revert)
        (void)ctx.charge(gas::kEncodeWord * static_cast<int64_t>((ctx.revert_output().size() + 31) / 32));

    result.status = ctx.status();
    switch (ctx.status()) {
        case StatusCode::success:
            result.gas_left = ctx.gas_left();
            result.gas_refund = ctx.gas_refund();
            result.output = std::move(out);
            break;
        case StatusCode::revert:
            result.gas_left = ctx.gas_left();
            result.output = ctx.revert_output();
            break;
        default:
            break;
    }
    return result;
}

}  // namespace swarm::vm::native
