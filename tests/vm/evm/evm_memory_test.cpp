// Memory instructions and the memory expansion cost (Yellow Paper eq. 326), KECCAK256, MCOPY (EIP-5656).
#include "tests/vm/evm/evm_fixture.hpp"

namespace swarm::vm::test {
namespace {

TEST_F(EvmTest, MstoreMloadRoundTrip) {
    const uint256 v = word("0x0102030405060708091011121314151617181920212223242526272829303132");
    execute(mstore(64, v) + mload(64) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), v);
}

TEST_F(EvmTest, MemoryCostFormula) {
    EXPECT_EQ(memory_cost(0), 0);
    EXPECT_EQ(memory_cost(1), 3);
    EXPECT_EQ(memory_cost(32), 3 * 32 + 2);
    EXPECT_EQ(memory_cost(2049), 3 * 2049 + 2049 * 2049 / 512);
}

TEST_F(EvmTest, MstoreChargesExpansionOnce) {
    execute(mstore(0, 1));
    EXPECT_EQ(gas_used(), 3 + 3 + 3 + 3);
    execute(mstore(992, 1));  // 32 words: 96 + 1024/512
    EXPECT_EQ(gas_used(), 3 + 3 + 3 + 98);
    execute(mstore(0x10000, 1));  // 2049 words
    EXPECT_EQ(gas_used(), 3 + 3 + 3 + 3 * 2049 + 2049 * 2049 / 512);
    execute(mstore(992, 1) + mstore(992, 2) + mstore(0, 3));  // later stores inside memory are free
    EXPECT_EQ(gas_used(), 3 * (3 + 3 + 3) + 98);
}

TEST_F(EvmTest, ExpansionIsChargedOnTheDifference) {
    // Growing 1 -> 32 words costs C(32) - C(1).
    execute(mstore(0, 1) + mstore(992, 1));
    EXPECT_EQ(gas_used(), 2 * 9 + 98);
}

TEST_F(EvmTest, MloadExpandsByWholeWords) {
    execute(mload(33) + OP_POP + bc(OP_MSIZE) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 96);
}

TEST_F(EvmTest, Mstore8WritesLowByte) {
    execute(mstore8(31, 0x1234) + mload(0) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 0x34);
    execute(mstore8(31, 1));
    EXPECT_EQ(gas_used(), 3 + 3 + 3 + 3);
}

TEST_F(EvmTest, UnaffordableOrHugeOffsetsRunOutOfGas) {
    execute(mstore(uint256{1} << 32, 1));
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
    EXPECT_EQ(result.gas_left, 0);
    execute(mload(uint256{1} << 64));
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
    execute(mstore8(uint256::max(), 1));
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
    execute(keccak256(0, uint256{1} << 32));
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
    execute(mstore(1'000'000, 1));  // 31251 words cost ~2.0M gas, more than the 1M given
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
}

TEST_F(EvmTest, ZeroSizeRegionsIgnoreTheirOffset) {
    execute(ret(uint256::max(), 0));
    EXPECT_EQ(result.status, StatusCode::success);
    EXPECT_TRUE(result.output.empty());
    execute(keccak256(uint256::max(), 0) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), word("0xc5d2460186f7233c927e7db2dcc703c0e500b653ca82273b7bfad8045d85a470"));
    execute(op(OP_MCOPY, {uint256::max(), uint256::max(), 0}) + bc(OP_MSIZE) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 0);  // MSIZE runs before ret_top's store: nothing touched memory
}

TEST_F(EvmTest, Keccak256HashesMemoryAndChargesPerWord) {
    execute(keccak256(0, 32));
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(gas_used(), 3 + 3 + 30 + 6 + 3);
    execute(keccak256(0, 32) + ret_top());
    EXPECT_EQ(output_word(), word("0x290decd9548b62a8d60345a988386fc84ba6bc95484008f6362f93160ef3e563"));
    execute(keccak256(0, 33));
    EXPECT_EQ(gas_used(), 3 + 3 + 30 + 12 + 6);
}

TEST_F(EvmTest, McopyCopiesOverlappingRegions) {
    const uint256 v = word("0x0102030405060708091011121314151617181920212223242526272829303132");
    // dst=1, src=0, size=32: forward overlap; memory grows to cover dst + size = 33 -> 2 words.
    execute(mstore(0, v) + op(OP_MCOPY, {1, 0, 32}) + mload(1) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), v);
    // dst=0, src=1: backward overlap.
    execute(mstore(1, v) + op(OP_MCOPY, {0, 1, 32}) + mload(0) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), v);
}

TEST_F(EvmTest, McopyGasCoversCopyAndExpansionOfSourceOrDestination) {
    // MSTORE 12 with its word of memory; MCOPY: 3 pushes, base 3, copy 1 word, grow 1 -> 2 words.
    execute(mstore(0, 1) + op(OP_MCOPY, {32, 0, 32}));
    EXPECT_EQ(gas_used(), 12 + 9 + 3 + 3 + 3);
    execute(mstore(0, 1) + op(OP_MCOPY, {0, 32, 32}));  // the source also expands memory
    EXPECT_EQ(gas_used(), 12 + 9 + 3 + 3 + 3);
    execute(op(OP_MCOPY, {0, 0, 0}));
    EXPECT_EQ(gas_used(), 9 + 3);
}

}  // namespace
}  // namespace swarm::vm::test
