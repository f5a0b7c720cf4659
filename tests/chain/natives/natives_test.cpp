#include "chain/natives/natives.hpp"

#include <gtest/gtest.h>

#include <string>

#include "chain/block/genesis.hpp"
#include "chain/execution/transition.hpp"
#include "chain/state/state_root.hpp"
#include "contracts/token/token.hpp"
#if SWARM_NATIVES_TASK_TREE
#include "contracts/task_tree/task_tree.hpp"
#endif
#include "vm/abi/codec.hpp"
#include "vm/native/registry.hpp"

namespace swarm::chain::natives {
namespace {

const char* const kRobot = "0x1000000000000000000000000000000000000001";
const char* const kOther = "0x1000000000000000000000000000000000000002";

std::string genesis_json(const std::string& native) {
    return R"({"config":{"chainId":1337,"clique":{"period":1}},"signers":[")" + std::string(kRobot) +
           R"("],"alloc":{")" + kRobot + R"(":{"balance":"1000"}},"native":[)" + native + "]}";
}

Genesis parse(const std::string& native) {
    auto g = parse_genesis(genesis_json(native));
    EXPECT_TRUE(g.has_value()) << (g ? "" : g.error().message);
    return g ? *g : Genesis{};
}

std::string install_error(const std::string& native) {
    const Genesis g = parse(native);
    auto s = genesis_state_with_natives(g);
    return s ? std::string() : s.error().message;
}

std::string token_entry(const std::string& params) {
    return R"({"kind":"swarm:token","address":"0x0000000000000000000000000000000000005001","params":)" + params + "}";
}

TEST(NativesTest, FixedAddresses) {
    EXPECT_EQ(token_address().hex(), "0x0000000000000000000000000000000000005001");
    EXPECT_EQ(task_tree_address().hex(), "0x0000000000000000000000000000000000005002");
    EXPECT_TRUE(is_known_kind("swarm:token"));
    EXPECT_FALSE(is_known_kind("token"));
}

TEST(NativesTest, RegisterTwiceIsHarmless) {
    vm::native::NativeRegistry registry;
    ASSERT_TRUE(register_natives(registry));
    ASSERT_TRUE(register_natives(registry));
    EXPECT_NE(registry.find("swarm:token"), nullptr);
    EXPECT_EQ(registry.kinds(), known_kinds());
    auto d = default_natives();
    ASSERT_TRUE(d);
    EXPECT_NE((*d)->find("swarm:token"), nullptr);
}

TEST(NativesTest, TokenInstalledWithCodeAndStorage) {
    const Genesis g = parse(token_entry(R"({"name":"Robot Token","symbol":"RBT","decimals":6,
        "minter":"0x0000000000000000000000000000000000005002",
        "balances":{")" + std::string(kRobot) + R"(":"0x64",")" + kOther + R"(":23}})"));
    auto s = genesis_state_with_natives(g);
    ASSERT_TRUE(s) << s.error().message;
    const Account* acc = s->find(token_address());
    ASSERT_NE(acc, nullptr);
    EXPECT_EQ(*acc->code, vm::native::native_code("swarm:token"));
    EXPECT_EQ(acc->nonce, 1u);

    // The same storage the token computes itself.
    contracts::token::TokenGenesis tg;
    tg.name = "Robot Token";
    tg.symbol = "RBT";
    tg.decimals = 6;
    tg.minter = task_tree_address();
    tg.holders = {{*Address::from_hex(kRobot), uint256{100}}, {*Address::from_hex(kOther), uint256{23}}};
    auto expected = contracts::token::genesis_storage(tg);
    ASSERT_TRUE(expected);
    for (const auto& [slot, value] : *expected) EXPECT_EQ(s->get_storage(token_address(), slot), value);
    EXPECT_EQ(s->get_storage(token_address(), uint256{2}), uint256{123});  // totalSupply

    // The genesis root covers the native account: without it the root differs.
    const State plain = genesis_state(g);
    EXPECT_NE(state_root(*s), state_root(plain));
}

