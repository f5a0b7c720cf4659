#include "chain/block/genesis.hpp"

#include <gtest/gtest.h>

#include "chain/state/state_root.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;

constexpr const char* kGenesis = R"({
  "config": { "chainId": 4242, "clique": { "period": 3, "epoch": 100 }, "baseFeePerGas": "0x7" },
  "timestamp": "0x10", "gasLimit": 8000000,
  "signers": ["0x2000000000000000000000000000000000000002", "0x1000000000000000000000000000000000000001"],
  "alloc": {
    "0x00000000000000000000000000000000000000aa": { "balance": "1000000000000000000", "nonce": 1,
        "code": "0x6001", "storage": { "0x01": "0x02" } },
    "0x00000000000000000000000000000000000000bb": { "balance": "0x10" }
  },
  "native": [ { "kind": "token", "address": "0x00000000000000000000000000000000000000cc",
                "params": { "supply": 5 } } ]
})";

TEST(GenesisTest, ParsesEveryField) {
    auto g = parse_genesis(kGenesis);
    ASSERT_TRUE(g.has_value()) << g.error().message;
    EXPECT_EQ(g->config.chain_id, 4242u);
    EXPECT_EQ(g->config.clique.period, 3u);
    EXPECT_EQ(g->config.clique.epoch, 100u);
    EXPECT_EQ(g->config.base_fee_per_gas, uint256{7});
    EXPECT_EQ(g->timestamp, 16u);
    EXPECT_EQ(g->gas_limit, 8'000'000u);
    ASSERT_EQ(g->signers.size(), 2u);
    EXPECT_LT(g->signers[0], g->signers[1]) << "signers are sorted";
    ASSERT_EQ(g->alloc.size(), 2u);
    const auto& aa = g->alloc.begin()->second;
    EXPECT_EQ(aa.balance, *parse_uint256("1000000000000000000"));
    EXPECT_EQ(aa.nonce, 1u);
    EXPECT_EQ(aa.code, (bytes{0x60, 0x01}));
    EXPECT_EQ(aa.storage.at(1), uint256{2});
    ASSERT_EQ(g->native.size(), 1u);
    EXPECT_EQ(g->native[0].kind, "token");
    EXPECT_EQ(g->native[0].params_json, R"({"supply":5})");
}

TEST(GenesisTest, BuildsGenesisBlockWithCheckpointExtraAndStateRoot) {
    auto g = parse_genesis(kGenesis);
    ASSERT_TRUE(g.has_value());
    const State state = genesis_state(*g);
    const Block b = genesis_block(*g, state);
    EXPECT_EQ(b.header.number, 0u);
    EXPECT_EQ(b.header.difficulty, uint256{1});
    EXPECT_EQ(b.header.extra_data.size(), 32u + 2 * 20 + 65);
    EXPECT_EQ(b.header.state_root, state_root(state));
    EXPECT_NE(b.header.state_root, kEmptyTrieRoot);
    EXPECT_EQ(b.header.base_fee_per_gas, uint256{7});
    EXPECT_TRUE(b.transactions.empty());
}

TEST(GenesisTest, SignersFromExtraDataMatchSignersList) {
    auto g = parse_genesis(kGenesis);
    ASSERT_TRUE(g.has_value());
    const std::string json = R"({"extraData": ")" + to_hex_0x(checkpoint_extra_data(g->signers)) + R"("})";
    auto g2 = parse_genesis(json);
    ASSERT_TRUE(g2.has_value()) << g2.error().message;
    EXPECT_EQ(g2->signers, g->signers);
}

TEST(GenesisTest, RejectsMalformedInputWithFieldName) {
    EXPECT_FALSE(parse_genesis("{not json").has_value());
    EXPECT_FALSE(parse_genesis("[]").has_value());
    auto no_signers = parse_genesis("{}");
    ASSERT_FALSE(no_signers.has_value());
    EXPECT_NE(no_signers.error().message.find("signers"), std::string::npos);
    auto bad_balance = parse_genesis(R"({"signers":["0x1000000000000000000000000000000000000001"],
                          "alloc":{"0x00000000000000000000000000000000000000aa":{"balance":"12x"}}})");
    ASSERT_FALSE(bad_balance.has_value());
    EXPECT_NE(bad_balance.error().message.find("balance"), std::string::npos);
    auto bad_type = parse_genesis(R"({"signers":["0x1000000000000000000000000000000000000001"],"gasLimit":[1]})");
    ASSERT_FALSE(bad_type.has_value());
    EXPECT_NE(bad_type.error().message.find("gasLimit"), std::string::npos);
    EXPECT_FALSE(parse_genesis(R"({"extraData":"0x00"})").has_value());
    EXPECT_FALSE(parse_genesis(R"({"signers":["0x12"]})").has_value());
}

}  // namespace
