#pragma once
/// The EVM interpreter (Cancun). Pure: it talks to the world only through Host, allocates only the frame's
/// stack and memory, and never throws. Gas accounting of every opcode is done here; value transfer,
/// snapshots, account creation, code deposit and precompiles are the host's (see host.hpp).

#include "vm/base/bytes.hpp"
#include "vm/evm/analysis.hpp"
#include "vm/evm/host.hpp"

namespace swarm::vm {

/// Runs one frame of `code` for `msg`: code is the code of msg.code_address, or for a create the initcode,
/// in which case msg.input must be empty (initcode sees no calldata) and msg.recipient the new address.
/// Returns the frame's outcome: success/revert with gas_left and output (revert data for revert), or an
/// exceptional halt with gas_left 0. gas_refund is the frame's EIP-3529 refund counter including the
/// refunds of its successful nested frames; 0 unless the status is success. Nested calls and creates go
/// through host.call(), which runs them (usually by calling execute() again). Re-entrant and thread-safe
/// as far as the host is.
ExecResult execute(Host& host, const Message& msg, bytes_view code) noexcept;

/// Same as above with code analysed beforehand by analyze(); lets a host analyse hot code once.
ExecResult execute(Host& host, const Message& msg, const AnalyzedCode& code) noexcept;

}  // namespace swarm::vm
