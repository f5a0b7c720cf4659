// Three swarm-node processes (3 Clique signers, 1 s period) on ephemeral loopback ports: a transfer sent by
// eth_sendRawTransaction to one node ends up in the same canonical block on all three, then SIGTERM stops each
// node with exit code 0. Every process started is stopped on every path (Process's destructor).
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "chain/types/transaction.hpp"
#include "tests/support/process.hpp"
#include "vm/base/bytes.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::chain {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

using test::Process;
using test::TempDir;

/// One JSON-RPC call; returns the "result" (null on transport errors or JSON-RPC errors).
json rpc(uint16_t port, const std::string& method, json params) {
    httplib::Client client("127.0.0.1", port);
    client.set_connection_timeout(2);
    client.set_read_timeout(5);
    json req = {{"jsonrpc", "2.0"}, {"id", 1}, {"method", method}, {"params", std::move(params)}};
    auto res = client.Post("/", req.dump(), "application/json");
    if (!res || res->status != 200) return nullptr;
    json j = json::parse(res->body, nullptr, false);
    if (j.is_discarded() || !j.contains("result")) return nullptr;
    return j["result"];
}

uint64_t quantity(const json& j) { return j.is_string() ? std::stoull(j.get<std::string>(), nullptr, 16) : 0; }

PrivateKey key_from_byte(uint8_t b) {
    bytes secret(32, b);
    return *PrivateKey::from_bytes(secret);
}

