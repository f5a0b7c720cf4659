// `ledger` against a real swarm run: three swarm-node processes (3 Clique signers, 1 s period) on ephemeral
// loopback ports; a contract deployment, contract calls and transfers sent by eth_sendRawTransaction; `ledger`
// reads a running node (its datadir read-only, and over --rpc); after SIGTERM, verify and replay pass on every
// datadir, diff finds every pair the same chain, and stats sees every signer. Every process started is stopped
// on every path (Process's destructor).
#include <gtest/gtest.h>
#include <httplib.h>
#include <leveldb/db.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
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

#include "chain/execution/host.hpp"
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

/// Runs the ledger binary to completion (bounded: the process is killed after 60 s); stdout and exit code.
struct LedgerRun {
    int code = -1;
    std::string out;
    std::string err;
};

LedgerRun ledger(const fs::path& dir, std::vector<std::string> args) {
    static int counter = 0;
    const fs::path err_file = dir / ("ledger-" + std::to_string(counter++) + ".err");
    args.insert(args.begin(), SWARM_LEDGER_BINARY);
    Process p(args, err_file);
    LedgerRun r;
    // Read all of stdout (the line reader collects whole lines until EOF).
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (auto line = p.wait_line("", deadline)) r.out += *line + "\n";
    // End of output: it is exiting by itself; SIGTERM only if it does not.
    auto code = p.wait_exit(deadline);
    r.code = code ? *code : p.terminate(std::chrono::seconds(10));
    r.err = p.stderr_text();
    return r;
}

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

uint64_t quantity(const json& j) {
    return j.is_string() ? std::stoull(j.get<std::string>(), nullptr, 16) : 0;
}

PrivateKey key_from_byte(uint8_t b) {
    bytes secret(32, b);
    return *PrivateKey::from_bytes(secret);
}

/// A counter: each call adds 1 to slot 1 and logs the new value (LOG1 with topic keccak("Bumped(uint256)")).
bytes counter_initcode() {
    bytes runtime = {0x60, 0x01, 0x54, 0x60, 0x01, 0x01, 0x80, 0x60, 0x01, 0x55, 0x60, 0x00, 0x52, 0x7f};
    runtime += bytes(32, 0xb0);  // any 32-byte topic
    runtime += bytes{0x60, 0x20, 0x60, 0x00, 0xa1, 0x00};
    bytes init = {0x60, static_cast<uint8_t>(runtime.size()), 0x60, 0x0c, 0x60, 0x00, 0x39,
                  0x60, static_cast<uint8_t>(runtime.size()), 0x60, 0x00, 0xf3};
    return init + runtime;
}

