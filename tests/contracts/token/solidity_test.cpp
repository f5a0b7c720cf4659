// The native token against solc: a differential run beside the solc-compiled ReferenceToken, and a solc
// contract (TokenCaller) that uses the native token through IERC20. Bytecode comes from
// tests/contracts/token/solidity/build (compile.js); both tokens get the same genesis storage, which is
// possible because they have the same storage layout.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "contracts/token/token.hpp"
#include "tests/contracts/token/token_steps.hpp"
#include "tests/vm/native/test_host.hpp"
#include "vm/abi/revert.hpp"
#include "vm/evm/vm.hpp"
#include "vm/native/abi_types.hpp"

namespace swarm::contracts::token {
namespace {

using vm::ExecResult;
using vm::StatusCode;
using vm::native::abi_encode;
using vm::native::abi_encode_call;
using vm::native::testing::addr;
using vm::native::testing::TestHost;
using vm::native::testing::TestLog;
using namespace testing;  // NOLINT(google-build-using-namespace): the step constants

bytes runtime_code(const std::string& contract) {
    std::ifstream f(std::string(SWARM_SOURCE_DIR) + "/tests/contracts/token/solidity/build/" + contract + ".json");
    if (!f) return {};
    const auto j = nlohmann::json::parse(f);
    return from_hex(j["deployedBytecode"].get<std::string>()).value_or(bytes{});
}

const Address kNative = addr(0x70c0);
const Address kSolc = addr(0x70c1);

/// One world holding both tokens with identical genesis state.
class TwoTokens {
  public:
    TwoTokens() : host(registry) {
        EXPECT_TRUE(register_token(registry));
        host.evm = [](vm::Host& h, const vm::Message& m, bytes_view code) { return vm::execute(h, m, code); };
        host.set_code(kNative, code());
        host.set_code(kSolc, runtime_code("ReferenceToken"));
        host.account(kAlice).balance = 10;
    }
    void genesis(const TokenGenesis& g) {
        const auto slots = genesis_storage(g);
        ASSERT_TRUE(slots);
        for (const auto& [k, v] : *slots) {
            host.set_storage_raw(kNative, k, v);
            host.set_storage_raw(kSolc, k, v);
        }
    }
    vm::native::NativeRegistry registry;
    TestHost host;
};

std::string status_name(StatusCode s) {
    switch (s) {
        case StatusCode::success:
            return "success";
        case StatusCode::revert:
            return "revert";
        default:
            return "failure " + std::to_string(static_cast<int>(s));
    }
}

TEST(TokenDifferentialTest, NativeTokenBehavesLikeTheSolcErc20) {
    TwoTokens w;
    ASSERT_FALSE(w.host.accounts[kSolc].code.empty()) << "run tests/contracts/token/solidity/compile.js";
    TokenGenesis g;
    g.minter = kMinter;
    g.holders = {{kAlice, uint256{1000}}, {kBob, uint256{50}}};
    w.genesis(g);

    std::cout << "[ gas      ] " << std::left << std::setw(30) << "step" << std::right << std::setw(9) << "native"
              << std::setw(9) << "solc" << '\n';
    int64_t native_total = 0;
    int64_t solc_total = 0;
    for (const Step& step : differential_steps()) {
        constexpr int64_t kGas = 1'000'000;
        w.host.clear_logs();
        const ExecResult n = w.host.transact(step.from, kNative, step.input, step.value, kGas);
        std::vector<TestLog> native_logs = w.host.logs();
        w.host.clear_logs();
        const ExecResult s = w.host.transact(step.from, kSolc, step.input, step.value, kGas);
        std::vector<TestLog> solc_logs = w.host.logs();
        for (auto& l : solc_logs) l.address = kNative;

        EXPECT_EQ(status_name(n.status), status_name(s.status)) << step.what;
        EXPECT_EQ(to_hex(n.output), to_hex(s.output)) << step.what;
        EXPECT_EQ(native_logs, solc_logs) << step.what;
        native_total += kGas - n.gas_left;
        solc_total += kGas - s.gas_left;
        std::cout << "[ gas      ] " << std::left << std::setw(30) << step.what << std::right << std::setw(9)
                  << kGas - n.gas_left << std::setw(9) << kGas - s.gas_left << "  " << status_name(n.status) << '\n';
    }
    std::cout << "[ gas      ] " << std::left << std::setw(30) << "total" << std::right << std::setw(9) << native_total
              << std::setw(9) << solc_total << '\n';
    // Same layout, same operations: the two accounts end with identical storage and ether balances.
    EXPECT_EQ(w.host.accounts[kNative].storage, w.host.accounts[kSolc].storage);
    EXPECT_EQ(w.host.get_balance(kNative), w.host.get_balance(kSolc));
}

/// TokenCaller (solc) against each token: the caller must see the same thing from both.
class TokenCallerTest : public ::testing::TestWithParam<bool> {
  protected:
    TokenCallerTest() {
        token = GetParam() ? kNative : kSolc;
        w.host.set_code(kCaller, runtime_code("TokenCaller"));
        TokenGenesis g;
        g.holders = {{kCaller, uint256{100}}, {kAlice, uint256{40}}};
        w.genesis(g);
    }
    ExecResult call(const Address& from, bytes input) { return w.host.transact(from, kCaller, input); }