TEST(NodeIntegrationTest, ThreeSignersSealAndAgreeOnATransfer) {
    TempDir dir("swarm-node-test");
    const std::vector<uint8_t> signer_bytes = {0x11, 0x22, 0x33};
    const PrivateKey alice = key_from_byte(0xa1);
    const Address bob = key_from_byte(0xb0).address();

    json genesis = {{"config", {{"chainId", 1337}, {"clique", {{"period", 1}, {"epoch", 30000}}}, {"baseFeePerGas", 0}}},
                    {"timestamp", static_cast<uint64_t>(std::time(nullptr))},
                    {"gasLimit", 30000000},
                    {"signers", json::array()},
                    {"alloc", json::object()}};
    for (size_t i = 0; i < signer_bytes.size(); ++i) {
        PrivateKey k = key_from_byte(signer_bytes[i]);
        genesis["signers"].push_back(k.address().hex());
        genesis["alloc"][k.address().hex()] = {{"balance", "1000000000000000000000"}};
        // Both key-file formats of chain/node/README.md: JSON for the first node, bare hex for the others.
        std::ofstream key(dir.path() / ("key" + std::to_string(i)));
        std::string hex = to_hex_0x(bytes(32, signer_bytes[i]));
        if (i == 0) key << json{{"privateKey", hex}}.dump() << "\n";
        else key << hex << "\n";
    }
    genesis["alloc"][alice.address().hex()] = {{"balance", "0x3635c9adc5dea00000"}};
    std::ofstream(dir.path() / "genesis.json") << genesis.dump(2);

    std::vector<std::unique_ptr<Process>> nodes;
    std::vector<uint16_t> rpc_ports, p2p_ports;
    std::string peers;
    for (size_t i = 0; i < 3; ++i) {
        std::vector<std::string> args = {SWARM_NODE_BINARY,
                                         "--datadir", (dir.path() / ("data" + std::to_string(i))).string(),
                                         "--genesis", (dir.path() / "genesis.json").string(),
                                         "--key", (dir.path() / ("key" + std::to_string(i))).string(),
                                         "--p2p-port", "0", "--rpc-port", "0"};
        if (!peers.empty()) args.insert(args.end(), {"--peers", peers});
        nodes.push_back(std::make_unique<Process>(args, dir.path() / ("node" + std::to_string(i) + ".log")));
        auto deadline = Clock::now() + std::chrono::seconds(15);
        auto rpc_line = nodes.back()->wait_line("rpc 127.0.0.1:", deadline);
        auto p2p_line = nodes.back()->wait_line("p2p 127.0.0.1:", deadline);
        ASSERT_TRUE(rpc_line && p2p_line) << "node " << i << " did not start:\n" << nodes.back()->stderr_text();
        rpc_ports.push_back(static_cast<uint16_t>(std::stoul(*rpc_line)));
        p2p_ports.push_back(static_cast<uint16_t>(std::stoul(*p2p_line)));
        if (!peers.empty()) peers.append(",");
        peers.append("127.0.0.1:").append(*p2p_line);
    }
    auto dump_logs = [&] {
        std::string all;
        for (size_t i = 0; i < nodes.size(); ++i)
            all.append("--- node ").append(std::to_string(i)).append("\n").append(nodes[i]->stderr_text());
        return all;
    };

    Transaction tx;
    tx.type = TxType::kDynamicFee;
    tx.chain_id = 1337;
    tx.nonce = 0;
    tx.max_priority_fee_per_gas = 0;
    tx.max_fee_per_gas = 1'000'000'000;
    tx.gas_limit = 21'000;
    tx.to = bob;
    tx.value = 1000;
    ASSERT_TRUE(sign_transaction(tx, alice));
    const std::string tx_hash = transaction_hash(tx).hex();
    json sent = rpc(rpc_ports[1], "eth_sendRawTransaction", {to_hex_0x(encode_transaction(tx))});
    ASSERT_EQ(sent, json(tx_hash)) << dump_logs();

    const auto start = Clock::now();
    const auto deadline = start + std::chrono::seconds(60);
    bool agreed = false;
    uint64_t tx_block = 0;
    std::vector<uint64_t> heads(3);
    while (!agreed && Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        std::vector<json> receipts;
        for (size_t i = 0; i < 3; ++i) {
            heads[i] = quantity(rpc(rpc_ports[i], "eth_blockNumber", json::array()));
            receipts.push_back(rpc(rpc_ports[i], "eth_getTransactionReceipt", {tx_hash}));
        }
        if (*std::min_element(heads.begin(), heads.end()) < 5) continue;
        if (std::any_of(receipts.begin(), receipts.end(), [](const json& r) { return !r.is_object(); })) continue;
        tx_block = quantity(receipts[0]["blockNumber"]);
        bool same = true;
        for (size_t i = 0; i < 3; ++i) {
            json b = rpc(rpc_ports[i], "eth_getBlockByNumber", {receipts[i]["blockNumber"], false});
            json b0 = rpc(rpc_ports[0], "eth_getBlockByNumber", {receipts[0]["blockNumber"], false});
            same = same && b.is_object() && b0.is_object() && b["hash"] == b0["hash"] &&
                   receipts[i]["blockHash"] == receipts[0]["blockHash"] && b["hash"] == receipts[i]["blockHash"];
        }
        // The chain below the lowest head is common too: block 5 is the same block everywhere.
        json five = rpc(rpc_ports[0], "eth_getBlockByNumber", {"0x5", false});
        for (size_t i = 1; i < 3; ++i) {
            json b = rpc(rpc_ports[i], "eth_getBlockByNumber", {"0x5", false});
            same = same && five.is_object() && b.is_object() && b["hash"] == five["hash"];
        }
        if (!same) continue;
        for (size_t i = 0; i < 3; ++i) {
            EXPECT_EQ(receipts[i]["status"], "0x1") << "node " << i;
            EXPECT_EQ(receipts[i]["transactionHash"], tx_hash) << "node " << i;
            EXPECT_EQ(quantity(rpc(rpc_ports[i], "eth_getBalance", {bob.hex(), "latest"})), 1000u) << "node " << i;
        }
        agreed = true;
    }
    ASSERT_TRUE(agreed) << "heads " << heads[0] << " " << heads[1] << " " << heads[2] << "\n" << dump_logs();
    EXPECT_GE(tx_block, 1u);
    std::cout << "agreed on block " << tx_block << " with heads " << heads[0] << "/" << heads[1] << "/" << heads[2]
              << " after " << std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start).count()
              << " ms\n";

    for (size_t i = 0; i < 3; ++i)
        EXPECT_EQ(nodes[i]->terminate(std::chrono::seconds(10)), 0) << "node " << i << "\n" << nodes[i]->stderr_text();
}

}  // namespace
}  // namespace swarm::chain
