#include "chain/rpc/encode.hpp"

#include <gtest/gtest.h>

namespace swarm::chain::rpc {
namespace {

using nlohmann::json;

TEST(EncodeTest, QuantitiesAreMinimalHex) {
    EXPECT_EQ(quantity(0), "0x0");
    EXPECT_EQ(quantity(255), "0xff");
    EXPECT_EQ(quantity(UINT64_MAX), "0xffffffffffffffff");
}

TEST(EncodeTest, EffectiveGasPriceFollowsEip1559) {
    Transaction tx;
    tx.type = TxType::kDynamicFee;
    tx.max_fee_per_gas = 100;
    tx.max_priority_fee_per_gas = 7;
    EXPECT_EQ(effective_gas_price(tx, uint256{50}), uint256{57});
    EXPECT_EQ(effective_gas_price(tx, uint256{95}), uint256{100}) << "the tip is cut at the fee cap";
    tx.type = TxType::kLegacy;
    EXPECT_EQ(effective_gas_price(tx, uint256{50}), uint256{100});
}

TEST(EncodeTest, AccessListTransactionJson) {
    const PrivateKey key = PrivateKey::from_seed("encode");
    Transaction tx;
    tx.type = TxType::kAccessList;
    tx.chain_id = 5;
    tx.nonce = 3;
    tx.max_fee_per_gas = tx.max_priority_fee_per_gas = uint256{9};
    tx.gas_limit = 30000;
    Address to;
    to.bytes[19] = 1;
    tx.to = to;
    Hash key0;
    key0.bytes[31] = 2;
    tx.access_list = {AccessListEntry{to, {key0}}};
    ASSERT_TRUE(sign_transaction(tx, key).has_value());
    const json j = transaction_json(tx, std::nullopt);
    EXPECT_EQ(j["type"], "0x1");
    EXPECT_EQ(j["chainId"], "0x5");
    EXPECT_EQ(j["gasPrice"], "0x9");
    EXPECT_FALSE(j.contains("maxFeePerGas"));
    EXPECT_EQ(j["from"], key.address().hex());
    EXPECT_TRUE(j["blockHash"].is_null());
    EXPECT_TRUE(j["blockNumber"].is_null());
    EXPECT_TRUE(j["transactionIndex"].is_null());
    EXPECT_EQ(j["yParity"], quantity(tx.y_parity));
    ASSERT_EQ(j["accessList"].size(), 1u);
    EXPECT_EQ(j["accessList"][0]["address"], to.hex());
    EXPECT_EQ(j["accessList"][0]["storageKeys"], json::array({key0.hex()}));
    EXPECT_EQ(j["hash"], transaction_hash(tx).hex());
}

TEST(EncodeTest, PendingDynamicFeeReportsFeeCapMinedReportsEffectivePrice) {
    const PrivateKey key = PrivateKey::from_seed("encode");
    Transaction tx;
    tx.type = TxType::kDynamicFee;
    tx.chain_id = 5;
    tx.max_fee_per_gas = 100;
    tx.max_priority_fee_per_gas = 7;
    tx.gas_limit = 21000;
    tx.to = Address{};
    ASSERT_TRUE(sign_transaction(tx, key).has_value());
    EXPECT_EQ(transaction_json(tx, std::nullopt)["gasPrice"], "0x64");
    EXPECT_EQ(transaction_json(tx, TxPosition{Hash{}, 4, 0, uint256{10}})["gasPrice"], "0x11");
}

}  // namespace
}  // namespace swarm::chain::rpc
