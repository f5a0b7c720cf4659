#pragma once
/// The entry point a Host uses to run a call frame of a native contract (see registry.hpp for how the host
/// finds the contract from the account's code).

#include "vm/evm/host.hpp"
#include "vm/native/contract.hpp"

namespace swarm::vm::native {

/// Runs one call frame of `contract` for `msg` (CALL, STATICCALL, DELEGATECALL or CALLCODE: storage and
/// balance are msg.recipient's, as for bytecode). The host has already done what it does for any callee
/// (snapshot, value transfer, warming the recipient) and reverts the frame's writes unless the status is
/// success, as it does for the interpreter.
///
/// Returns success with the return data, gas left and the frame's refund counter; revert with the revert
/// data and gas left (refund 0); any other status with gas_left 0 and no output: out_of_gas when gas ran
/// out, static_mode_violation for a write in a static frame or a view method, internal_error for a create
/// message (native code is never created). Never throws; malformed calldata is a revert, never a crash.
/// Thread-safe as far as the host is.
ExecResult execute_native(const NativeContract& contract, Host& host, const Message& msg) noexcept;

}  // namespace swarm::vm::native