TEST(NativesTest, TokenCallableThroughTransition) {
    const Genesis g = parse(token_entry(R"({"balances":{")" + std::string(kRobot) + R"(":"5000"}})"));
    auto s = genesis_state_with_natives(g);
    ASSERT_TRUE(s) << s.error().message;
    auto reg = default_natives();
    ASSERT_TRUE(reg);
    // balanceOf(kRobot) through an eth_call-like transaction from kRobot.
    const PrivateKey key = PrivateKey::from_seed("natives-test");
    const Address sender = key.address();
    s->put_account(sender, 0, uint256{1'000'000'000}, {}, {});
    Transaction tx;
    tx.type = TxType::kLegacy;
    tx.chain_id = 1337;
    tx.gas_limit = 100'000;
    tx.to = token_address();
    bytes data = from_hex("70a08231").value();  // balanceOf(address)
    data.append(12, 0);
    data.append(Address::from_hex(kRobot)->view());
    tx.data = data;
    BlockEnv env;
    env.number = 1;
    env.gas_limit = 30'000'000;
    env.chain_id = uint256{1337};
    env.natives = *reg;
    auto r = transition(*s, env, tx, sender);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, vm::StatusCode::success);
    ASSERT_EQ(r->output.size(), 32u);
    EXPECT_EQ(load_be(r->output), uint256{5000});
}

TEST(NativesTest, EmptyParamsGiveTheDefaults) {
    const Genesis g = parse(R"({"kind":"swarm:token","address":"0x0000000000000000000000000000000000005001"})");
    auto s = genesis_state_with_natives(g);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->get_storage(token_address(), uint256{2}), uint256{});     // no supply
    EXPECT_EQ(s->get_storage(token_address(), uint256{5}), uint256{18});  // decimals 18, minter zero
}

TEST(NativesTest, ErrorsNameTheField) {
    EXPECT_EQ(install_error(token_entry(R"({"nmae":"x"})")),
              "native[0].params.nmae: unknown field (known fields here: balances, decimals, minter, name, symbol)");
    EXPECT_EQ(install_error(token_entry(R"({"decimals":300})")),
              "native[0].params.decimals: must be in 0..255 (got 300)");
    EXPECT_EQ(install_error(token_entry(R"({"decimals":-1})")),
              "native[0].params.decimals: must not be negative (got -1)");
    EXPECT_EQ(install_error(token_entry(R"({"name":7})")), "native[0].params.name: expected a string, got number");
    EXPECT_EQ(install_error(token_entry(R"({"minter":"0x12"})")),
              "native[0].params.minter: not an address (0x + 40 hex digits): \"0x12\"");
    EXPECT_EQ(install_error(token_entry(R"({"balances":[]})")),
              "native[0].params.balances: expected an object, got array");
    EXPECT_EQ(install_error(token_entry(R"({"balances":{"0x0000000000000000000000000000000000000000":1}})")),
              "native[0].params.balances[0x0000000000000000000000000000000000000000]: the zero address cannot "
              "hold tokens");
    EXPECT_EQ(install_error(token_entry(R"({"balances":{")" + std::string(kRobot) + R"(":1.5}})")),
              "native[0].params.balances[" + std::string(kRobot) +
                  "]: expected an integer, got a fractional number");
    const std::string max = "0x" + std::string(64, 'f');
    EXPECT_EQ(install_error(token_entry(R"({"balances":{")" + std::string(kRobot) + R"(":")" + max + R"(",")" +
                                        kOther + R"(":1}})")),
              "native[0].params.balances: the balances add up to 2^256 or more");
}

