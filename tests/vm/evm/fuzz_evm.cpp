// libFuzzer target: arbitrary bytecode with bounded gas against the TestHost. The first input byte picks
// flags (static mode, depth near the limit, a callee with the same code), the rest is the code; the
// calldata is the code itself. Checks the interpreter's invariants on every result.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "tests/vm/evm/test_host.hpp"
#include "vm/evm/vm.hpp"

namespace {

using namespace swarm;
using namespace swarm::vm;

Address make_address(uint8_t v) {
    Address a;
    a.bytes[19] = v;
    return a;
}

void check(bool ok) {
    if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    const uint8_t flags = data[0];
    const bytes_view code{data + 1, size - 1};

    test::TestHost host;
    const Address self = make_address(0xc0);
    const Address other = make_address(0xc1);
    host.accounts[self].code = test::copy_bytes(code);
    host.accounts[self].balance = 1'000'000;
    host.accounts[self].storage[1] = {7, 7};
    host.accounts[other].code =
        (flags & 4) ? test::copy_bytes(code) : bytes{0x60, 0x01, 0x60, 0x00, 0x52, 0x60, 0x20, 0x60, 0x00, 0xf3};
    host.accounts[other].balance = 5;
    host.tx.block_number = 300;
    host.tx.blob_hashes.resize(flags & 3);
    host.block_hashes[299] = Hash{};
    host.begin_transaction();

    Message msg;
    msg.recipient = self;
    msg.code_address = self;
    msg.sender = make_address(0x5e);
    msg.input = code;
    msg.value = (flags & 8) ? 3 : 0;
    msg.is_static = (flags & 16) != 0;
    msg.depth = (flags & 32) ? 1022 : 0;
    msg.gas = (flags & 64) ? 10'000 : 100'000;

    test::TestHost replay = host;
    const ExecResult r = execute(host, msg, code);
    check(r.gas_left >= 0 && r.gas_left <= msg.gas);
    const bool returns_gas = r.status == StatusCode::success || r.status == StatusCode::revert;
    check(returns_gas || r.gas_left == 0);
    check(returns_gas || r.output.empty());
    check(r.status == StatusCode::success || r.gas_refund == 0);
    check(static_cast<int>(r.status) <= static_cast<int>(StatusCode::internal_error));
    check(r.status != StatusCode::internal_error);
    if (msg.is_static) check(host.logs.empty());

    // Same code, same state: same result (the interpreter is deterministic).
    const ExecResult r2 = execute(replay, msg, code);
    check(r2.status == r.status && r2.gas_left == r.gas_left && r2.gas_refund == r.gas_refund);
    check(r2.output == r.output && replay.logs.size() == host.logs.size());
    return 0;
}