    const Address kCaller = addr(0xca11e2);
    TwoTokens w;
    Address token;
};

TEST_P(TokenCallerTest, PaysThroughIerc20AndSeesReturnValues) {
    ASSERT_FALSE(w.host.accounts[kCaller].code.empty()) << "run tests/contracts/token/solidity/compile.js";
    ExecResult r = call(kAlice, abi_encode_call("pay(address,address,uint256)", token, kCarol, uint256{30}));
    ASSERT_EQ(r.status, StatusCode::success) << to_hex(r.output);
    EXPECT_EQ(r.output, abi_encode(true));
    ASSERT_EQ(w.host.logs().size(), 2u);
    EXPECT_EQ(w.host.logs()[0].address, token);  // Transfer from the token
    EXPECT_EQ(w.host.logs()[0].topics[1], Hash::from_view(abi_encode(kCaller)));
    EXPECT_EQ(w.host.logs()[1].address, kCaller);  // then Paid

    r = call(kAlice, abi_encode_call("balanceOf(address,address)", token, kCarol));
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(uint256{30}));
    r = call(kAlice, abi_encode_call("decimalsOf(address)", token));
    EXPECT_EQ(r.output, abi_encode(uint256{18}));
}

TEST_P(TokenCallerTest, SeesTheTokensRevertsAndCatchesThem) {
    ExecResult r = call(kAlice, abi_encode_call("pay(address,address,uint256)", token, kCarol, uint256{101}));
    ASSERT_EQ(r.status, StatusCode::revert);
    EXPECT_EQ(*vm::decode_error_string(r.output), "ERC20: transfer amount exceeds balance");

    r = call(kAlice, abi_encode_call("tryPay(address,address,uint256)", token, kCarol, uint256{101}));
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(false, std::string("ERC20: transfer amount exceeds balance")));
    r = call(kAlice, abi_encode_call("tryPay(address,address,uint256)", token, Address{}, uint256{1}));
    EXPECT_EQ(r.output, abi_encode(false, std::string("ERC20: transfer to the zero address")));
    r = call(kAlice, abi_encode_call("tryPay(address,address,uint256)", token, kCarol, uint256{1}));
    EXPECT_EQ(r.output, abi_encode(true, std::string()));
}

TEST_P(TokenCallerTest, PullsApprovedTokens) {
    ExecResult r = w.host.transact(kAlice, token, abi_encode_call("approve(address,uint256)", kCaller, uint256{10}));
    ASSERT_EQ(r.status, StatusCode::success);
    r = call(kBob, abi_encode_call("pull(address,address,uint256)", token, kAlice, uint256{10}));
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(true));
    r = call(kBob, abi_encode_call("pull(address,address,uint256)", token, kAlice, uint256{1}));
    EXPECT_EQ(*vm::decode_error_string(r.output), "ERC20: insufficient allowance");
    r = call(kBob, abi_encode_call("balanceOf(address,address)", token, kCaller));
    EXPECT_EQ(r.output, abi_encode(uint256{110}));
}

INSTANTIATE_TEST_SUITE_P(BothTokens, TokenCallerTest, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "native" : "solc"; });

}  // namespace
}  // namespace swarm::contracts::token