TEST(LedgerIntegrationTest, VerifyReplayAndDiffPassOnAFinishedThreeNodeRun) {
    TempDir dir("swarm-ledger-it");
    const std::vector<uint8_t> signer_bytes = {0x11, 0x22, 0x33};
    const PrivateKey alice = key_from_byte(0xa1);

    json genesis = {
        {"config", {{"chainId", 1337}, {"clique", {{"period", 1}, {"epoch", 30000}}}, {"baseFeePerGas", 0}}},
        {"timestamp", static_cast<uint64_t>(std::time(nullptr))},
        {"gasLimit", 30000000},
        {"signers", json::array()},
        {"alloc", json::object()},
        {"native",
         {{{"kind", "swarm:token"},
           {"address", "0x0000000000000000000000000000000000005001"},
           {"params", {{"balances", {{alice.address().hex(), "5000"}}}}}}}}};
    for (size_t i = 0; i < signer_bytes.size(); ++i) {
        PrivateKey k = key_from_byte(signer_bytes[i]);
        genesis["signers"].push_back(k.address().hex());
        std::ofstream(dir.path() / ("key" + std::to_string(i))) << to_hex_0x(bytes(32, signer_bytes[i])) << "\n";
    }
    genesis["alloc"][alice.address().hex()] = {{"balance", "0x3635c9adc5dea00000"}};
    const fs::path genesis_file = dir.path() / "genesis.json";
    std::ofstream(genesis_file) << genesis.dump(2);

    std::vector<std::unique_ptr<Process>> nodes;
    std::vector<uint16_t> rpc_ports;
    std::vector<std::string> datadirs;
    std::string peers;
    for (size_t i = 0; i < 3; ++i) {
        datadirs.push_back((dir.path() / ("data" + std::to_string(i))).string());
        std::vector<std::string> args = {SWARM_NODE_BINARY,
                                         "--datadir",
                                         datadirs.back(),
                                         "--genesis",
                                         genesis_file.string(),
                                         "--key",
                                         (dir.path() / ("key" + std::to_string(i))).string(),
                                         "--p2p-port",
                                         "0",
                                         "--rpc-port",
                                         "0"};
        if (!peers.empty()) args.insert(args.end(), {"--peers", peers});
        nodes.push_back(std::make_unique<Process>(args, dir.path() / ("node" + std::to_string(i) + ".log")));
        auto deadline = Clock::now() + std::chrono::seconds(15);
        auto rpc_line = nodes.back()->wait_line("rpc 127.0.0.1:", deadline);
        auto p2p_line = nodes.back()->wait_line("p2p 127.0.0.1:", deadline);
        ASSERT_TRUE(rpc_line && p2p_line) << "node " << i << " did not start:\n" << nodes.back()->stderr_text();
        rpc_ports.push_back(static_cast<uint16_t>(std::stoul(*rpc_line)));
        if (!peers.empty()) peers.append(",");
        peers.append("127.0.0.1:").append(*p2p_line);
    }
    auto dump_logs = [&] {
        std::string all;
        for (size_t i = 0; i < nodes.size(); ++i)
            all.append("--- node ").append(std::to_string(i)).append("\n").append(nodes[i]->stderr_text());
        return all;
    };

    // A deployment, three calls of it and three transfers, to different nodes.
    auto make = [&](uint64_t nonce, std::optional<Address> to, bytes data, uint64_t value, uint64_t gas) {
        Transaction tx;
        tx.type = TxType::kDynamicFee;
        tx.chain_id = 1337;
        tx.nonce = nonce;
        tx.max_fee_per_gas = 1'000'000'000;
        tx.gas_limit = gas;
        tx.to = to;
        tx.value = value;
        tx.data = std::move(data);
        EXPECT_TRUE(sign_transaction(tx, alice));
        return tx;
    };
    const Address contract = create_address(alice.address(), 0);
    uint64_t call_block = 0, call_index = 0;
    Hash call_block_hash;
    std::string call_hash;
    {
        std::vector<Transaction> txs = {make(0, std::nullopt, counter_initcode(), 0, 200000)};
        Address bob;
        bob.bytes[19] = 0xb0;
        for (uint64_t k = 1; k <= 6; ++k)
            txs.push_back(k <= 3 ? make(k, contract, {}, 0, 100000) : make(k, bob, {}, 1000 * k, 21000));
        std::vector<std::string> hashes;
        for (size_t k = 0; k < txs.size(); ++k) {
            json sent = rpc(rpc_ports[k % 3], "eth_sendRawTransaction", {to_hex_0x(encode_transaction(txs[k]))});
            ASSERT_EQ(sent, json(transaction_hash(txs[k]).hex())) << dump_logs();
            hashes.push_back(sent.get<std::string>());
            std::this_thread::sleep_for(std::chrono::milliseconds(300));
        }
        // Wait until every transaction is in a block on every node and the heads are past it.
        const auto deadline = Clock::now() + std::chrono::seconds(60);
        bool done = false;
        while (!done && Clock::now() < deadline) {
            std::this_thread::sleep_for(std::chrono::milliseconds(250));
            done = true;
            uint64_t last_block = 0;
            for (const auto& h : hashes) {
                json r = rpc(rpc_ports[0], "eth_getTransactionReceipt", {h});
                if (!r.is_object()) {
                    done = false;
                    break;
                }
                last_block = std::max(last_block, quantity(r["blockNumber"]));
                EXPECT_EQ(r["status"], "0x1") << h;
            }
            for (size_t i = 0; done && i < 3; ++i)
                done = quantity(rpc(rpc_ports[i], "eth_blockNumber", json::array())) >=
                       std::max<uint64_t>(last_block + 2, 9);
        }
        ASSERT_TRUE(done) << dump_logs();
        json r = rpc(rpc_ports[0], "eth_getTransactionReceipt", {hashes[1]});
        ASSERT_TRUE(r.is_object());
        call_block = quantity(r["blockNumber"]);
        call_index = quantity(r["transactionIndex"]);
        call_block_hash = *Hash::from_hex(r["blockHash"].get<std::string>());
        call_hash = hashes[1];
    }

    // Live: the running node's datadir read-only (its LOCK respected) and its JSON-RPC.
    LedgerRun live = ledger(dir.path(), {"--datadir", datadirs[0], "--json", "head"});
    ASSERT_EQ(live.code, 0) << live.err;
    EXPECT_GE(json::parse(live.out)["number"].get<uint64_t>(), 3u);
    const std::string url = "http://127.0.0.1:" + std::to_string(rpc_ports[1]);
    LedgerRun rverify = ledger(dir.path(), {"--rpc", url, "--genesis", genesis_file.string(), "verify"});
    EXPECT_EQ(rverify.code, 0) << rverify.out << rverify.err;
    LedgerRun rreplay = ledger(dir.path(), {"--rpc", url, "--genesis", genesis_file.string(), "replay"});
    EXPECT_EQ(rreplay.code, 0) << rreplay.out << rreplay.err;
    LedgerRun rstorage = ledger(dir.path(), {"--rpc", url, "--json", "storage", contract.hex(), "1"});
    ASSERT_EQ(rstorage.code, 0) << rstorage.err;
    LedgerRun lverify = ledger(dir.path(), {"--datadir", datadirs[2], "verify"});
    EXPECT_EQ(lverify.code, 0) << lverify.out << lverify.err;

    for (size_t i = 0; i < 3; ++i)
        EXPECT_EQ(nodes[i]->terminate(std::chrono::seconds(10)), 0) << "node " << i << "\n" << nodes[i]->stderr_text();

    // Finished run: every datadir verifies and replays; every pair is the same chain.
    for (size_t i = 0; i < 3; ++i) {
        LedgerRun v = ledger(dir.path(), {"--datadir", datadirs[i], "--json", "verify"});
        EXPECT_EQ(v.code, 0) << "node " << i << ": " << v.out << v.err;
        LedgerRun r = ledger(dir.path(), {"--datadir", datadirs[i], "--json", "replay"});
        EXPECT_EQ(r.code, 0) << "node " << i << ": " << r.out << r.err;
        if (r.code == 0) {
            json j = json::parse(r.out);
            EXPECT_EQ(j["ok"], true);
            EXPECT_EQ(j["transactions"], 7);
            std::cout << "node " << i << ": replayed " << j["blocks"] << " blocks, " << j["transactions"]
                      << " transactions at " << j["blocks_per_s"] << " blocks/s\n";
        }
        LedgerRun s = ledger(dir.path(), {"--datadir", datadirs[i], "--json", "storage", contract.hex(), "1"});
        ASSERT_EQ(s.code, 0) << s.err;
        EXPECT_EQ(json::parse(s.out)["decimal"], "3");  // three calls of the counter
    }
    for (size_t i = 0; i < 3; ++i)
        for (size_t j = i + 1; j < 3; ++j) {
            LedgerRun d = ledger(dir.path(), {"--json", "diff", datadirs[i], datadirs[j]});
            EXPECT_EQ(d.code, 0) << d.out << d.err;
            if (d.code == 0) {
                EXPECT_EQ(json::parse(d.out)["same_chain"], true);
            }
        }
    // Tampering a finished node's datadir: one byte of the first counter call's log in its stored receipts.
    {
        leveldb::DB* raw = nullptr;
        ASSERT_TRUE(leveldb::DB::Open(leveldb::Options(), datadirs[2], &raw).ok());
        std::unique_ptr<leveldb::DB> db(raw);
        std::string key(1, 'r');
        for (int b = 7; b >= 0; --b) key.push_back(static_cast<char>(call_block >> (8 * b)));
        key.append(reinterpret_cast<const char*>(call_block_hash.data()), 32);
        std::string value;
        ASSERT_TRUE(db->Get(leveldb::ReadOptions(), key, &value).ok());
        // The counter's log data is the 32-byte word 1 (its first call): flip its last byte to 3.
        std::string word(31, '\0');
        word.push_back('\x01');
        const size_t at = value.find(word);
        ASSERT_NE(at, std::string::npos);
        value[at + 31] = '\x03';
        ASSERT_TRUE(db->Put(leveldb::WriteOptions(), key, value).ok());
    }
    LedgerRun tv = ledger(dir.path(), {"--datadir", datadirs[2], "--json", "verify"});
    EXPECT_EQ(tv.code, 1) << tv.out << tv.err;
    if (tv.code == 1) {
        EXPECT_EQ(json::parse(tv.out)["finding"]["block"], call_block);
    }
    LedgerRun tr = ledger(dir.path(), {"--datadir", datadirs[2], "--json", "replay"});
    ASSERT_EQ(tr.code, 1) << tr.out << tr.err;
    const json finding = json::parse(tr.out)["finding"];
    EXPECT_EQ(finding["block"], call_block);
    EXPECT_EQ(finding["tx_index"], call_index);
    EXPECT_EQ(finding["tx_hash"], call_hash);
    std::cout << "tampered receipt: " << finding.dump() << "\n";

    LedgerRun st = ledger(dir.path(), {"--datadir", datadirs[0], "--json", "stats"});
    ASSERT_EQ(st.code, 0) << st.err;
    const json stats = json::parse(st.out);
    EXPECT_EQ(stats["transactions"], 7);
    EXPECT_EQ(stats["sealers"].size(), 3u);
    std::cout << "stats: " << stats.dump() << "\n";
}

}  // namespace
}  // namespace swarm::chain
