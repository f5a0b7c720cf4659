// Arithmetic, comparison and bitwise instructions: results and gas.
#include "tests/vm/evm/evm_fixture.hpp"

namespace swarm::vm::test {
namespace {

const uint256 kMax = uint256::max();
const uint256 kMin = uint256{1} << 255;  // -2^255 in two's complement
uint256 neg(uint64_t v) {
    return -uint256{v};
}

struct OpCase {
    Opcode opcode;
    std::vector<uint256> args;  ///< args[0] ends up on top of the stack
    uint256 expected;
};

std::string case_name(const OpCase& c) {
    return kInstructionTraits[c.opcode].name;
}

class OpResultTest : public EvmTest, public ::testing::WithParamInterface<OpCase> {};

TEST_P(OpResultTest, ComputesExpectedValueAndStaticGas) {
    const OpCase& c = GetParam();
    Bytecode code;
    for (auto it = c.args.rbegin(); it != c.args.rend(); ++it) code += push(*it);
    code += c.opcode;
    code += ret_top();
    execute(code);
    ASSERT_EQ(result.status, StatusCode::success) << case_name(c);
    EXPECT_EQ(output_word(), c.expected) << case_name(c) << " got " << to_hex_quantity(output_word());
    int64_t dynamic = 3;  // one word of memory for ret_top()
    if (c.opcode == OP_EXP) dynamic += 50 * count_significant_bytes(c.args[1]);
    EXPECT_EQ(gas_used(), static_gas(code.code) + dynamic) << case_name(c);
}

const OpCase kCases[] = {
    {OP_ADD, {1, 2}, 3},
    {OP_ADD, {kMax, 1}, 0},
    {OP_MUL, {6, 7}, 42},
    {OP_MUL, {kMax, kMax}, 1},
    {OP_MUL, {uint256{1} << 128, uint256{1} << 128}, 0},
    {OP_SUB, {5, 7}, neg(2)},
    {OP_SUB, {0, 1}, kMax},
    {OP_DIV, {7, 2}, 3},
    {OP_DIV, {7, 0}, 0},
    {OP_DIV, {kMax, uint256{1} << 128}, (uint256{1} << 128) - 1},
    {OP_SDIV, {neg(7), 2}, neg(3)},
    {OP_SDIV, {7, neg(2)}, neg(3)},
    {OP_SDIV, {kMin, kMax}, kMin},
    {OP_SDIV, {neg(7), 0}, 0},
    {OP_MOD, {7, 3}, 1},
    {OP_MOD, {7, 0}, 0},
    {OP_SMOD, {neg(7), 3}, neg(1)},
    {OP_SMOD, {7, neg(3)}, 1},
    {OP_SMOD, {neg(7), 0}, 0},
    {OP_ADDMOD, {kMax, 1, 7}, 2},
    {OP_ADDMOD, {kMax, kMax, kMax - 2}, 4},
    {OP_ADDMOD, {1, 2, 0}, 0},
    {OP_MULMOD, {kMax, kMax, 12}, 9},
    {OP_MULMOD, {kMax, kMax - 1, kMax - 2}, 2},
    {OP_MULMOD, {3, 4, 0}, 0},
    {OP_EXP, {2, 255}, kMin},
    {OP_EXP, {0, 0}, 1},
    {OP_EXP, {3, 200}, word("0xc21a937a76f3432ffd73d97e447606b683ecf6f6e4a7ae225bfaff1eaaf8b0a1")},
    {OP_EXP, {0xff, 0x1234}, word("0x56657819b3399d10f80ebb6c1619433a3bb09c5818e1536a4f9a4de6501bcc01")},
    {OP_EXP, {2, 256}, 0},
    {OP_SIGNEXTEND, {0, 0xff}, kMax},
    {OP_SIGNEXTEND, {0, 0x7f}, 0x7f},
    {OP_SIGNEXTEND, {1, 0x8000}, neg(0x8000)},
    {OP_SIGNEXTEND, {1, 0x12345678}, 0x5678},
    {OP_SIGNEXTEND, {31, kMin + 5}, kMin + 5},
    {OP_SIGNEXTEND, {kMax, 0xff}, 0xff},

    {OP_LT, {1, 2}, 1},
    {OP_LT, {2, 1}, 0},
    {OP_LT, {neg(1), 1}, 0},
    {OP_GT, {neg(1), 1}, 1},
    {OP_GT, {1, 1}, 0},
    {OP_SLT, {neg(1), 1}, 1},
    {OP_SLT, {1, neg(1)}, 0},
    {OP_SGT, {1, neg(1)}, 1},
    {OP_SGT, {kMin, kMax}, 0},
    {OP_EQ, {kMax, kMax}, 1},
    {OP_EQ, {kMax, kMax - 1}, 0},
    {OP_ISZERO, {0}, 1},
    {OP_ISZERO, {kMin}, 0},
    {OP_AND, {0xf0f0, 0xff00}, 0xf000},
    {OP_OR, {0xf0f0, 0xff00}, 0xfff0},
    {OP_XOR, {0xf0f0, 0xff00}, 0x0ff0},
    {OP_NOT, {0}, kMax},
    {OP_BYTE, {0, kMin}, 0x80},
    {OP_BYTE, {31, 0x1234}, 0x34},
    {OP_BYTE, {30, 0x1234}, 0x12},
    {OP_BYTE, {32, kMax}, 0},
    {OP_BYTE, {kMax, kMax}, 0},
    // EIP-145 test vectors: SHL/SHR/SAR take the shift on top and the value below.
    {OP_SHL, {1, 1}, 2},
    {OP_SHL, {255, 1}, kMin},
    {OP_SHL, {256, 1}, 0},
    {OP_SHL, {1, kMax}, kMax - 1},
    {OP_SHL, {uint256{1} << 64, 1}, 0},
    {OP_SHR, {1, kMin}, uint256{1} << 254},
    {OP_SHR, {255, kMin}, 1},
    {OP_SHR, {256, kMin}, 0},
    {OP_SAR, {1, kMin}, word("0xc000000000000000000000000000000000000000000000000000000000000000")},
    {OP_SAR, {0xff, kMin}, kMax},
    {OP_SAR, {0x100, kMin}, kMax},
    {OP_SAR, {kMax, kMin}, kMax},
    {OP_SAR, {0xfe, uint256{1} << 254}, 1},
    {OP_SAR, {0xff, kMax >> 1}, 0},
    {OP_SAR, {0, kMax}, kMax},
};

INSTANTIATE_TEST_SUITE_P(Cases, OpResultTest, ::testing::ValuesIn(kCases));

TEST_F(EvmTest, AddProgramUsesExactGas) {
    execute(push(1) + push(2) + OP_ADD + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 3);
    // 3 PUSH1 + ADD + PUSH1 + MSTORE + 3 (memory) + 2 PUSH1 + RETURN
    EXPECT_EQ(gas_used(), 3 + 3 + 3 + 3 + 3 + 3 + 3 + 3 + 0);
}

TEST_F(EvmTest, ExpChargesFiftyPerExponentByte) {
    const Bytecode code = push(uint256{1} << 255) + push(3) + OP_EXP;  // 32-byte exponent
    execute(code);
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(gas_used(), 3 + 3 + 10 + 50 * 32);
    execute(push(0) + push(3) + OP_EXP);
    EXPECT_EQ(gas_used(), 3 + 3 + 10);
}

TEST_F(EvmTest, ExpRunsOutOfGasOnByteCost) {
    execute(3 + 3 + 10 + 50 * 2 - 1, push(0x100) + push(3) + OP_EXP);
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
    EXPECT_EQ(result.gas_left, 0);
    execute(3 + 3 + 10 + 50 * 2, push(0x100) + push(3) + OP_EXP);
    EXPECT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(result.gas_left, 0);
}

TEST_F(EvmTest, PushZeroPushesZeroForTwoGas) {
    execute(push(5) + OP_PUSH0 + OP_ADD + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 5);
    execute(bc(OP_PUSH0));
    EXPECT_EQ(gas_used(), 2);
}

TEST_F(EvmTest, PushReadsImmediatesOfEverySize) {
    for (int n = 1; n <= 32; ++n) {
        bytes data;
        for (int i = 0; i < n; ++i) data.push_back(static_cast<uint8_t>(0xa0 + i));
        execute(push_bytes(data) + ret_top());
        ASSERT_EQ(result.status, StatusCode::success) << n;
        EXPECT_EQ(output_word(), load_be(data)) << n;
    }
}

TEST_F(EvmTest, PushPastCodeEndReadsZeros) {
    // PUSH32 with only two immediate bytes: the missing 30 low bytes are zero (Yellow Paper 9.4.1).
    execute(raw("7faabb"));
    ASSERT_EQ(result.status, StatusCode::success);
    execute(raw("7faabb") + OP_PUSH0 + OP_MSTORE);  // the MSTORE is PUSH data here, never runs
    EXPECT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(gas_used(), 3);
    execute(raw("60"));  // PUSH1 without its byte
    EXPECT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(gas_used(), 3);
}

TEST_F(EvmTest, DupAndSwapReachSixteenDeep) {
    Bytecode code;
    for (uint64_t i = 1; i <= 17; ++i) code += push(i);  // 17 on top, 1 at the bottom
    execute(code + OP_DUP16 + ret_top());                // DUP16 copies the 16th item: 2
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 2);
    execute(code + OP_SWAP16 + ret_top());  // SWAP16 exchanges the top with the 17th item: 1
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 1);
    execute(code + OP_SWAP16 + OP_POP + OP_SWAP15 + OP_POP + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 15);  // after SWAP16, POP: 16 on top; SWAP15 brings 17 up; POP: 15
}

TEST_F(EvmTest, PopDiscardsTop) {
    execute(push(1) + push(2) + OP_POP + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 1);
}

}  // namespace
}  // namespace swarm::vm::test