TEST(NativesTest, EntryErrors) {
    EXPECT_EQ(install_error(R"({"kind":"swarm:tokn","address":"0x0000000000000000000000000000000000005001"})"),
              "native[0].kind: unknown native kind \"swarm:tokn\" (known kinds: " +
                  [] {
                      std::string s;
                      for (const auto& k : known_kinds()) s += (s.empty() ? "" : ", ") + k;
                      return s;
                  }() +
                  ")");
    EXPECT_EQ(install_error(R"({"kind":"swarm:token","address":"0x0000000000000000000000000000000000000004"})"),
              "native[0].address: 0x0000000000000000000000000000000000000004 is a precompile address");
    EXPECT_EQ(install_error(R"({"kind":"swarm:token","address":"0x0000000000000000000000000000000000000000"})"),
              "native[0].address: the zero address cannot hold a contract");
    EXPECT_EQ(install_error(token_entry("{}") + "," + token_entry("{}")),
              "native[1].address: 0x0000000000000000000000000000000000005001 already holds another native entry");
    EXPECT_EQ(install_error(R"({"kind":"swarm:token","address":")" + std::string(kRobot) + R"("})"),
              "native[0].address: " + std::string(kRobot) + " is also an \"alloc\" account");
}

#if SWARM_NATIVES_TASK_TREE
std::string task_tree_entry(const std::string& params) {
    return R"({"kind":"swarm:task_tree","address":"0x0000000000000000000000000000000000005002","params":)" + params +
           "}";
}

TEST(NativesTest, TaskTreeInstalledFromParams) {
    ASSERT_TRUE(is_known_kind(kTaskTreeKind));
    const Genesis g = parse(token_entry(R"({"minter":"0x0000000000000000000000000000000000005002"})") + "," +
                            task_tree_entry(R"({"mode":"M","swarm_size":3,"per_robot_balance":"1000",
                                                "root_tolerance_um":100000,"removal_delay_blocks":1})"));
    auto s = genesis_state_with_natives(g);
    ASSERT_TRUE(s) << s.error().message;
    const Account* acc = s->find(task_tree_address());
    ASSERT_NE(acc, nullptr);
    EXPECT_EQ(*acc->code, vm::native::native_code("swarm:task_tree"));
    EXPECT_FALSE(acc->storage.empty());
    auto reg = default_natives();
    ASSERT_TRUE(reg);
    EXPECT_NE((*reg)->find_by_code(*acc->code), nullptr);
    // Other params, other storage (so other genesis roots).
    const Genesis h = parse(task_tree_entry(R"({"mode":"H","swarm_size":3,"per_robot_balance":"1000"})"));
    auto t = genesis_state_with_natives(h);
    ASSERT_TRUE(t);
    EXPECT_NE(state_root(*s), state_root(*t));
}

TEST(NativesTest, TaskTreeErrorsNameTheField) {
    ASSERT_TRUE(is_known_kind(kTaskTreeKind));
    EXPECT_EQ(install_error(task_tree_entry(R"({"mode":"X"})")),
              "native[0].params.mode: must be \"H\" or \"M\" (got \"X\")");
    EXPECT_EQ(install_error(task_tree_entry(R"({"swarm_size":0})")),
              "native[0].params.swarm_size: must be in 1..18446744073709551615 (got 0)");
    EXPECT_EQ(install_error(task_tree_entry(R"({"q_r_num":3,"q_r_den":2})")),
              "native[0].params.q_r_num: q_r = q_r_num / q_r_den must be at most 1 (3 > 2)");
    EXPECT_EQ(install_error(task_tree_entry(R"({"grf_noise_shift":31})")),
              "native[0].params.grf_noise_shift: must be in 0..30 (got 31)");
    EXPECT_EQ(install_error(task_tree_entry(R"({"root_length_scale_um":-5})")),
              "native[0].params.root_length_scale_um: must be in 1..1073741824 (got -5)");
    EXPECT_EQ(install_error(task_tree_entry(R"({"token":"0x0000000000000000000000000000000000000000"})")),
              "native[0].params.token: " +
                  std::string(contracts::task_tree::to_string(contracts::task_tree::TaskTreeError::zero_token)));
    const std::string unknown = install_error(task_tree_entry(R"({"swarmsize":3})"));
    EXPECT_EQ(unknown.rfind("native[0].params.swarmsize: unknown field (known fields here: ", 0), 0u) << unknown;
    EXPECT_NE(unknown.find("swarm_size"), std::string::npos);
}
#endif

}  // namespace
}  // namespace swarm::chain::natives
