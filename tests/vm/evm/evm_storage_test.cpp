// SLOAD/SSTORE gas and refunds (EIP-2200, EIP-2929, EIP-3529), transient storage (EIP-1153) and
// static-mode violations.
#include "tests/vm/evm/evm_fixture.hpp"

namespace swarm::vm::test {
namespace {

TEST_F(EvmTest, SloadColdThenWarm) {
    host.accounts[kContract].storage[7] = {0x77, 0x77};
    execute(sload(7) + ret_top());
    EXPECT_EQ(output_word(), 0x77);
    host.clear_warm_slots();
    execute(sload(7) + OP_POP + sload(7));
    EXPECT_EQ(gas_used(), 3 + 2100 + 2 + 3 + 100);
}

TEST_F(EvmTest, SstoreWritesThroughTheHost) {
    execute(sstore(0xee, 0xff) + sload(0xee) + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 0xff);
    EXPECT_EQ(host.accounts[kContract].storage[0xee].current, 0xff);
}

struct SstoreCase {
    const char* name;
    uint64_t original;
    uint64_t current;
    uint64_t value;
    StorageStatus status;
    int64_t warm_gas;
    int64_t refund;
};

class SstoreTest : public EvmTest, public ::testing::WithParamInterface<SstoreCase> {};

TEST_P(SstoreTest, CostAndRefundFollowTheStatus) {
    const SstoreCase& c = GetParam();
    for (const bool cold : {false, true}) {
        host.accounts[kContract].storage[1] = {c.current, c.original};
        host.clear_warm_slots();
        if (!cold) host.warm_slot(kContract, 1);
        EXPECT_EQ(TestHost{host}.set_storage(kContract, 1, c.value), c.status) << c.name;
        execute(sstore(1, c.value));
        ASSERT_EQ(result.status, StatusCode::success) << c.name;
        EXPECT_EQ(gas_used(), 6 + c.warm_gas + (cold ? 2100 : 0)) << c.name << (cold ? " cold" : " warm");
        EXPECT_EQ(result.gas_refund, c.refund) << c.name;
        EXPECT_EQ(host.accounts[kContract].storage[1].current, c.value) << c.name;
    }
}

INSTANTIATE_TEST_SUITE_P(
    StatusTable, SstoreTest,
    ::testing::Values(SstoreCase{"noop", 1, 1, 1, StorageStatus::assigned, 100, 0},
                      SstoreCase{"noop zero", 0, 0, 0, StorageStatus::assigned, 100, 0},
                      SstoreCase{"dirty", 1, 2, 3, StorageStatus::assigned, 100, 0},
                      SstoreCase{"dirty from zero", 0, 1, 2, StorageStatus::assigned, 100, 0},
                      SstoreCase{"added", 0, 0, 1, StorageStatus::added, 20000, 0},
                      SstoreCase{"deleted", 1, 1, 0, StorageStatus::deleted, 2900, 4800},
                      SstoreCase{"modified", 1, 1, 2, StorageStatus::modified, 2900, 0},
                      SstoreCase{"deleted added", 1, 0, 2, StorageStatus::deleted_added, 100, -4800},
                      SstoreCase{"modified deleted", 1, 2, 0, StorageStatus::modified_deleted, 100, 4800},
                      SstoreCase{"deleted restored", 1, 0, 1, StorageStatus::deleted_restored, 100, -4800 + 2800},
                      SstoreCase{"added deleted", 0, 1, 0, StorageStatus::added_deleted, 100, 19900},
                      SstoreCase{"modified restored", 1, 2, 1, StorageStatus::modified_restored, 100, 2800}));

TEST_F(EvmTest, SstoreRefundsAccumulateOverOneFrame) {
    // 0 -> 1 -> 0 in one frame: 20000 then 100 with a 19900 refund (EIP-2200 "added deleted").
    host.warm_slot(kContract, 3);
    execute(sstore(3, 1) + sstore(3, 0));
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(gas_used(), 6 + 20000 + 6 + 100);
    EXPECT_EQ(result.gas_refund, 19900);
}

TEST_F(EvmTest, SstoreSentryNeedsMoreThan2300) {
    host.warm_slot(kContract, 1);
    execute(6 + 2300, sstore(1, 0));
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
    EXPECT_EQ(result.gas_left, 0);
    execute(6 + 2301, sstore(1, 0));
    EXPECT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(result.gas_left, 2201);
}

TEST_F(EvmTest, SstoreOutOfGasOnDynamicCost) {
    execute(6 + 20000 + 2100 - 1, sstore(1, 1));
    EXPECT_EQ(result.status, StatusCode::out_of_gas);
    host.clear_warm_slots();
    host.accounts[kContract].storage.clear();
    execute(6 + 20000 + 2100, sstore(1, 1));
    EXPECT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(result.gas_left, 0);
}

TEST_F(EvmTest, TransientStorageIsSeparateFromStorage) {
    execute(tstore(1, 0x42) + tload(1) + sload(1) + OP_ADD + ret_top());
    ASSERT_EQ(result.status, StatusCode::success);
    EXPECT_EQ(output_word(), 0x42);
    EXPECT_EQ(host.get_storage(kContract, 1), 0);
    execute(tstore(1, 0x42) + tload(1));
    EXPECT_EQ(gas_used(), 6 + 100 + 3 + 100);
}

TEST_F(EvmTest, StaticModeForbidsStateChanges) {
    msg.is_static = true;
    host.accounts[kContract].balance = 100;
    const std::pair<Bytecode, const char*> violations[] = {
        {sstore(1, 1), "SSTORE"},
        {tstore(1, 1), "TSTORE"},
        {op(OP_LOG0, {0, 0}), "LOG0"},
        {op(OP_LOG4, {0, 0, 1, 2, 3, 4}), "LOG4"},
        {create(0, 0, 0), "CREATE"},
        {create2(0, 0, 0, 0), "CREATE2"},
        {selfdestruct(kSender), "SELFDESTRUCT"},
        {call(OP_CALL).address(kSender).value(1), "CALL with value"},
    };
    for (const auto& [code, what] : violations) {
        execute(code);
        EXPECT_EQ(result.status, StatusCode::static_mode_violation) << what;
        EXPECT_EQ(result.gas_left, 0) << what;
    }
    EXPECT_TRUE(host.calls.empty());
    EXPECT_TRUE(host.logs.empty());

    const std::pair<Bytecode, const char*> allowed[] = {
        {sload(1) + tload(1), "SLOAD, TLOAD"},
        {call(OP_CALL).address(kSender), "CALL without value"},
        {call(OP_CALLCODE).address(kSender).value(1), "CALLCODE with value"},
        {call(OP_STATICCALL).address(kSender), "STATICCALL"},
        {call(OP_DELEGATECALL).address(kSender), "DELEGATECALL"},
    };
    for (const auto& [code, what] : allowed) {
        execute(code);
        EXPECT_EQ(result.status, StatusCode::success) << what;
    }
    // Nested frames inherit static mode.
    ASSERT_FALSE(host.calls.empty());
    for (const auto& c : host.calls) EXPECT_TRUE(c.msg.is_static);
}

}  // namespace
}  // namespace swarm::vm::test
