// CALL, CALLCODE, DELEGATECALL, STATICCALL, CREATE, CREATE2, RETURNDATA* and SELFDESTRUCT.
#include <pthread.h>

#include <functional>

#include "tests/vm/evm/evm_fixture.hpp"

namespace swarm::vm::test {
namespace {

/// Runs `fn` on a thread with a 256 MiB stack and waits for it.
void run_on_large_stack(const std::function<void()>& fn) {
    pthread_attr_t attr;
    ASSERT_EQ(pthread_attr_init(&attr), 0);
    ASSERT_EQ(pthread_attr_setstacksize(&attr, size_t{256} << 20), 0);
    pthread_t thread;
    auto trampoline = [](void* arg) -> void* {
        (*static_cast<const std::function<void()>*>(arg))();
        return nullptr;
    };
    ASSERT_EQ(pthread_create(&thread, &attr, trampoline, const_cast<std::function<void()>*>(&fn)), 0);
    ASSERT_EQ(pthread_join(thread, nullptr), 0);
    pthread_attr_destroy(&attr);
}

class CallTest : public EvmTest {
  protected:
    const Address kTarget = make_address(0x7a49e7);

    void use_canned(StatusCode status, int64_t gas_left, bytes output = {}, int64_t refund = 0) {
        host.use_canned_result = true;
        host.canned_result = ExecResult{};
        host.canned_result.status = status;
        host.canned_result.gas_left = gas_left;
        host.canned_result.output = std::move(output);
        host.canned_result.gas_refund = refund;
    }
};

TEST_F(CallTest, CallRunsTheTargetAndCopiesItsOutput) {
    host.accounts[kTarget].code = (push(0x2a) + ret_top()).code;
    execute(call(OP_CALL).gas(0xffff).address(kTarget).output(0, 32) + ret(0, 64));
    ASSERT_EQ(result.status, StatusCode::success);
    ASSERT_EQ(result.output.size(), 64u);
    EXPECT_EQ(load_be32(result.output.data()), 0x2a);
    ASSERT_EQ(host.calls.size(), 1u);
    const Message& m = host.calls[0].msg;
    EXPECT_EQ(m.kind, CallKind::call);
    EXPECT_EQ(m.recipient, kTarget);
    EXPECT_EQ(m.code_address, kTarget);
    EXPECT_EQ(m.sender, kContract);
    EXPECT_EQ(m.depth, 1);
    EXPECT_FALSE(m.is_static);
    EXPECT_EQ(m.gas, 0xffff);
}

TEST_F(CallTest, CallGasAccounting) {
    use_canned(StatusCode::success, 400);
    // 7 pushes, CALL 100, cold target 2500, one word of output memory, callee used 1000 - 400.
    execute(call(OP_CALL).gas(1000).address(kTarget).output(0, 32));
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(host.calls.at(0).msg.gas, 1000);
    EXPECT_EQ(gas_used(), 21 + 100 + 2500 + 3 + 600);
    // The target is warm now.
    execute(call(OP_CALL).gas(1000).address(kTarget));
    EXPECT_EQ(gas_used(), 21 + 100 + 600);
}

TEST_F(CallTest, CallPassesAllButOne64th) {
    use_canned(StatusCode::success, 0);
    host.warm_accounts.insert(kTarget);
    execute(100000, call(OP_CALL).gas(uint256::max()).address(kTarget));
    const int64_t left = 100000 - 21 - 100;
    EXPECT_EQ(host.calls.at(0).msg.gas, left - left / 64);
    EXPECT_EQ(result.gas_left, left / 64);
}

TEST_F(CallTest, ValueCallToNewAccountChargesTransferAndCreationAndGivesStipend) {
    use_canned(StatusCode::success, 2300);
    host.accounts[kContract].balance = 10;
    execute(call(OP_CALL).gas(0).address(kTarget).value(1));
    ASSERT_EQ(result.status, StatusCode::success);
    const Message& m = host.calls.at(0).msg;
    EXPECT_EQ(m.gas, 2300);
    EXPECT_EQ(m.value, 1);
    // The callee left its 2300 stipend unused, which goes back to the caller.
    EXPECT_EQ(gas_used(), 21 + 100 + 2500 + 9000 + 25000 - 2300);
    // Existing account: no 25000.
    host.accounts[kTarget].balance = 1;
    execute(call(OP_CALL).gas(0).address(kTarget).value(1));
    EXPECT_EQ(gas_used(), 21 + 100 + 9000 - 2300);
}

TEST_F(CallTest, CallerKeepsTheStipendWhenTheCallCannotStart) {
    // Not enough balance: push 0, no host call; the callee's gas, stipend included, goes back to the caller.
    host.accounts[kContract].balance = 0;
    host.warm_accounts.insert(kTarget);
    host.accounts[kTarget].balance = 1;
    execute(call(OP_CALL).gas(5000).address(kTarget).value(1) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 0);
    EXPECT_TRUE(host.calls.empty());
    EXPECT_EQ(gas_used(), 21 + 100 + 9000 - 2300 + 15);
}

TEST_F(CallTest, DepthLimitPushesZero) {
    msg.depth = 1024;
    host.warm_accounts.insert(kTarget);
    execute(call(OP_CALL).gas(5000).address(kTarget) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 0);
    EXPECT_TRUE(host.calls.empty());
    EXPECT_EQ(gas_used(), 21 + 100 + 15);
    msg.depth = 1023;
    execute(call(OP_CALL).gas(5000).address(kTarget) + ret_top());
    EXPECT_EQ(output_word(), 1);
    EXPECT_EQ(host.calls.at(0).msg.depth, 1024);
}

TEST_F(CallTest, RecursionStopsAtTheDepthLimit) {
    // A contract that calls itself with all its gas and returns how deep the chain went: the TestHost
    // runs every frame, so this exercises 1025 real frames (depths 0..1024).
    // depth counter: each frame stores (callee's returned word + 1).
    const Bytecode self = call(OP_CALL).gas(bc(OP_GAS)).address(bc(OP_ADDRESS)).output(0, 32) + OP_POP + mload(0) +
                          push(1) + OP_ADD + ret_top();
    host.accounts[kContract].code = self.code;
    // 1025 nested interpreter and test-host frames on the native stack: run them on a thread with a
    // stack large enough for sanitizer builds too.
    run_on_large_stack([&] { execute(1'000'000'000'000, self); });
    ASSERT_EQ(result.status, StatusCode::success);
    // The frame at depth 1024 cannot call: it returns 0 + 1, so depth 0 returns 1025.
    EXPECT_EQ(output_word(), 1025);
}

TEST_F(CallTest, CallOutputIsTruncatedToTheOutputRegion) {
    use_canned(StatusCode::success, 0, bytes(64, 0xcc));
    execute(mstore(0, uint256::max()) + mstore(32, uint256::max()) +
            call(OP_CALL).gas(0).address(kTarget).output(10, 4) + OP_POP + ret(0, 64));
    ASSERT_EQ(result.status, StatusCode::success);
    bytes expected(64, 0xff);
    for (int i = 10; i < 14; ++i) expected[i] = 0xcc;
    EXPECT_EQ(result.output, expected);
}

TEST_F(CallTest, ShortCallOutputLeavesTheRestOfTheRegion) {
    use_canned(StatusCode::success, 0, bytes(2, 0xcc));
    execute(mstore(0, uint256::max()) + call(OP_CALL).gas(0).address(kTarget).output(0, 32) + OP_POP + ret(0, 32));
    bytes expected(32, 0xff);
    expected[0] = expected[1] = 0xcc;
    EXPECT_EQ(result.output, expected);
}

TEST_F(CallTest, FailedCallPushesZeroAndKeepsRevertData) {
    use_canned(StatusCode::revert, 300, bytes{1, 2, 3}, 500);
    host.warm_accounts.insert(kTarget);
    execute(call(OP_CALL).gas(1000).address(kTarget) + bc(OP_RETURNDATASIZE) + OP_ADD + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 3);      // 0 + RETURNDATASIZE
    EXPECT_EQ(result.gas_refund, 0);  // a failed frame's refund is dropped
    EXPECT_EQ(gas_used(), 21 + 100 + 700 + 2 + 3 + 15);
}

TEST_F(CallTest, SuccessfulCallAddsTheChildsRefund) {
    use_canned(StatusCode::success, 0, {}, 4800);
    execute(call(OP_CALL).gas(0).address(kTarget));
    EXPECT_EQ(result.gas_refund, 4800);
    use_canned(StatusCode::out_of_gas, 0, {}, 4800);
    execute(call(OP_CALL).gas(0).address(kTarget));
    EXPECT_EQ(result.gas_refund, 0);
}

TEST_F(CallTest, DelegatecallKeepsSenderValueAndRecipient) {
    use_canned(StatusCode::success, 0);
    msg.value = 77;
    execute(mstore8(0, 0xab) + call(OP_DELEGATECALL).gas(0).address(kTarget).input(0, 1));
    ASSERT_EQ(result.status, StatusCode::success);
    const RecordedCall& c = host.calls.at(0);
    EXPECT_EQ(c.msg.kind, CallKind::delegatecall);
    EXPECT_EQ(c.msg.recipient, kContract);
    EXPECT_EQ(c.msg.code_address, kTarget);
    EXPECT_EQ(c.msg.sender, kSender);
    EXPECT_EQ(c.msg.value, 77);
    EXPECT_EQ(c.input, bytes{0xab});
}

TEST_F(CallTest, CallcodeRunsTargetCodeOnOwnAccount) {
    use_canned(StatusCode::success, 0);
    host.accounts[kContract].balance = 5;
    execute(call(OP_CALLCODE).gas(0).address(kTarget).value(5));
    ASSERT_EQ(result.status, StatusCode::success);
    const Message& m = host.calls.at(0).msg;
    EXPECT_EQ(m.kind, CallKind::callcode);
    EXPECT_EQ(m.recipient, kContract);
    EXPECT_EQ(m.sender, kContract);
    EXPECT_EQ(m.code_address, kTarget);
    EXPECT_EQ(m.value, 5);
    EXPECT_EQ(m.gas, 2300);
    // CALLCODE never creates the target: no 25000 even though it does not exist.
    EXPECT_EQ(gas_used(), 21 + 100 + 2500 + 9000);
}

TEST_F(CallTest, StaticcallSetsStaticMode) {
    use_canned(StatusCode::success, 0);
    execute(call(OP_STATICCALL).gas(0).address(kTarget));
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_TRUE(host.calls.at(0).msg.is_static);
    EXPECT_EQ(host.calls.at(0).msg.kind, CallKind::call);
    EXPECT_EQ(gas_used(), 18 + 100 + 2500);
}

TEST_F(CallTest, ReturndataCopyBounds) {
    use_canned(StatusCode::success, 0, bytes{1, 2, 3, 4});
    const Bytecode prefix = call(OP_CALL).gas(0).address(kTarget) + OP_POP;
    execute(prefix + op(OP_RETURNDATACOPY, {0, 1, 3}) + ret(0, 3));
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(result.output, (bytes{2, 3, 4}));

    const std::pair<Bytecode, StatusCode> cases[] = {
        {op(OP_RETURNDATACOPY, {0, 0, 4}), StatusCode::success},
        {op(OP_RETURNDATACOPY, {0, 4, 0}), StatusCode::success},
        {op(OP_RETURNDATACOPY, {0, 1, 4}), StatusCode::invalid_memory_access},
        {op(OP_RETURNDATACOPY, {0, 5, 0}), StatusCode::invalid_memory_access},
        {op(OP_RETURNDATACOPY, {0, uint256{1} << 64, 0}), StatusCode::invalid_memory_access},
        {op(OP_RETURNDATACOPY, {0, 2, uint256::max() - 1}), StatusCode::out_of_gas},
    };
    for (const auto& [code, status] : cases) {
        execute(prefix + code);
        EXPECT_EQ(result.status, status) << to_hex(code.code);
        if (status != StatusCode::success) {
            EXPECT_EQ(result.gas_left, 0);
        }
    }
    // Before any call the return data is empty.
    execute(op(OP_RETURNDATACOPY, {0, 0, 1}));
    EXPECT_EQ(result.status, StatusCode::invalid_memory_access);
    execute(bc(OP_RETURNDATASIZE) + ret_top());
    EXPECT_EQ(output_word(), 0);
}

TEST_F(CallTest, CallMemoryRegionsAreCharged) {
    use_canned(StatusCode::success, 0);
    host.warm_accounts.insert(kTarget);
    execute(call(OP_CALL).gas(0).address(kTarget).input(0, 64).output(100, 28));  // input 2 words, output 4
    EXPECT_EQ(gas_used(), 21 + 100 + memory_cost(4));
    execute(call(OP_CALL).gas(0).address(kTarget).input(uint256{1} << 40, 1));
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
}

TEST_F(CallTest, CreateDeploysCodeThroughTheHost) {
    const Bytecode runtime = push(0x2a) + ret_top();
    const Bytecode init = deploy(runtime);
    host.accounts[kContract].balance = 1000;
    execute(mstore_bytes(0, init.code) + create(7, 0, init.size()) + OP_DUP1 + OP_EXTCODESIZE + push(32) + OP_MSTORE +
            mstore(0) + ret(0, 64));
    ASSERT_EQ(result.status, StatusCode::success);
    const Address created = to_address(load_be32(result.output.data()));
    EXPECT_FALSE(created.is_zero());
    EXPECT_EQ(load_be32(result.output.data() + 32), runtime.size());
    EXPECT_EQ(host.accounts[created].code, runtime.code);
    EXPECT_EQ(host.accounts[created].balance, 7);
    const Message& m = host.calls.at(0).msg;
    EXPECT_EQ(m.kind, CallKind::create);
    EXPECT_EQ(m.sender, kContract);
    EXPECT_EQ(host.calls.at(0).input, init.code);
}

TEST_F(CallTest, CreateGasAccounting) {
    use_canned(StatusCode::success, 0);
    // 3 pushes, CREATE 32000, 2 words of initcode at 2 each, 2 words of memory.
    execute(100000, create(0, 0, 33));
    const int64_t before_call = 9 + 32000 + 4 + memory_cost(2);
    const int64_t left = 100000 - before_call;
    EXPECT_EQ(host.calls.at(0).msg.gas, left - left / 64);
    EXPECT_EQ(result.gas_left, left / 64);
    EXPECT_EQ(host.calls.at(0).msg.value, 0);
    // CREATE2 also pays 6 per word for hashing the initcode (EIP-1014).
    host.calls.clear();
    execute(100000, create2(0, 0, 33, 0x5a17));
    const int64_t before_call2 = 12 + 32000 + 4 + 12 + memory_cost(2);
    const int64_t left2 = 100000 - before_call2;
    EXPECT_EQ(host.calls.at(0).msg.gas, left2 - left2 / 64);
    EXPECT_EQ(host.calls.at(0).msg.kind, CallKind::create2);
    EXPECT_EQ(to_word(host.calls.at(0).msg.create2_salt), 0x5a17);
}

TEST_F(CallTest, InitcodeSizeLimit) {
    use_canned(StatusCode::success, 0);
    execute(create(0, 0, 49152));
    EXPECT_EQ(result.status, StatusCode::success);
    execute(create(0, 0, 49153));
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
    execute(create2(0, 0, 49153, 0));
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
}

TEST_F(CallTest, CreateReturnDataOnlyOnRevert) {
    use_canned(StatusCode::revert, 0, bytes{9, 9});
    execute(create(0, 0, 0) + bc(OP_RETURNDATASIZE) + ret_top());
    EXPECT_EQ(output_word(), 2);
    use_canned(StatusCode::success, 0, bytes{9, 9});
    host.canned_result.create_address = kTarget;
    execute(create(0, 0, 0) + bc(OP_RETURNDATASIZE) + OP_ADD + ret_top());
    EXPECT_EQ(output_word(), to_word(kTarget));
}

TEST_F(CallTest, CreateThatCannotStartPushesZero) {
    use_canned(StatusCode::success, 0);
    host.canned_result.create_address = kTarget;
    execute(create(1, 0, 0) + ret_top());  // no balance
    EXPECT_EQ(output_word(), 0);
    EXPECT_EQ(gas_used(), 9 + 32000 + 15);
    msg.depth = 1024;
    execute(create(0, 0, 0) + ret_top());
    EXPECT_EQ(output_word(), 0);
    EXPECT_TRUE(host.calls.empty());
}

TEST_F(CallTest, Create2AddressDependsOnSalt) {
    const Bytecode init = deploy(bc(OP_STOP));
    const Bytecode code = mstore_bytes(0, init.code) + create2(0, 0, init.size(), 1) + mstore(64) +
                          create2(0, 0, init.size(), 2) + mstore(96) + create2(0, 0, init.size(), 1) + mstore(128) +
                          ret(64, 96);
    execute(code);
    ASSERT_EQ(result.status, StatusCode::success);
    const uint256 a = load_be32(result.output.data());
    const uint256 b = load_be32(result.output.data() + 32);
    const uint256 c = load_be32(result.output.data() + 64);
    EXPECT_NE(a, 0);
    EXPECT_NE(b, 0);
    EXPECT_NE(a, b);
    EXPECT_EQ(c, 0);  // same salt again: the test host reports an address collision
}

TEST_F(CallTest, SelfdestructCosts) {
    const Address beneficiary = make_address(0xbe4e);
    execute(selfdestruct(beneficiary));
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(gas_used(), 3 + 5000 + 2600);
    ASSERT_EQ(host.selfdestructs.size(), 1u);
    EXPECT_EQ(host.selfdestructs[0], std::make_pair(kContract, beneficiary));
    // Warm now; no balance, so no new-account charge.
    execute(selfdestruct(beneficiary));
    EXPECT_EQ(gas_used(), 3 + 5000);
    // With a balance and an empty beneficiary: 25000 more.
    host.accounts[kContract].balance = 10;
    execute(selfdestruct(make_address(0xbe4f)));
    EXPECT_EQ(gas_used(), 3 + 5000 + 2600 + 25000);
    EXPECT_EQ(host.accounts[make_address(0xbe4f)].balance, 10);
    // Code after SELFDESTRUCT does not run.
    execute(selfdestruct(beneficiary) + push(1) + ret_top());
    EXPECT_TRUE(result.output.empty());
}

}  // namespace
}  // namespace swarm::vm::test
