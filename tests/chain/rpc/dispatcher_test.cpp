#include "chain/rpc/dispatcher.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "tests/chain/rpc/rpc_fixture.hpp"

namespace swarm::chain::rpc::testing {
namespace {

std::string q(uint64_t v) {
    return to_hex_quantity(uint256{v});
}

TEST_F(RpcChainTest, ChainIdentityMethods) {
    EXPECT_EQ(result("eth_chainId"), "0x539");
    EXPECT_EQ(result("net_version"), "1337");
    EXPECT_EQ(result("web3_clientVersion").get<std::string>().rfind("swarmchain/", 0), 0u);
    EXPECT_EQ(result("eth_blockNumber"), "0x3");
    EXPECT_EQ(result("eth_syncing"), false);
    EXPECT_EQ(result("net_peerCount"), "0x5");
    EXPECT_EQ(result("eth_gasPrice"), "0x0");
    EXPECT_EQ(result("eth_maxPriorityFeePerGas"), "0x0");
    EXPECT_EQ(result("clique_getSigners"), json::array({signer.address().hex()}));
}

TEST_F(RpcChainTest, ExtraMethodsAreServedWithErrorCodes) {
    dispatcher->add_method("admin_echo", [](const std::string& params) -> Result<std::string, std::string> {
        if (params == "[]") return fail(std::string("invalid params: expected one value"));
        if (params == "[\"boom\"]") return fail(std::string("it failed"));
        return params;
    });
    // A built-in method cannot be replaced.
    dispatcher->add_method(
        "eth_chainId", [](const std::string&) -> Result<std::string, std::string> { return std::string("\"0x0\""); });
    EXPECT_EQ(result("admin_echo", {1, "a"}), json::array({1, "a"}));
    EXPECT_EQ(error_code("admin_echo"), -32602);
    EXPECT_EQ(error_code("admin_echo", {"boom"}), -32000);
    EXPECT_EQ(result("eth_chainId"), "0x539");
    EXPECT_EQ(error_code("admin_other"), -32601);
}

TEST_F(RpcChainTest, BlockHasGethShape) {
    const json b = result("eth_getBlockByNumber", {"0x1", false});
    for (const char* key : {"hash",
                            "parentHash",
                            "sha3Uncles",
                            "miner",
                            "stateRoot",
                            "transactionsRoot",
                            "receiptsRoot",
                            "logsBloom",
                            "difficulty",
                            "totalDifficulty",
                            "number",
                            "gasLimit",
                            "gasUsed",
                            "timestamp",
                            "extraData",
                            "mixHash",
                            "nonce",
                            "baseFeePerGas",
                            "withdrawalsRoot",
                            "blobGasUsed",
                            "excessBlobGas",
                            "parentBeaconBlockRoot",
                            "size",
                            "transactions",
                            "uncles",
                            "withdrawals"})
        EXPECT_TRUE(b.contains(key)) << key;
    EXPECT_EQ(b["hash"], blocks[0].hash().hex());
    EXPECT_EQ(b["parentHash"], chain->genesis_hash().hex());
    EXPECT_EQ(b["number"], "0x1");
    EXPECT_EQ(b["gasUsed"], q(42000));
    EXPECT_EQ(b["difficulty"], "0x2");  // the only signer is always in turn
    EXPECT_EQ(b["totalDifficulty"], "0x3");
    EXPECT_EQ(b["nonce"], "0x0000000000000000");
    EXPECT_EQ(b["logsBloom"].get<std::string>().size(), 2u + 512u);
    EXPECT_EQ(b["size"], q(encode_block(blocks[0]).size()));
    EXPECT_EQ(b["transactions"], json::array({hash_hex(transfer_tx), hash_hex(legacy_tx)}));
    EXPECT_EQ(b["uncles"], json::array());
    EXPECT_EQ(b["withdrawals"], json::array());
}

TEST_F(RpcChainTest, BlockLookupsByTagHashAndFullTransactions) {
    EXPECT_EQ(result("eth_getBlockByNumber", {"earliest", false})["hash"], chain->genesis_hash().hex());
    for (const char* tag : {"latest", "pending", "safe", "finalized"})
        EXPECT_EQ(result("eth_getBlockByNumber", {tag, false})["number"], "0x3") << tag;
    EXPECT_TRUE(result("eth_getBlockByNumber", {"0x64", false}).is_null());
    const json full = result("eth_getBlockByHash", {blocks[0].hash().hex(), true});
    ASSERT_EQ(full["transactions"].size(), 2u);
    EXPECT_EQ(full["transactions"][0]["hash"], hash_hex(transfer_tx));
    EXPECT_EQ(full["transactions"][0]["from"], alice.address().hex());
    EXPECT_EQ(full["transactions"][1]["transactionIndex"], "0x1");
    EXPECT_TRUE(result("eth_getBlockByHash", {Hash{}.hex(), false}).is_null());
    EXPECT_EQ(result("eth_getBlockTransactionCountByNumber", {"0x3"}), "0x2");
}

TEST_F(RpcChainTest, TransactionObjectsHaveTypeSpecificFields) {
    const json t = result("eth_getTransactionByHash", {hash_hex(transfer_tx)});
    EXPECT_EQ(t["type"], "0x2");
    EXPECT_EQ(t["blockHash"], blocks[0].hash().hex());
    EXPECT_EQ(t["blockNumber"], "0x1");
    EXPECT_EQ(t["transactionIndex"], "0x0");
    EXPECT_EQ(t["from"], alice.address().hex());
    EXPECT_EQ(t["to"], bob.hex());
    EXPECT_EQ(t["value"], "0x3e8");
    EXPECT_EQ(t["gas"], "0x5208");
    EXPECT_EQ(t["chainId"], "0x539");
    EXPECT_EQ(t["maxFeePerGas"], "0x0");
    EXPECT_EQ(t["maxPriorityFeePerGas"], "0x0");
    EXPECT_EQ(t["yParity"], t["v"]);
    EXPECT_EQ(t["accessList"], json::array());
    EXPECT_EQ(t["input"], "0x");

    const json l = result("eth_getTransactionByHash", {hash_hex(legacy_tx)});
    EXPECT_EQ(l["type"], "0x0");
    EXPECT_FALSE(l.contains("yParity"));
    EXPECT_FALSE(l.contains("maxFeePerGas"));
    EXPECT_EQ(l["v"], q(35 + 2 * 1337 + legacy_tx.y_parity));  // EIP-155
    EXPECT_EQ(l["gasPrice"], "0x0");
    EXPECT_EQ(l["nonce"], "0x1");

    const json d = result("eth_getTransactionByHash", {hash_hex(deploy_tx)});
    EXPECT_TRUE(d["to"].is_null());
    EXPECT_EQ(d["input"], to_hex_0x(init_code()));
    EXPECT_TRUE(result("eth_getTransactionByHash", {Hash{}.hex()}).is_null());
}

TEST_F(RpcChainTest, ReceiptsReportGasStatusAndContractAddress) {
    const json t0 = result("eth_getTransactionReceipt", {hash_hex(transfer_tx)});
    const json t1 = result("eth_getTransactionReceipt", {hash_hex(legacy_tx)});
    EXPECT_EQ(t0["status"], "0x1");
    EXPECT_EQ(t0["gasUsed"], "0x5208");
    EXPECT_EQ(t0["cumulativeGasUsed"], "0x5208");
    EXPECT_EQ(t1["gasUsed"], "0x5208");
    EXPECT_EQ(t1["cumulativeGasUsed"], q(42000));
    EXPECT_EQ(t1["transactionIndex"], "0x1");
    EXPECT_EQ(t0["from"], alice.address().hex());
    EXPECT_EQ(t0["to"], bob.hex());
    EXPECT_EQ(t0["effectiveGasPrice"], "0x0");
    EXPECT_EQ(t0["type"], "0x2");
    EXPECT_EQ(t1["type"], "0x0");
    EXPECT_TRUE(t0["contractAddress"].is_null());
    EXPECT_EQ(t0["logs"], json::array());
    EXPECT_EQ(t0["blockHash"], blocks[0].hash().hex());

    const json d = result("eth_getTransactionReceipt", {hash_hex(deploy_tx)});
    EXPECT_EQ(d["status"], "0x1");
    EXPECT_EQ(d["contractAddress"], contract.hex());
    EXPECT_TRUE(d["to"].is_null());

    const json s = result("eth_getTransactionReceipt", {hash_hex(store_tx)});
    EXPECT_EQ(s["status"], "0x1");
    ASSERT_EQ(s["logs"].size(), 1u);
    const json& log = s["logs"][0];
    EXPECT_EQ(log["address"], contract.hex());
    EXPECT_EQ(log["topics"], json::array({topic_aa().hex()}));
    EXPECT_EQ(log["data"], to_hex_0x(to_be_bytes(uint256{0x2a})));
    EXPECT_EQ(log["blockHash"], blocks[2].hash().hex());
    EXPECT_EQ(log["blockNumber"], "0x3");
    EXPECT_EQ(log["transactionHash"], hash_hex(store_tx));
    EXPECT_EQ(log["transactionIndex"], "0x0");
    EXPECT_EQ(log["logIndex"], "0x0");
    EXPECT_EQ(log["removed"], false);
    EXPECT_NE(s["logsBloom"], to_hex_0x(bytes(256, 0)));

    const json r = result("eth_getTransactionReceipt", {hash_hex(revert_tx)});
    EXPECT_EQ(r["status"], "0x0");
    EXPECT_EQ(r["logs"], json::array());
    EXPECT_TRUE(result("eth_getTransactionReceipt", {Hash{}.hex()}).is_null());
}

TEST_F(RpcChainTest, StateQueriesAtHead) {
    EXPECT_EQ(result("eth_getBalance", {bob.hex(), "latest"}), q(1007));
    EXPECT_EQ(result("eth_getBalance", {bob.hex()}), q(1007));
    EXPECT_EQ(result("eth_getBalance", {bob.hex(), "0x3"}), q(1007));
    EXPECT_EQ(result("eth_getBalance", {bob.hex(), json{{"blockHash", chain->head().hash().hex()}}}), q(1007));
    EXPECT_EQ(result("eth_getTransactionCount", {alice.address().hex(), "latest"}), "0x5");
    EXPECT_EQ(result("eth_getTransactionCount", {alice.address().hex(), "pending"}), "0x5");
    EXPECT_EQ(result("eth_getCode", {contract.hex(), "latest"}), to_hex_0x(runtime_code()));
    EXPECT_EQ(result("eth_getCode", {bob.hex(), "latest"}), "0x");
    EXPECT_EQ(result("eth_getStorageAt", {contract.hex(), "0x0", "latest"}), to_hex_0x(to_be_bytes(uint256{0x2a})));
    EXPECT_EQ(result("eth_getStorageAt", {contract.hex(), "0x01", "latest"}), to_hex_0x(bytes(32, 0)));
    // Only the head state is served.
    EXPECT_EQ(error_code("eth_getBalance", {bob.hex(), "0x1"}), -32000);
    EXPECT_EQ(error_code("eth_getBalance", {bob.hex(), "0x9"}), -32000);
}

TEST_F(RpcChainTest, PendingNonceCountsThePool) {
    const Transaction next = signed_tx(TxType::kDynamicFee, 5, bob, 1, {}, 21000);
    EXPECT_EQ(result("eth_sendRawTransaction", {to_hex_0x(encode_transaction(next))}), hash_hex(next));
    ASSERT_EQ(submitter.txs.size(), 1u);
    EXPECT_EQ(submitter.txs[0], next);
    EXPECT_EQ(result("eth_getTransactionCount", {alice.address().hex(), "pending"}), "0x6");
    EXPECT_EQ(result("eth_getTransactionCount", {alice.address().hex(), "latest"}), "0x5");
}

TEST_F(RpcChainTest, CallReturnsOutputAndRevertData) {
    const std::string input = to_hex_0x(to_be_bytes(uint256{0x99}));
    EXPECT_EQ(result("eth_call", {{{"to", contract.hex()}, {"data", input}}, "latest"}), input);
    // The call ran on a copy: storage still holds 0x2a.
    EXPECT_EQ(result("eth_getStorageAt", {contract.hex(), "0x0", "latest"}), to_hex_0x(to_be_bytes(uint256{0x2a})));
    const json r = rpc("eth_call", {{{"to", contract.hex()}, {"from", alice.address().hex()}}, "latest"});
    ASSERT_TRUE(r.contains("error")) << r.dump();
    EXPECT_EQ(r["error"]["code"], 3);
    EXPECT_EQ(r["error"]["message"], "execution reverted");
    EXPECT_EQ(r["error"]["data"], "0xdeadbeef");
    // Out of gas is not a revert.
    EXPECT_EQ(error_code("eth_call", {{{"to", contract.hex()}, {"data", input}, {"gas", "0x5300"}}}), -32000);
    // Value beyond the sender's balance cannot start.
    EXPECT_EQ(error_code("eth_call", {{{"to", bob.hex()}, {"value", "0xffffffffffffffffff"}}}), -32000);
    // Gas above the block limit is capped, not refused.
    EXPECT_EQ(result("eth_call", {{{"to", contract.hex()}, {"data", input}, {"gas", "0xffffffffffff"}}}), input);
    // "input" and "data" may both be given only when equal.
    EXPECT_EQ(error_code("eth_call", {{{"to", contract.hex()}, {"data", input}, {"input", "0x01"}}}), -32602);
}

TEST_F(RpcChainTest, EstimateGasFindsTheMinimum) {
    EXPECT_EQ(result("eth_estimateGas", {{{"from", alice.address().hex()}, {"to", bob.hex()}, {"value", "0x1"}}}),
              "0x5208");
    const std::string input = to_hex_0x(to_be_bytes(uint256{0x77}));
    const json est =
        result("eth_estimateGas", {{{"from", alice.address().hex()}, {"to", contract.hex()}, {"data", input}}});
    const uint64_t gas = parse_uint256(est.get<std::string>())->w[0];
    EXPECT_GT(gas, 21000u + 5000u);  // EIP-2929/2200: a cold SSTORE of a non-zero slot costs 2,100 + 2,900
    EXPECT_TRUE(rpc("eth_call", {{{"to", contract.hex()}, {"data", input}, {"gas", q(gas)}}}).contains("result"));
    EXPECT_EQ(error_code("eth_call", {{{"to", contract.hex()}, {"data", input}, {"gas", q(gas - 1)}}}), -32000);
    const json r = rpc("eth_estimateGas", {{{"to", contract.hex()}}});
    ASSERT_TRUE(r.contains("error"));
    EXPECT_EQ(r["error"]["code"], 3);
    EXPECT_EQ(r["error"]["data"], "0xdeadbeef");
}

TEST_F(RpcChainTest, SendRawTransactionRejectsBadInput) {
    Transaction wrong_chain = signed_tx(TxType::kDynamicFee, 5, bob, 1, {}, 21000);
    wrong_chain.chain_id = 1;
    ASSERT_TRUE(sign_transaction(wrong_chain, alice).has_value());
    const json r = rpc("eth_sendRawTransaction", {to_hex_0x(encode_transaction(wrong_chain))});
    EXPECT_EQ(r["error"]["code"], -32000);
    EXPECT_NE(r["error"]["message"].get<std::string>().find("chain id"), std::string::npos);

    Transaction unprotected;
    unprotected.nonce = 5;
    unprotected.gas_limit = 21000;
    unprotected.to = bob;
    ASSERT_TRUE(sign_transaction(unprotected, alice).has_value());
    EXPECT_EQ(error_code("eth_sendRawTransaction", {to_hex_0x(encode_transaction(unprotected))}), -32000);

    Transaction bad_sig = signed_tx(TxType::kDynamicFee, 5, bob, 1, {}, 21000);
    bad_sig.r = uint256{};
    EXPECT_EQ(error_code("eth_sendRawTransaction", {to_hex_0x(encode_transaction(bad_sig))}), -32000);
    EXPECT_EQ(error_code("eth_sendRawTransaction", {"0x02c0ffee"}), -32000);
    EXPECT_EQ(error_code("eth_sendRawTransaction", {"not hex"}), -32602);

    submitter.reject = true;
    const json rej = rpc("eth_sendRawTransaction",
                         {to_hex_0x(encode_transaction(signed_tx(TxType::kDynamicFee, 5, bob, 1, {}, 21000)))});
    EXPECT_EQ(rej["error"]["code"], -32000);
    EXPECT_EQ(rej["error"]["message"], "nonce too low");
    EXPECT_TRUE(submitter.txs.empty());

    Dispatcher no_pool(*chain, nullptr);
    const json np = json::parse(no_pool.handle(
        json{{"jsonrpc", "2.0"},
             {"id", 1},
             {"method", "eth_sendRawTransaction"},
             {"params", {to_hex_0x(encode_transaction(signed_tx(TxType::kDynamicFee, 5, bob, 1, {}, 21000)))}}}
            .dump()));
    EXPECT_EQ(np["error"]["code"], -32000);
}

TEST_F(RpcChainTest, GetLogsFiltersByRangeAddressAndTopics) {
    const std::string aa = topic_aa().hex();
    const std::string other = Hash{}.hex();
    auto logs = [&](json filter) { return result("eth_getLogs", {std::move(filter)}); };
    EXPECT_EQ(logs({{"fromBlock", "earliest"}, {"toBlock", "latest"}}).size(), 1u);
    EXPECT_EQ(logs({{"fromBlock", "0x0"}, {"toBlock", "0x2"}}).size(), 0u);
    EXPECT_EQ(logs(json::object()).size(), 1u);  // latest..latest is block 3
    EXPECT_EQ(logs({{"fromBlock", "0x0"}, {"address", contract.hex()}}).size(), 1u);
    EXPECT_EQ(logs({{"fromBlock", "0x0"}, {"address", {bob.hex(), contract.hex()}}}).size(), 1u);
    EXPECT_EQ(logs({{"fromBlock", "0x0"}, {"address", bob.hex()}}).size(), 0u);
    EXPECT_EQ(logs({{"fromBlock", "0x0"}, {"topics", {aa}}}).size(), 1u);
    EXPECT_EQ(logs({{"fromBlock", "0x0"}, {"topics", {nullptr}}}).size(), 1u);
    EXPECT_EQ(logs({{"fromBlock", "0x0"}, {"topics", json::array({json::array({other, aa})})}}).size(), 1u);
    EXPECT_EQ(logs({{"fromBlock", "0x0"}, {"topics", {other}}}).size(), 0u);
    EXPECT_EQ(logs({{"fromBlock", "0x0"}, {"topics", {aa, nullptr}}}).size(), 0u) << "more positions than topics";
    EXPECT_EQ(logs({{"blockHash", blocks[2].hash().hex()}}).size(), 1u);
    const json l = logs({{"fromBlock", "0x3"}})[0];
    EXPECT_EQ(l["transactionHash"], hash_hex(store_tx));
    EXPECT_EQ(l["logIndex"], "0x0");

    EXPECT_EQ(error_code("eth_getLogs", {{{"fromBlock", "0x2"}, {"toBlock", "0x1"}}}), -32602);
    EXPECT_EQ(error_code("eth_getLogs", {{{"blockHash", blocks[2].hash().hex()}, {"fromBlock", "0x1"}}}), -32602);
    EXPECT_EQ(error_code("eth_getLogs", {{{"topics", {aa, aa, aa, aa, aa}}}}), -32602);
    DispatcherOptions narrow;
    narrow.max_log_block_range = 2;
    Dispatcher capped(*chain, nullptr, narrow);
    const json c = json::parse(capped.handle(
        json{{"jsonrpc", "2.0"}, {"id", 1}, {"method", "eth_getLogs"}, {"params", {{{"fromBlock", "0x0"}}}}}.dump()));
    EXPECT_EQ(c["error"]["code"], -32005);
}

TEST_F(RpcChainTest, FeeHistoryShape) {
    const json f = result("eth_feeHistory", {"0x2", "latest", {25, 75}});
    EXPECT_EQ(f["oldestBlock"], "0x2");
    EXPECT_EQ(f["baseFeePerGas"], json::array({"0x0", "0x0", "0x0"}));
    ASSERT_EQ(f["gasUsedRatio"].size(), 2u);
    EXPECT_GT(f["gasUsedRatio"][1].get<double>(), 0.0);
    EXPECT_EQ(f["reward"], json::array({{"0x0", "0x0"}, {"0x0", "0x0"}}));
    const json all = result("eth_feeHistory", {10, "0x1"});
    EXPECT_EQ(all["oldestBlock"], "0x0");
    EXPECT_EQ(all["gasUsedRatio"].size(), 2u);
    EXPECT_FALSE(all.contains("reward"));
    EXPECT_EQ(error_code("eth_feeHistory", {"0x1", "latest", {75, 25}}), -32602);
}

TEST_F(RpcChainTest, ProtocolErrorsGetTheirCodes) {
    json r = json::parse(dispatcher->handle("{not json"));
    EXPECT_EQ(r["error"]["code"], -32700);
    EXPECT_TRUE(r["id"].is_null());
    r = json::parse(dispatcher->handle(R"({"id":7,"method":"eth_chainId"})"));
    EXPECT_EQ(r["error"]["code"], -32600) << "missing jsonrpc";
    EXPECT_EQ(r["id"], 7);
    r = json::parse(dispatcher->handle(R"({"jsonrpc":"2.0","id":7,"method":5})"));
    EXPECT_EQ(r["error"]["code"], -32600);
    r = json::parse(dispatcher->handle(R"("just a string")"));
    EXPECT_EQ(r["error"]["code"], -32600);
    r = json::parse(dispatcher->handle(R"({"jsonrpc":"2.0","id":{"a":1},"method":"eth_chainId"})"));
    EXPECT_EQ(r["error"]["code"], -32600);
    r = json::parse(dispatcher->handle(R"([])"));
    EXPECT_EQ(r["error"]["code"], -32600);
    EXPECT_EQ(error_code("eth_noSuchMethod"), -32601);
    EXPECT_EQ(error_code("eth_getBalance", {"0x1234"}), -32602) << "short address";
    EXPECT_EQ(error_code("eth_getBalance", {bob.hex(), "latest", "extra"}), -32602);
    EXPECT_EQ(error_code("eth_getBlockByNumber", {"0x01", false}), -32602) << "leading zero";
    EXPECT_EQ(error_code("eth_getBlockByNumber", {"0x1", "yes"}), -32602);
    EXPECT_EQ(error_code("eth_getBlockByNumber"), -32602);
    r = json::parse(dispatcher->handle(R"({"jsonrpc":"2.0","id":"abc","method":"eth_chainId","params":{"x":1}})"));
    EXPECT_EQ(r["error"]["code"], -32602);
    EXPECT_EQ(r["id"], "abc");
}

TEST_F(RpcChainTest, BatchesAndNotifications) {
    const std::string batch = R"([
        {"jsonrpc":"2.0","id":1,"method":"eth_chainId"},
        {"jsonrpc":"2.0","method":"eth_chainId"},
        {"jsonrpc":"2.0","id":"two","method":"eth_nope"},
        42,
        {"jsonrpc":"2.0","id":3,"method":"eth_blockNumber","params":[]}
    ])";
    const json r = json::parse(dispatcher->handle(batch));
    ASSERT_TRUE(r.is_array());
    ASSERT_EQ(r.size(), 4u) << "the notification gets no answer";
    EXPECT_EQ(r[0]["id"], 1);
    EXPECT_EQ(r[0]["result"], "0x539");
    EXPECT_EQ(r[1]["id"], "two");
    EXPECT_EQ(r[1]["error"]["code"], -32601);
    EXPECT_EQ(r[2]["error"]["code"], -32600);
    EXPECT_EQ(r[3]["result"], "0x3");
    EXPECT_EQ(dispatcher->handle(R"({"jsonrpc":"2.0","method":"eth_chainId"})"), "");
    EXPECT_EQ(dispatcher->handle(R"([{"jsonrpc":"2.0","method":"eth_chainId"}])"), "");

