// EVM bytecode and native contracts calling each other through one host: what chain/execution will do.
#include <gtest/gtest.h>

#include "contracts/token/token.hpp"
#include "tests/vm/native/evm_asm.hpp"
#include "tests/vm/native/test_host.hpp"
#include "vm/abi/revert.hpp"
#include "vm/evm/vm.hpp"
#include "vm/native/abi_types.hpp"

namespace swarm::vm::native {
namespace {

using testing::addr;
using testing::Asm;
using testing::forwarder;
namespace op = testing::op;

/// A native contract that calls whatever it is told to.
class Caller final : public NativeContract {
  public:
    Caller() : NativeContract("test:caller") {
        method("function relay(address target, bytes data) returns (bytes)", &Caller::relay);
    }

  private:
    Outcome<bytes> relay(CallContext& ctx, Address target, const bytes& data) const {
        CallResult r = ctx.call(target, uint256{}, data);
        if (!r.ok()) return ctx.revert_data(r.output);
        return r.output;
    }
};

class EvmInteropTest : public ::testing::Test {
  protected:
    EvmInteropTest() : host(registry) {
        EXPECT_TRUE(contracts::token::register_token(registry));
        EXPECT_TRUE(registry.add(std::make_unique<Caller>()));
        host.evm = [](Host& h, const Message& m, bytes_view code) { return vm::execute(h, m, code); };
        contracts::token::TokenGenesis g;
        g.holders = {{kProxy, uint256{100}}, {kStaticProxy, uint256{5}}};
        host.set_code(kToken, contracts::token::code());
        const auto slots = contracts::token::genesis_storage(g);
        for (const auto& [k, v] : *slots) host.set_storage_raw(kToken, k, v);
        host.set_code(kProxy, forwarder(kToken, false));
        host.set_code(kStaticProxy, forwarder(kToken, true));
        host.set_code(kCaller, native_code("test:caller"));
    }

    uint256 balance(const Address& who) {
        const bytes in = abi_encode_call("balanceOf(address)", who);
        const ExecResult r = host.transact(kUser, kToken, in);
        EXPECT_EQ(r.status, StatusCode::success);
        return r.output.size() == 32 ? load_be32(r.output.data()) : uint256{};
    }

    const Address kUser = addr(0xe0a);
    const Address kCarol = addr(0xca201);
    const Address kToken = addr(0x70c0);
    const Address kProxy = addr(0xb1);
    const Address kStaticProxy = addr(0xb2);
    const Address kCaller = addr(0xc1);
    NativeRegistry registry;
    testing::TestHost host;
};

TEST_F(EvmInteropTest, BytecodeCallsTheNativeToken) {
    const bytes in = abi_encode_call("transfer(address,uint256)", kCarol, uint256{30});
    const ExecResult r = host.transact(kUser, kProxy, in);
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(true));
    EXPECT_EQ(balance(kProxy), uint256{70});
    EXPECT_EQ(balance(kCarol), uint256{30});
    ASSERT_EQ(host.logs().size(), 1u);
    EXPECT_EQ(host.logs()[0].address, kToken);
    EXPECT_EQ(host.logs()[0].topics[1], Hash::from_view(abi_encode(kProxy)));  // msg.sender is the bytecode
}

TEST_F(EvmInteropTest, NativeRevertReasonsReachTheBytecode) {
    const bytes in = abi_encode_call("transfer(address,uint256)", kCarol, uint256{101});
    const ExecResult r = host.transact(kUser, kProxy, in);
    ASSERT_EQ(r.status, StatusCode::revert);
    EXPECT_EQ(*decode_error_string(r.output), "ERC20: transfer amount exceeds balance");
    EXPECT_EQ(balance(kProxy), uint256{100});
}

TEST_F(EvmInteropTest, StaticcallReadsButCannotWrite) {
    bytes in = abi_encode_call("balanceOf(address)", kStaticProxy);
    ExecResult r = host.transact(kUser, kStaticProxy, in);
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(uint256{5}));
    in = abi_encode_call("transfer(address,uint256)", kCarol, uint256{1});
    r = host.transact(kUser, kStaticProxy, in);
    EXPECT_EQ(r.status, StatusCode::revert);  // the native frame failed with a static violation
    EXPECT_TRUE(r.output.empty());
    EXPECT_EQ(balance(kStaticProxy), uint256{5});
}

TEST_F(EvmInteropTest, BytecodeSeesNativeCode) {
    Asm a;
    a.push(kToken)(op::kExtCodeSize).return_top();
    host.set_code(addr(0xb3), a.build());
    const ExecResult r = host.transact(kUser, addr(0xb3), {});
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(uint256{2 + contracts::token::kKind.size()}));
}

TEST_F(EvmInteropTest, NativeContractsCallBytecode) {
    // Target bytecode: SSTORE(0, CALLDATALOAD(0)); return 7.
    Asm t;
    t.push(uint256{})(op::kCallDataLoad).push(uint256{})(op::kSstore).push(uint256{7}).return_top();
    const Address target = addr(0xb4);
    host.set_code(target, t.build());
    const bytes payload = abi_encode(uint256{42});
    const bytes in = abi_encode_call("relay(address,bytes)", target, payload);
    const ExecResult r = host.transact(kUser, kCaller, in);
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(abi_encode(uint256{7})));
    EXPECT_EQ(host.storage_raw(target, 0), uint256{42});
    // The native frame paid the callee's gas: more than the SSTORE's 22100.
    EXPECT_GT(1'000'000 - r.gas_left, 22100);
}

}  // namespace
}  // namespace swarm::vm::native
