// Control flow, halting, stack limits, undefined opcodes and out of gas at every step.
#include "tests/vm/evm/evm_fixture.hpp"

namespace swarm::vm::test {
namespace {

TEST_F(EvmTest, EmptyCodeSucceedsWithoutCost) {
    execute(bytes_view{});
    EXPECT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(result.gas_left, kDefaultGas);
    EXPECT_TRUE(result.output.empty());
}

TEST_F(EvmTest, RunningOffTheEndStops) {
    execute(push(1) + push(2));
    EXPECT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(gas_used(), 6);
}

TEST_F(EvmTest, JumpToJumpdest) {
    // 0: PUSH1 4, 2: JUMP, 3: INVALID, 4: JUMPDEST, then return 7
    execute(jump(4) + OP_INVALID + OP_JUMPDEST + push(7) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 7);
    EXPECT_EQ(gas_used(), 3 + 8 + 1 + 3 + 15);
}

TEST_F(EvmTest, BadJumpDestinations) {
    const std::pair<Bytecode, const char*> cases[] = {
        {jump(3) + OP_STOP + OP_STOP, "not a JUMPDEST"},
        {jump(4) + raw("605b") + OP_JUMPDEST, "a 0x5b inside PUSH1 data"},
        {jump(100) + OP_JUMPDEST, "past the end of the code"},
        {jump(uint256{1} << 64) + OP_JUMPDEST, "beyond 64 bits"},
        {jumpi(7, 1) + OP_JUMPDEST, "conditional past the end"},
    };
    for (const auto& [code, what] : cases) {
        execute(code);
        EXPECT_EQ(result.status, StatusCode::bad_jump_destination) << what;
        EXPECT_EQ(result.gas_left, 0) << what;
    }
}

TEST_F(EvmTest, JumpiFallsThroughOnZeroWithoutCheckingTheDestination) {
    execute(jumpi(1000, 0) + push(5) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 5);
    // 0: PUSH1 1, PUSH1 9, JUMPI; 5: PUSH1 1, STOP, STOP; 9: JUMPDEST
    execute(jumpi(9, 1) + push(1) + OP_STOP + raw("00") + OP_JUMPDEST + push(9) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 9);
}

TEST_F(EvmTest, CountingLoop) {
    // i = 10; do { i -= 1 } while (i != 0); return i + 42. The JUMPI condition is a DUP1 of i.
    const Bytecode code =
        push(10) + OP_JUMPDEST + push(1) + OP_SWAP1 + OP_SUB + jumpi(2, bc(OP_DUP1)) + push(42) + OP_ADD + ret_top();
    execute(code);
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 42);
    // Per iteration: JUMPDEST 1, PUSH 3, SWAP 3, SUB 3, DUP 3, PUSH 3, JUMPI 10 = 26.
    EXPECT_EQ(gas_used(), 3 + 10 * 26 + 3 + 3 + 15);
}

TEST_F(EvmTest, ReturnAndRevertOutput) {
    execute(mstore(0, 0xaabb) + ret(30, 2));
    EXPECT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(result.output, (bytes{0xaa, 0xbb}));
    execute(mstore(0, 0xaabb) + revert(30, 2));
    EXPECT_EQ(result.status, StatusCode::revert);
    EXPECT_EQ(result.output, (bytes{0xaa, 0xbb}));
    EXPECT_EQ(gas_used(), 12 + 6);  // REVERT returns the remaining gas
    execute(ret(0, 64));            // RETURN expands memory
    EXPECT_EQ(result.output, bytes(64, 0));
    EXPECT_EQ(gas_used(), 6 + 6);
}

TEST_F(EvmTest, RevertDropsTheRefund) {
    host.accounts[kContract].storage[1] = {5, 5};
    host.warm_slot(kContract, 1);
    execute(sstore(1, 0));
    EXPECT_EQ(result.gas_refund, 4800);
    host.accounts[kContract].storage[1] = {5, 5};
    execute(sstore(1, 0) + revert(0, 0));
    EXPECT_EQ(result.status, StatusCode::revert);
    EXPECT_EQ(result.gas_refund, 0);
}

TEST_F(EvmTest, InvalidConsumesAllGas) {
    execute(push(1) + OP_INVALID);
    EXPECT_EQ(result.status, StatusCode::invalid_instruction);
    EXPECT_EQ(result.gas_left, 0);
    EXPECT_TRUE(result.output.empty());
}

TEST_F(EvmTest, EveryUndefinedOpcodeIsRejected) {
    int undefined = 0;
    for (int opcode = 0; opcode < 256; ++opcode) {
        if (is_defined(static_cast<uint8_t>(opcode))) continue;
        ++undefined;
        execute(push(1) + Bytecode{bytes{static_cast<uint8_t>(opcode)}});
        EXPECT_EQ(result.status, StatusCode::undefined_instruction) << opcode;
        EXPECT_EQ(result.gas_left, 0) << opcode;
    }
    // Cancun defines 149 opcodes (incl. INVALID).
    EXPECT_EQ(undefined, 256 - 149);
}

TEST_F(EvmTest, StackHoldsExactly1024Items) {
    execute(1024 * bc(OP_PUSH0));
    EXPECT_EQ(result.status, StatusCode::success);
    execute(1025 * bc(OP_PUSH0));
    EXPECT_EQ(result.status, StatusCode::stack_overflow);
    EXPECT_EQ(result.gas_left, 0);
    execute(1024 * bc(OP_PUSH0) + OP_DUP1);
    EXPECT_EQ(result.status, StatusCode::stack_overflow);
    execute(1024 * bc(OP_PUSH0) + OP_ADD + OP_PC);  // pop one, push one: fits again
    EXPECT_EQ(result.status, StatusCode::success);
}

TEST_F(EvmTest, EveryOpcodeChecksStackUnderflow) {
    for (int opcode = 0; opcode < 256; ++opcode) {
        const InstructionTraits& t = kInstructionTraits[opcode];
        if (t.name == nullptr || t.stack_req == 0) continue;
        const Bytecode code = (t.stack_req - 1) * bc(OP_PUSH0) + Bytecode{bytes{static_cast<uint8_t>(opcode)}};
        execute(code);
        EXPECT_EQ(result.status, StatusCode::stack_underflow) << t.name;
        EXPECT_EQ(result.gas_left, 0) << t.name;
    }
}

TEST_F(EvmTest, StackIsCheckedBeforeGas) {
    execute(1, bc(OP_ADD));
    EXPECT_EQ(result.status, StatusCode::stack_underflow);
}

/// Runs `code` with every gas amount from 0 up: below the requirement it must be out_of_gas (with all
/// gas consumed), from the requirement on it must succeed with the same output.
void expect_out_of_gas_until_enough(const Bytecode& code, const TestHost& initial, int64_t expected_needed = -1) {
    Message msg;
    msg.recipient = msg.code_address = make_address(0xc0de);
    msg.sender = make_address(0x5e4d);
    const AnalyzedCode analyzed = analyze(code);
    TestHost full_host = initial;
    msg.gas = 10'000'000;
    const ExecResult full = vm::execute(full_host, msg, analyzed);
    ASSERT_EQ(full.status, StatusCode::success);
    const int64_t used = msg.gas - full.gas_left;
    int64_t needed = -1;
    for (int64_t gas = 0; gas <= used + 2400; ++gas) {
        TestHost h = initial;
        msg.gas = gas;
        const ExecResult r = vm::execute(h, msg, analyzed);
        if (r.status == StatusCode::success) {
            if (needed < 0) needed = gas;
            EXPECT_EQ(r.gas_left, gas - used) << gas;
            EXPECT_EQ(r.output, full.output) << gas;
        } else {
            ASSERT_LT(needed, 0) << "failed with " << gas << " after succeeding with " << needed;
            EXPECT_EQ(r.status, StatusCode::out_of_gas) << gas;
            EXPECT_EQ(r.gas_left, 0) << gas;
        }
    }
    ASSERT_GE(needed, 0);
    EXPECT_EQ(needed, expected_needed < 0 ? used : expected_needed);
}

TEST(EvmOutOfGasTest, StraightLineProgram) {
    TestHost host;
    const Bytecode code = mstore(0, 0xffff) + keccak256(0, 40) + mstore(64) + op(OP_EXP, {3, 0x123}) + OP_POP +
                          mstore8(100, 1) + op(OP_LOG1, {0, 10, 7}) + ret(0, 128);
    expect_out_of_gas_until_enough(code, host);
}

TEST(EvmOutOfGasTest, LoopProgram) {
    TestHost host;
    const Bytecode code =
        push(5) + OP_JUMPDEST + push(1) + OP_SWAP1 + OP_SUB + OP_DUP1 + push(2) + OP_JUMPI + push(7) + ret_top();
    expect_out_of_gas_until_enough(code, host);
}

TEST(EvmOutOfGasTest, StorageAndAccessProgram) {
    TestHost host;
    host.accounts[make_address(0xba1)].balance = 3;
    // SSTORE needs more than 2300 gas left even when it costs less (EIP-2200 sentry).
    const Bytecode code = op(OP_BALANCE, {make_address(0xba1)}) + OP_POP + sload(1) + OP_POP + sstore(1, 0) +
                          tstore(1, 2) + tload(1) + ret_top();
    // Before the SSTORE: 3 + 2600 + 2 + 3 + 2100 + 2 + 6 = 4716; it must start with 2301 left.
    expect_out_of_gas_until_enough(code, host, 4716 + 2301);
    host.warm_slot(make_address(0xc0de), 1);
    // With the slot warm the no-op SSTORE costs 100 but must start with 2301 gas left: the program
    // needs 2201 more than it uses at that point.
    const Bytecode tail = sstore(1, 0);
    expect_out_of_gas_until_enough(tail, host, 6 + 2301);
}

}  // namespace
}  // namespace swarm::vm::test
