#include "chain/execution/transition.hpp"

#include <gtest/gtest.h>

#include <set>

#include "chain/state/state_root.hpp"
#include "vm/crypto/hashes.hpp"
#include "vm/precompiles/bls12_381.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;
using E = TxValidationError;

Address addr(uint8_t first, uint8_t last) {
    Address a;
    a.bytes[0] = first;
    a.bytes[19] = last;
    return a;
}

const Address kSender = addr(0x5e, 0x01);
const Address kCoinbase = addr(0xcb, 0x01);
const Address kTarget = addr(0x70, 0x01);
const Address kBeneficiary = addr(0xbe, 0x01);

bytes code(const char* hex) {
    return *from_hex(hex);
}

class TransitionTest : public ::testing::Test {
  protected:
    TransitionTest() {
        env.number = 1;
        env.timestamp = 1000;
        env.gas_limit = 30'000'000;
        env.coinbase = kCoinbase;
        env.base_fee = 7;
        state.put_account(kSender, 0, uint256{10'000'000'000ULL}, {}, {});
    }

    Transaction call_tx(const Address& to, uint64_t gas = 100000) const {
        Transaction tx;
        tx.type = TxType::kDynamicFee;
        tx.chain_id = 1;
        tx.gas_limit = gas;
        tx.to = to;
        tx.max_fee_per_gas = 10;
        tx.max_priority_fee_per_gas = 2;
        return tx;
    }

    uint256 balance(const Address& a) const {
        const Account* acc = state.find(a);
        return acc == nullptr ? uint256{} : acc->balance;
    }

    void expect_rejected(const Transaction& tx, E error) {
        const Hash before = state_root(state);
        const auto r = transition(state, env, tx, kSender);
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(r.error(), error) << to_string(r.error());
        EXPECT_EQ(state_root(state), before) << "a rejected transaction leaves the state untouched";
    }

    BlockEnv env;
    State state;
};

TEST_F(TransitionTest, ValueTransferPaysGasAndPriorityFee) {
    Transaction tx = call_tx(kTarget);
    tx.value = 1234;
    const auto r = transition(state, env, tx, kSender);
    ASSERT_TRUE(r.has_value());
    EXPECT_TRUE(r->receipt.success);
    EXPECT_EQ(r->gas_used, 21000u);
    // Effective price = base fee 7 + min(tip 2, max fee 10 - 7) = 9; the coinbase gets only the tip.
    EXPECT_EQ(balance(kSender), uint256{10'000'000'000ULL - 1234 - 21000 * 9});
    EXPECT_EQ(balance(kTarget), uint256{1234});
    EXPECT_EQ(balance(kCoinbase), uint256{21000 * 2});
    EXPECT_EQ(state.find(kSender)->nonce, 1u);
}

TEST_F(TransitionTest, TipIsCappedByMaxFee) {
    Transaction tx = call_tx(kTarget);
    tx.max_fee_per_gas = 8;
    tx.max_priority_fee_per_gas = 5;
    ASSERT_TRUE(transition(state, env, tx, kSender).has_value());
    EXPECT_EQ(balance(kCoinbase), uint256{21000 * 1});  // min(5, 8 - 7)
}

TEST_F(TransitionTest, LegacyGasPricePaysBaseFeeAndTheRest) {
    Transaction tx = call_tx(kTarget);
    tx.type = TxType::kLegacy;
    tx.chain_id.reset();
    tx.max_fee_per_gas = tx.max_priority_fee_per_gas = 10;
    ASSERT_TRUE(transition(state, env, tx, kSender).has_value());
    EXPECT_EQ(balance(kCoinbase), uint256{21000 * 3});
    EXPECT_EQ(balance(kSender), uint256{10'000'000'000ULL - 21000 * 10});
}

TEST_F(TransitionTest, ZeroPriorityFeeLeavesAnEmptyCoinbaseAbsent) {
    Transaction tx = call_tx(kTarget);
    tx.max_priority_fee_per_gas = 0;
    ASSERT_TRUE(transition(state, env, tx, kSender).has_value());
    EXPECT_EQ(state.find(kCoinbase), nullptr) << "EIP-161: a touched empty account is deleted";
    EXPECT_EQ(state.find(kTarget), nullptr) << "a zero-value call to nothing creates nothing";
}

TEST_F(TransitionTest, ValidationErrors) {
    Transaction tx = call_tx(kTarget);
    Transaction t = tx;
    t.nonce = 1;
    expect_rejected(t, E::kNonceTooHigh);
    t = tx;
    t.max_fee_per_gas = 6;
    t.max_priority_fee_per_gas = 1;
    expect_rejected(t, E::kMaxFeeBelowBaseFee);
    t = tx;
    t.max_priority_fee_per_gas = 11;
    expect_rejected(t, E::kPriorityFeeAboveMaxFee);
    t = tx;
    t.value = uint256{10'000'000'000ULL};
    expect_rejected(t, E::kInsufficientFunds);
    t = tx;
    t.max_fee_per_gas = t.max_priority_fee_per_gas = uint256::max();
    expect_rejected(t, E::kInsufficientFunds);  // gas_limit * fee overflows 256 bits
    t = tx;
    t.gas_limit = 20999;
    expect_rejected(t, E::kIntrinsicGasTooLow);
    t = tx;
    t.gas_limit = 30'000'001;
    expect_rejected(t, E::kGasLimitAboveBlock);
    t = tx;
    t.chain_id = 5;
    expect_rejected(t, E::kWrongChainId);
    t = tx;
    t.to.reset();
    t.data = bytes(49153, 0);
    t.gas_limit = 10'000'000;
    expect_rejected(t, E::kInitcodeTooLarge);
}

TEST_F(TransitionTest, NonceTooLowAndNonceMax) {
    state.put_account(kSender, 3, uint256{10'000'000'000ULL}, {}, {});
    expect_rejected(call_tx(kTarget), E::kNonceTooLow);
    state.put_account(kSender, UINT64_MAX, uint256{10'000'000'000ULL}, {}, {});
    Transaction tx = call_tx(kTarget);
    tx.nonce = UINT64_MAX;
    expect_rejected(tx, E::kNonceMax);
}

TEST_F(TransitionTest, SenderWithCodeIsRejected) {
    state.put_account(kSender, 0, uint256{10'000'000'000ULL}, code("00"), {});
    expect_rejected(call_tx(kTarget), E::kSenderNotEoa);  // EIP-3607
}

TEST_F(TransitionTest, BlobRules) {
    Transaction tx = call_tx(kTarget);
    tx.type = TxType::kBlob;
    tx.max_fee_per_blob_gas = 1;
    Hash h;
    h.bytes[0] = 0x01;
    Transaction t = tx;
    expect_rejected(t, E::kBlobNone);
    t.blob_versioned_hashes = {h};
    t.to.reset();
    expect_rejected(t, E::kBlobCreation);
    t = tx;
    t.blob_versioned_hashes = std::vector<Hash>(7, h);
    expect_rejected(t, E::kBlobTooMany);
    t = tx;
    Hash bad = h;
    bad.bytes[0] = 0x02;
    t.blob_versioned_hashes = {bad};
    expect_rejected(t, E::kBlobBadVersionedHash);
    t = tx;
    t.blob_versioned_hashes = {h};
    t.max_fee_per_blob_gas = 0;
    expect_rejected(t, E::kMaxFeePerBlobGasTooLow);

    // A valid one burns blob gas * blob base fee (1 at zero excess) on top of the execution gas.
    t.max_fee_per_blob_gas = 1;
    const auto r = transition(state, env, t, kSender);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->blob_gas_used, kGasPerBlob);
    EXPECT_EQ(balance(kSender), uint256{10'000'000'000ULL - 21000 * 9 - kGasPerBlob});
}

TEST_F(TransitionTest, BlobBaseFee) {
    EXPECT_EQ(blob_base_fee(0), uint256{1});
    // fake_exponential(1, f, f) = floor(~e).
    EXPECT_EQ(blob_base_fee(kBlobBaseFeeUpdateFraction), uint256{2});
    EXPECT_GT(blob_base_fee(50 * kBlobBaseFeeUpdateFraction), blob_base_fee(49 * kBlobBaseFeeUpdateFraction));
}

TEST_F(TransitionTest, CreationDeploysCode) {
    // Initcode: PUSH6 <runtime> PUSH1 0 MSTORE PUSH1 6 PUSH1 26 RETURN; runtime = sstore(0, 0); stop.
    Transaction tx = call_tx(kTarget, 200000);
    tx.to.reset();
    tx.data = code(
        "65600060005500600052600660"
        "1af3");
    const auto r = transition(state, env, tx, kSender);
    ASSERT_TRUE(r.has_value());
    ASSERT_TRUE(r->receipt.success);
    const Address expected = create_address(kSender, 0);
    ASSERT_EQ(r->contract_address, expected);
    const Account* c = state.find(expected);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(*c->code, code("600060005500"));
    EXPECT_EQ(c->nonce, 1u) << "EIP-161: contracts start at nonce 1";
    EXPECT_EQ(state.find(kSender)->nonce, 1u);
}

TEST_F(TransitionTest, CreationOfEfPrefixedCodeFails) {
    // PUSH1 0xef PUSH1 0 MSTORE8 PUSH1 1 PUSH1 0 RETURN: deploys 0xef, which EIP-3541 forbids.
    Transaction tx = call_tx(kTarget, 200000);
    tx.to.reset();
    tx.data = code("60ef60005360016000f3");
    const auto r = transition(state, env, tx, kSender);
    ASSERT_TRUE(r.has_value());
    EXPECT_FALSE(r->receipt.success);
    EXPECT_EQ(r->gas_used, 200000u) << "a failed creation consumes all gas";
    EXPECT_EQ(state.find(create_address(kSender, 0)), nullptr);
    EXPECT_EQ(state.find(kSender)->nonce, 1u) << "the nonce is still spent";
}

TEST_F(TransitionTest, RefundIsCappedAtAFifth) {
    // The contract clears slot 0 (original 1): EIP-3529 refund 4,800, capped at gas_used / 5.
    state.put_account(kTarget, 1, 0, code("600060005500"), {{uint256{0}, uint256{1}}});
    const auto r = transition(state, env, call_tx(kTarget), kSender);
    ASSERT_TRUE(r.has_value());
    ASSERT_TRUE(r->receipt.success);
    // 21,000 + 2 PUSH1 (6) + cold SSTORE reset (2,100 + 2,900) = 26,006; refund min(4,800, 26,006 / 5 = 5,201).
    EXPECT_EQ(r->gas_used, 26006u - 4800u);
    EXPECT_EQ(state.get_storage(kTarget, 0), uint256{0});
}

TEST_F(TransitionTest, RevertRollsBackValueAndLogs) {
    // LOG0(0, 0) then REVERT(0, 0).
    state.put_account(kTarget, 1, 0, code("60006000a060006000fd"), {});
    Transaction tx = call_tx(kTarget);
    tx.value = 500;
    const auto r = transition(state, env, tx, kSender);
    ASSERT_TRUE(r.has_value());
    EXPECT_FALSE(r->receipt.success);
    EXPECT_TRUE(r->receipt.logs.empty());
    EXPECT_EQ(balance(kTarget), uint256{0});
    EXPECT_LT(r->gas_used, 100000u) << "REVERT returns the remaining gas";
    EXPECT_EQ(balance(kSender), uint256{10'000'000'000ULL - r->gas_used * 9});
}

TEST_F(TransitionTest, LogsReachTheReceipt) {
    state.put_account(kTarget, 1, 0, code("60006000a000"), {});  // LOG0(0, 0); STOP
    const auto r = transition(state, env, call_tx(kTarget), kSender);
    ASSERT_TRUE(r.has_value());
    ASSERT_EQ(r->receipt.logs.size(), 1u);
    EXPECT_EQ(r->receipt.logs[0].address, kTarget);
    EXPECT_TRUE(r->receipt.bloom.may_contain(kTarget.view()));
}

TEST_F(TransitionTest, CoinbaseIsWarm) {
    // COINBASE BALANCE STOP: EIP-3651 makes the BALANCE warm (100 gas instead of 2,600).
    state.put_account(kTarget, 1, 0, code("413100"), {});
    const auto r = transition(state, env, call_tx(kTarget), kSender);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->gas_used, 21000u + 2 + 100);
}

TEST_F(TransitionTest, AccessListWarmsSlots) {
    // PUSH1 0 SLOAD STOP with slot 0 pre-warmed: 21,000 + 2,400 + 1,900 intrinsic, then 3 + 100.
    state.put_account(kTarget, 1, 0, code("60005400"), {});
    Transaction tx = call_tx(kTarget);
    tx.access_list = {{kTarget, {Hash{}}}};
    const auto r = transition(state, env, tx, kSender);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->gas_used, 21000u + 2400 + 1900 + 3 + 100);
}

TEST_F(TransitionTest, SelfdestructOfOldContractOnlyMovesBalance) {
    // PUSH20 beneficiary SELFDESTRUCT on a contract created before this transaction (EIP-6780).
    bytes sd = code("73");
    sd += kBeneficiary.view();
    sd += code("ff");
    state.put_account(kTarget, 1, uint256{777}, sd, {{uint256{1}, uint256{1}}});
    const auto r = transition(state, env, call_tx(kTarget), kSender);
    ASSERT_TRUE(r.has_value());
    ASSERT_TRUE(r->receipt.success);
    ASSERT_NE(state.find(kTarget), nullptr) << "the account survives";
    EXPECT_EQ(balance(kTarget), uint256{0});
    EXPECT_EQ(balance(kBeneficiary), uint256{777});
    EXPECT_EQ(state.get_storage(kTarget, 1), uint256{1});
}

TEST_F(TransitionTest, SelfdestructInTheCreatingTransactionDeletes) {
    // Initcode: PUSH20 beneficiary SELFDESTRUCT, with 55 wei endowment.
    Transaction tx = call_tx(kTarget, 200000);
    tx.to.reset();
    tx.value = 55;
    tx.data = code("73");
    tx.data += kBeneficiary.view();
    tx.data += code("ff");
    const auto r = transition(state, env, tx, kSender);
    ASSERT_TRUE(r.has_value());
    ASSERT_TRUE(r->receipt.success);
    EXPECT_EQ(state.find(create_address(kSender, 0)), nullptr);
    EXPECT_EQ(balance(kBeneficiary), uint256{55});
}

// The point-evaluation precompile's input claiming that the constant polynomial 7 takes the value y at z = 5:
// commitment 7 G1 and the point at infinity as the proof (the quotient is zero). Correct for y = 7 only.
bytes point_evaluation_input(uint64_t y) {
    namespace bls = vm::bls12_381;
    const auto c = bls::compress_g1(bls::g1_mul(bls::g1_generator(), vm::field::Limbs<4>{7, 0, 0, 0}));
    const bytes commitment(c.data(), c.size());
    Hash h = sha256(commitment);
    h.bytes[0] = 0x01;
    bytes z(32, 0), value(32, 0), proof(48, 0);
    z[31] = 5;
    value[31] = static_cast<uint8_t>(y);
    proof[0] = 0xc0;
    return bytes(h.view()) + z + value + commitment + proof;
}

TEST_F(TransitionTest, PointEvaluationPrecompileThroughStaticcall) {
    // calldatacopy(0, 0, calldatasize); ok = staticcall(100000, 0x0a, 0, calldatasize, 0, 0x40);
    // sstore(0, ok); sstore(1, mload(0)); sstore(2, mload(0x20)); sstore(3, returndatasize); stop.
    const bytes contract = code(
        "365f5f37"
        "60405f365f600a620186a0fa"
        "5f55"
        "5f51600155"
        "602051600255"
        "3d600355"
        "00");
    state.put_account(kTarget, 1, 0, contract, {});
    Transaction tx = call_tx(kTarget, 300000);
    tx.data = point_evaluation_input(7);
    auto r = transition(state, env, tx, kSender);
    ASSERT_TRUE(r.has_value());
    ASSERT_TRUE(r->receipt.success);
    EXPECT_EQ(state.get_storage(kTarget, 0), uint256{1});
    EXPECT_EQ(state.get_storage(kTarget, 1), uint256{4096});  // FIELD_ELEMENTS_PER_BLOB
    EXPECT_EQ(state.get_storage(kTarget, 2),
              *parse_uint256("0x73eda753299d7d483339d80809a1d80553bda402fffe5bfeffffffff00000001"));
    EXPECT_EQ(state.get_storage(kTarget, 3), uint256{64});
    const uint64_t success_gas = r->gas_used;

    // A wrong value: the call fails and consumes all of its 100,000 gas (EIP-4844) instead of 50,000, and leaves
    // the output area (the input's first two words) as it was; slots 0 and 3 stay zero, 2 x 19,900 gas less.
    state.put_account(kTarget, 1, 0, contract, {});
    tx.nonce = 1;
    tx.data = point_evaluation_input(8);
    r = transition(state, env, tx, kSender);
    ASSERT_TRUE(r.has_value());
    ASSERT_TRUE(r->receipt.success);
    EXPECT_EQ(state.get_storage(kTarget, 0), uint256{0});
    EXPECT_EQ(state.get_storage(kTarget, 1), load_be32(tx.data.data()));
    EXPECT_EQ(state.get_storage(kTarget, 3), uint256{0});
    EXPECT_EQ(r->gas_used, success_gas + 50000 - 2 * 19900);
}

TEST(CreateAddressTest, KnownVectors) {
    const Address sender = *Address::from_hex("0x6ac7ea33f8831ea9dcc53393aaa88b25a785dbf0");
    EXPECT_EQ(create_address(sender, 0).hex(), "0xcd234a471b72ba2f1ccf0a70fcaba648a5eecd8d");
    EXPECT_EQ(create_address(sender, 1).hex(), "0x343c43a37d37dff08ae8c4a11544c718abb4fcf8");
    // EIP-1014 example 0: zero sender, zero salt, initcode 0x00.
    EXPECT_EQ(create2_address(Address{}, Hash{}, code("00")).hex(), "0x4d1a2e2bb4f88f0250f26ffff098b0b30b26bf38");
}

TEST(ValidationErrorTest, FixtureNamesAreDistinct) {
    std::set<std::string_view> names;
    for (uint8_t i = 0; i <= static_cast<uint8_t>(E::kInitcodeTooLarge); ++i) {
        const auto e = static_cast<E>(i);
        EXPECT_TRUE(names.insert(fixture_name(e)).second) << fixture_name(e);
        EXPECT_FALSE(to_string(e).empty());
    }
}

}  // namespace
