// Code analysis (JUMPDEST bitmap, padding), the traits table and status names.
#include "tests/vm/evm/evm_fixture.hpp"

namespace swarm::vm::test {
namespace {

TEST(AnalysisTest, JumpdestsOutsidePushData) {
    // 0: JUMPDEST, 1: PUSH2 5b 5b, 4: JUMPDEST, 5: PUSH32 (truncated, runs past the end) 5b
    const AnalyzedCode a = analyze(raw("5b615b5b5b7f5b"));
    EXPECT_EQ(a.size(), 7u);
    EXPECT_TRUE(a.is_jumpdest(0));
    EXPECT_FALSE(a.is_jumpdest(1));
    EXPECT_FALSE(a.is_jumpdest(2));
    EXPECT_FALSE(a.is_jumpdest(3));
    EXPECT_TRUE(a.is_jumpdest(4));
    EXPECT_FALSE(a.is_jumpdest(6));
    EXPECT_FALSE(a.is_jumpdest(7));
    EXPECT_FALSE(a.is_jumpdest(~uint64_t{0}));
}

TEST(AnalysisTest, PaddingIsZeroAndCodeIsKept) {
    const Bytecode code = push(0x1234) + OP_ADD;
    const AnalyzedCode a = analyze(code);
    EXPECT_EQ(a.code(), bytes_view{code.code});
    for (size_t i = 0; i < AnalyzedCode::kPadding; ++i) EXPECT_EQ(a.padded_code()[code.size() + i], 0);
    const AnalyzedCode empty = analyze({});
    EXPECT_EQ(empty.size(), 0u);
    EXPECT_EQ(empty.padded_code()[0], OP_STOP);
    EXPECT_FALSE(empty.is_jumpdest(0));
}

TEST(AnalysisTest, JumpdestBitmapAcrossWordBoundaries) {
    Bytecode code;
    for (int i = 0; i < 200; ++i) code += (i % 3 == 0) ? bc(OP_JUMPDEST) : bc(OP_PUSH0);
    const AnalyzedCode a = analyze(code);
    for (uint64_t i = 0; i < 200; ++i) EXPECT_EQ(a.is_jumpdest(i), i % 3 == 0) << i;
}

TEST_F(EvmTest, AnalyzedCodeCanBeReused) {
    const AnalyzedCode a = analyze(sstore(1, add(sload(1), 1)) + sload(1) + ret_top());
    for (uint64_t i = 1; i <= 3; ++i) {
        msg.gas = 100000;
        result = vm::execute(host, msg, a);
        ASSERT_EQ(result.status, StatusCode::success);
        EXPECT_EQ(output_word(), i);
    }
}

TEST(InstructionTraitsTest, TableMatchesTheSpec) {
    EXPECT_STREQ(kInstructionTraits[OP_PUSH0].name, "PUSH0");
    EXPECT_EQ(kInstructionTraits[OP_PUSH32].immediate_size, 32);
    EXPECT_EQ(kInstructionTraits[OP_DUP16].stack_req, 16);
    EXPECT_EQ(kInstructionTraits[OP_SWAP16].stack_req, 17);
    EXPECT_EQ(kInstructionTraits[OP_LOG4].base_gas, 1875);
    EXPECT_EQ(kInstructionTraits[OP_CALL].stack_req, 7);
    EXPECT_EQ(kInstructionTraits[OP_CALL].stack_change, -6);
    EXPECT_EQ(kInstructionTraits[OP_SELFBALANCE].base_gas, 5);
    EXPECT_EQ(kInstructionTraits[OP_SSTORE].base_gas, 0);
    EXPECT_TRUE(is_defined(OP_INVALID));
    EXPECT_FALSE(is_defined(0x0c));
    EXPECT_FALSE(is_defined(0xef));
    for (int op = 0; op < 256; ++op) EXPECT_LE(kInstructionTraits[op].stack_change, 1) << op;
}

TEST(StatusTest, EveryStatusHasAName) {
    for (int s = 0; s <= static_cast<int>(StatusCode::internal_error); ++s) {
        const std::string name = to_string(static_cast<StatusCode>(s));
        EXPECT_FALSE(name.empty());
        EXPECT_NE(name, "unknown status") << s;
    }
    EXPECT_STREQ(to_string(StatusCode::out_of_gas), "out of gas");
}

}  // namespace
}  // namespace swarm::vm::test