    DispatcherOptions small;
    small.max_batch = 2;
    Dispatcher capped(*chain, nullptr, small);
    const json c = json::parse(capped.handle(R"([{"jsonrpc":"2.0","id":1,"method":"eth_chainId"},
        {"jsonrpc":"2.0","id":2,"method":"eth_chainId"},{"jsonrpc":"2.0","id":3,"method":"eth_chainId"}])"));
    EXPECT_EQ(c["error"]["code"], -32600);
}

TEST_F(RpcChainTest, GarbageNeverThrows) {
    for (const char* body : {"", "null", "[null]", "[[]]",
                             "{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"eth_call\","
                             "\"params\":[{\"to\":[1,2]}]}",
                             "{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"eth_getLogs\",\"params\":[{\"topics\":"
                             "[[1]]}]}",
                             "{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"eth_feeHistory\",\"params\":[-1,true]}"}) {
        const std::string out = dispatcher->handle(body);
        const json r = json::parse(out);
        EXPECT_TRUE(r.is_array() || r.contains("error")) << body << " -> " << out;
    }
}

TEST_F(RpcChainTest, DeeplyNestedInputIsAnErrorNotACrash) {
    const std::string deep = std::string(200000, '[') + std::string(200000, ']');
    const json r = json::parse(dispatcher->handle(deep));
    ASSERT_TRUE(r.is_array());
    EXPECT_EQ(r[0]["error"]["code"], -32600);
}

TEST_F(RpcChainTest, PeerCountDefaultsToZeroAndHandleIsThreadSafe) {
    Dispatcher plain(*chain, nullptr);
    const std::string req = R"({"jsonrpc":"2.0","id":1,"method":"net_peerCount"})";
    EXPECT_EQ(json::parse(plain.handle(req))["result"], "0x0");
    std::vector<std::thread> threads;
    std::atomic<int> ok{0};
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&] {
            for (int i = 0; i < 25; ++i) {
                const json r = json::parse(dispatcher->handle(json{
                    {"jsonrpc", "2.0"}, {"id", i}, {"method", "eth_getBlockByNumber"}, {"params", {"latest", true}}}
                                                                  .dump()));
                if (r["result"]["number"] == "0x3" && r["id"] == i) ++ok;
            }
        });
    for (auto& th : threads) th.join();
    EXPECT_EQ(ok.load(), 100);
}

}  // namespace
}  // namespace swarm::chain::rpc::testing
