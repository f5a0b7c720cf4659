// The native token against the solc-compiled ReferenceToken through the transaction path: every step of the
// token's differential sequence is sent as a transaction to each token and executed by transition(), with
// the native registry in the block environment. Status, return or revert data, logs and the final storage
// must agree; gas may differ and is printed.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "chain/execution/transition.hpp"
#include "contracts/token/token.hpp"
#include "tests/contracts/token/token_steps.hpp"

namespace swarm::chain {
namespace {

using contracts::token::TokenGenesis;
using namespace contracts::token::testing;  // NOLINT(google-build-using-namespace): the step constants

bytes runtime_code(const std::string& contract) {
    std::ifstream f(std::string(SWARM_SOURCE_DIR) + "/tests/contracts/token/solidity/build/" + contract + ".json");
    if (!f) return {};
    const auto j = nlohmann::json::parse(f);
    return from_hex(j["deployedBytecode"].get<std::string>()).value_or(bytes{});
}

const Address kNative = test_address(0x70c0);
const Address kSolc = test_address(0x70c1);

class NativeTokenTxTest : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_TRUE(contracts::token::register_token(registry_));
        solc_code_ = runtime_code("ReferenceToken");
        ASSERT_FALSE(solc_code_.empty()) << "tests/contracts/token/solidity/build/ReferenceToken.json missing";
        TokenGenesis g;
        g.minter = kMinter;
        g.holders = {{kAlice, uint256{1000}}, {kBob, uint256{50}}};
        const auto slots = contracts::token::genesis_storage(g);
        ASSERT_TRUE(slots);
        for (const Address& token : {kNative, kSolc}) {
            state_.set_nonce(token, 1);
            state_.set_code(token, token == kNative ? contracts::token::code() : solc_code_);
            for (const auto& [k, v] : *slots) (void)state_.set_storage(token, k, v);
        }
        state_.add_balance(kAlice, uint256{10});
        state_.finalize_transaction();
        env_.number = 1;
        env_.timestamp = 1000;
        env_.gas_limit = 30'000'000;
        env_.chain_id = uint256{1337};
        env_.natives = &registry_;
    }

    Result<TransitionResult, TxValidationError> send(const Step& step, const Address& to) {
        Transaction tx;
        tx.type = TxType::kDynamicFee;
        tx.chain_id = 1337;
        tx.nonce = state_.find(step.from) != nullptr ? state_.find(step.from)->nonce : 0;
        tx.gas_limit = 1'000'000;
        tx.to = to;
        tx.value = step.value;
        tx.data = step.input;
        return transition(state_, env_, tx, step.from);
    }

    vm::native::NativeRegistry registry_;
    bytes solc_code_;
    State state_;
    BlockEnv env_;
};

TEST_F(NativeTokenTxTest, BehavesLikeTheSolcErc20CallForCall) {
    uint64_t native_total = 0;
    uint64_t solc_total = 0;
    int reverted = 0;
    for (const Step& step : differential_steps()) {
        const auto n = send(step, kNative);
        const auto s = send(step, kSolc);
        ASSERT_TRUE(n) << step.what << ": " << to_string(n.error());
        ASSERT_TRUE(s) << step.what << ": " << to_string(s.error());
        EXPECT_EQ(n->receipt.success, s->receipt.success) << step.what;
        EXPECT_EQ(n->status == vm::StatusCode::revert, s->status == vm::StatusCode::revert) << step.what;
        EXPECT_EQ(to_hex(n->output), to_hex(s->output)) << step.what;
        std::vector<Log> solc_logs = s->receipt.logs;
        for (Log& l : solc_logs) l.address = kNative;
        EXPECT_EQ(n->receipt.logs, solc_logs) << step.what;
        if (!n->receipt.success) ++reverted;
        native_total += n->gas_used;
        solc_total += s->gas_used;
        std::cout << "[ gas      ] " << std::left << std::setw(30) << step.what << std::right << std::setw(9)
                  << n->gas_used << std::setw(9) << s->gas_used << '\n';
    }
    std::cout << "[ gas      ] " << std::left << std::setw(30) << "total (incl. 21000 per tx)" << std::right
              << std::setw(9) << native_total << std::setw(9) << solc_total << '\n';
    EXPECT_GT(reverted, 5) << "the sequence must include failing calls";
    // Same layout, same operations: identical storage and ether balances at the end.
    const Account* native = state_.find(kNative);
    const Account* solc = state_.find(kSolc);
    ASSERT_NE(native, nullptr);
    ASSERT_NE(solc, nullptr);
    ASSERT_EQ(native->storage.size(), solc->storage.size());
    for (const auto& [key, slot] : native->storage)
        EXPECT_EQ(state_.get_storage(kNative, key), state_.get_storage(kSolc, key)) << to_string(key);
    EXPECT_EQ(native->balance, solc->balance);
}

TEST_F(NativeTokenTxTest, WithoutARegistryTheMarkerCodeFailsLikeAnUndefinedOpcode) {
    env_.natives = nullptr;
    const auto r = send(differential_steps().front(), kNative);
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->receipt.success);
    EXPECT_EQ(r->status, vm::StatusCode::undefined_instruction);
}

}  // namespace
}  // namespace swarm::chain
