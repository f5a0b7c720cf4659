// Environment and block instructions, data copies and EIP-2929 account access costs.
#include "tests/vm/evm/evm_fixture.hpp"

namespace swarm::vm::test {
namespace {

TEST_F(EvmTest, FrameValues) {
    msg.value = 12345;
    execute(bc(OP_ADDRESS) + ret_top());
    EXPECT_EQ(output_word(), to_word(kContract));
    execute(bc(OP_CALLER) + ret_top());
    EXPECT_EQ(output_word(), to_word(kSender));
    execute(bc(OP_CALLVALUE) + ret_top());
    EXPECT_EQ(output_word(), 12345);
    execute(bc(OP_ORIGIN) + ret_top());
    EXPECT_EQ(output_word(), to_word(kOrigin));
    execute(bc(OP_CALLVALUE));
    EXPECT_EQ(gas_used(), 2);
}

TEST_F(EvmTest, BlockAndTransactionValues) {
    host.tx.gas_price = 7;
    host.tx.coinbase = make_address(0xc014);
    host.tx.block_number = 1234;
    host.tx.timestamp = 1700000000;
    host.tx.gas_limit = 30'000'000;
    host.tx.prev_randao = word("0xabcdef");
    host.tx.chain_id = 1337;
    host.tx.base_fee = 9;
    host.tx.blob_base_fee = 11;
    const std::pair<Opcode, uint256> cases[] = {
        {OP_GASPRICE, 7},          {OP_COINBASE, to_word(make_address(0xc014))},
        {OP_NUMBER, 1234},         {OP_TIMESTAMP, 1700000000},
        {OP_GASLIMIT, 30'000'000}, {OP_PREVRANDAO, word("0xabcdef")},
        {OP_CHAINID, 1337},        {OP_BASEFEE, 9},
        {OP_BLOBBASEFEE, 11},
    };
    for (const auto& [opcode, expected] : cases) {
        execute(bc(opcode) + ret_top());
        ASSERT_EQ(result.status, StatusCode::success) << kInstructionTraits[opcode].name;
        EXPECT_EQ(output_word(), expected) << kInstructionTraits[opcode].name;
        execute(bc(opcode));
        EXPECT_EQ(gas_used(), 2) << kInstructionTraits[opcode].name;
    }
}

TEST_F(EvmTest, CalldataloadPadsWithZeros) {
    bytes input;
    for (int i = 0; i < 40; ++i) input.push_back(static_cast<uint8_t>(i + 1));
    execute(calldataload(0) + ret_top(), input);
    EXPECT_EQ(output_word(), load_be(bytes_view{input}.substr(0, 32)));
    execute(calldataload(20) + ret_top(), input);
    uint8_t expected[32]{};
    std::copy(input.begin() + 20, input.end(), expected);
    EXPECT_EQ(output_word(), load_be32(expected));
    execute(calldataload(40) + ret_top(), input);
    EXPECT_EQ(output_word(), 0);
    execute(calldataload(uint256{1} << 64) + ret_top(), input);
    EXPECT_EQ(output_word(), 0);
    execute(bc(OP_CALLDATASIZE) + ret_top(), input);
    EXPECT_EQ(output_word(), 40);
}

TEST_F(EvmTest, CalldatacopyPadsAndChargesPerWord) {
    const bytes input = {0xaa, 0xbb, 0xcc};
    // Copy 33 bytes from offset 1 to memory 0: "bb cc" then zeros.
    execute(op(OP_CALLDATACOPY, {0, 1, 33}) + ret(0, 33), input);
    ASSERT_EQ(result.status, StatusCode::success);
    bytes expected(33, 0);
    expected[0] = 0xbb;
    expected[1] = 0xcc;
    EXPECT_EQ(result.output, expected);
    execute(op(OP_CALLDATACOPY, {0, 1, 33}), input);
    EXPECT_EQ(gas_used(), 9 + 3 + 3 * 2 + 6);
    execute(op(OP_CALLDATACOPY, {0, uint256::max(), 32}) + ret(0, 32), input);  // source past the end: zeros
    EXPECT_EQ(result.output, bytes(32, 0));
}

TEST_F(EvmTest, CodesizeAndCodecopy) {
    const Bytecode code = op(OP_CODECOPY, {0, 0, 64}) + ret(0, 64);
    execute(code);
    ASSERT_EQ(result.status, StatusCode::success);
    bytes expected = code.code;
    expected.resize(64, 0);
    EXPECT_EQ(result.output, expected);
    execute(bc(OP_CODESIZE) + ret_top());
    EXPECT_EQ(output_word(), 1 + 3 + 5);
}

TEST_F(EvmTest, GasAndPc) {
    execute(1000, bc(OP_GAS) + ret_top());
    EXPECT_EQ(output_word(), 998);
    execute(push(1) + OP_POP + OP_PC + ret_top());
    EXPECT_EQ(output_word(), 3);
}

TEST_F(EvmTest, BalanceColdThenWarm) {
    const Address other = make_address(0xba1);
    host.accounts[other].balance = 777;
    execute(op(OP_BALANCE, {other}) + ret_top());
    EXPECT_EQ(output_word(), 777);
    host.warm_accounts.clear();
    execute(op(OP_BALANCE, {other}) + op(OP_BALANCE, {other}));
    EXPECT_EQ(gas_used(), 3 + 2600 + 3 + 100);
}

TEST_F(EvmTest, SelfbalanceCostsFive) {
    host.accounts[kContract].balance = 99;
    execute(bc(OP_SELFBALANCE) + ret_top());
    EXPECT_EQ(output_word(), 99);
    execute(bc(OP_SELFBALANCE));
    EXPECT_EQ(gas_used(), 5);
}

TEST_F(EvmTest, ExtcodeInstructions) {
    const Address other = make_address(0xe1);
    host.accounts[other].code = bytes{0x60, 0x01, 0x60, 0x02, 0x01};
    execute(op(OP_EXTCODESIZE, {other}) + ret_top());
    EXPECT_EQ(output_word(), 5);
    execute(op(OP_EXTCODEHASH, {other}) + ret_top());
    EXPECT_EQ(output_word(), to_word(swarm::keccak256(host.accounts[other].code)));
    execute(op(OP_EXTCODEHASH, {make_address(0xdead)}) + ret_top());  // EIP-1052: no account -> 0
    EXPECT_EQ(output_word(), 0);
    execute(op(OP_EXTCODECOPY, {other, 0, 1, 6}) + ret(0, 6));
    EXPECT_EQ(result.output, (bytes{0x01, 0x60, 0x02, 0x01, 0x00, 0x00}));
    execute(op(OP_EXTCODECOPY, {other, 0, uint256::max(), 2}) + ret(0, 2));
    EXPECT_EQ(result.output, (bytes{0, 0}));

    host.warm_accounts.clear();
    execute(op(OP_EXTCODESIZE, {other}) + OP_POP + op(OP_EXTCODEHASH, {other}));
    EXPECT_EQ(gas_used(), 3 + 2600 + 2 + 3 + 100);
    host.warm_accounts.clear();
    execute(op(OP_EXTCODECOPY, {other, 0, 0, 33}));  // cold, 2 words copied, 2 words of memory
    EXPECT_EQ(gas_used(), 12 + 2600 + 6 + 6);
}

TEST_F(EvmTest, OwnAddressIsNotPrewarmedByTheInterpreter) {
    // Warming tx.origin, the recipient and precompiles is the host's job (EIP-2929).
    execute(op(OP_BALANCE, {kContract}));
    EXPECT_EQ(gas_used(), 3 + 2600);
    host.warm_accounts.insert(kContract);
    execute(op(OP_BALANCE, {kContract}));
    EXPECT_EQ(gas_used(), 3 + 100);
}

TEST_F(EvmTest, BlockhashCoversTheLast256Blocks) {
    host.tx.block_number = 1000;
    for (int64_t n = 700; n <= 1000; ++n) host.block_hashes[n] = to_hash(uint256{static_cast<uint64_t>(n) + 1});
    const std::pair<uint256, uint256> cases[] = {
        {999, 1000}, {744, 745}, {743, 0}, {1000, 0}, {1001, 0}, {uint256{1} << 64, 0},
    };
    for (const auto& [number, expected] : cases) {
        execute(op(OP_BLOCKHASH, {number}) + ret_top());
        EXPECT_EQ(output_word(), expected) << to_string(number);
    }
    execute(op(OP_BLOCKHASH, {999}));
    EXPECT_EQ(gas_used(), 3 + 20);
}

TEST_F(EvmTest, BlobhashIndexesTheTransactionsHashes) {
    host.tx.blob_hashes = {to_hash(0x0111), to_hash(0x0222)};
    execute(op(OP_BLOBHASH, {1}) + ret_top());
    EXPECT_EQ(output_word(), 0x0222);
    execute(op(OP_BLOBHASH, {2}) + ret_top());
    EXPECT_EQ(output_word(), 0);
    execute(op(OP_BLOBHASH, {uint256{1} << 64}) + ret_top());
    EXPECT_EQ(output_word(), 0);
    execute(op(OP_BLOBHASH, {0}));
    EXPECT_EQ(gas_used(), 3 + 3);
}

TEST_F(EvmTest, LogsCarryDataTopicsAndCost) {
    execute(mstore(0, 0xabcd) + op(OP_LOG2, {30, 2, 0x71, 0x72}));
    ASSERT_EQ(result.status, StatusCode::success);
    ASSERT_EQ(host.logs.size(), 1u);
    EXPECT_EQ(host.logs[0].address, kContract);
    EXPECT_EQ(host.logs[0].data, (bytes{0xab, 0xcd}));
    ASSERT_EQ(host.logs[0].topics.size(), 2u);
    EXPECT_EQ(to_word(host.logs[0].topics[0]), 0x71);
    EXPECT_EQ(to_word(host.logs[0].topics[1]), 0x72);
    EXPECT_EQ(gas_used(), 12 + 12 + 375 * 3 + 8 * 2);

    for (int n = 0; n <= 4; ++n) {
        host.logs.clear();
        Bytecode code;
        for (int i = 0; i < n; ++i) code += push(static_cast<uint64_t>(i));
        code += push(64) + push(0) + static_cast<Opcode>(OP_LOG0 + n);
        execute(code);
        ASSERT_EQ(result.status, StatusCode::success);
        ASSERT_EQ(host.logs.size(), 1u);
        EXPECT_EQ(host.logs[0].topics.size(), static_cast<size_t>(n));
        EXPECT_EQ(host.logs[0].data, bytes(64, 0));
        EXPECT_EQ(gas_used(), 3 * (n + 2) + 375 * (n + 1) + 8 * 64 + memory_cost(2));
    }
}

}  // namespace
}  // namespace swarm::vm::test
