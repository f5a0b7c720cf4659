#pragma once
/// A loopback test network of real swarm-node processes: keys, a genesis file, nodes started and stopped by
/// index on ephemeral ports, JSON-RPC calls and signed transfers. Every process is stopped by the destructor.
///
/// Blocks: genesis period 0 and `--block-interval-ms` (default 300 ms) for sub-second wall-clock blocks.

#include <gtest/gtest.h>
#include <httplib.h>

#include <algorithm>
#include <ctime>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "chain/types/transaction.hpp"
#include "tests/support/process.hpp"
#include "vm/base/bytes.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::test {

using nlohmann::json;

inline constexpr uint64_t kChainId = 1337;

/// One JSON-RPC call; returns the whole response object (null on transport errors).
inline json rpc_raw(uint16_t port, const std::string& method, json params) {
    httplib::Client client("127.0.0.1", port);
    client.set_connection_timeout(2);
    client.set_read_timeout(10);
    json req = {{"jsonrpc", "2.0"}, {"id", 1}, {"method", method}, {"params", std::move(params)}};
    auto res = client.Post("/", req.dump(), "application/json");
    if (!res || res->status != 200) return nullptr;
    json j = json::parse(res->body, nullptr, false);
    if (j.is_discarded()) return nullptr;
    return j;
}

/// The "result" of a call (null on transport or JSON-RPC errors).
inline json rpc(uint16_t port, const std::string& method, json params) {
    json j = rpc_raw(port, method, std::move(params));
    if (!j.is_object() || !j.contains("result")) return nullptr;
    return j["result"];
}

inline uint64_t quantity(const json& j) {
    return j.is_string() ? std::stoull(j.get<std::string>(), nullptr, 16) : UINT64_MAX;
}

inline std::string hex_quantity(uint64_t v) {
    std::ostringstream s;
    s << "0x" << std::hex << v;
    return s.str();
}

inline PrivateKey key_from_index(uint8_t domain, uint8_t i) {
    bytes secret(32, 0);
    secret[0] = domain;
    secret[31] = static_cast<uint8_t>(i + 1);
    return *PrivateKey::from_bytes(secret);
}

/// A signed EIP-1559 transfer of `value` wei from `from` (nonce given) to `to`.
inline chain::Transaction transfer(const PrivateKey& from, uint64_t nonce, const Address& to, uint64_t value) {
    chain::Transaction tx;
    tx.type = chain::TxType::kDynamicFee;
    tx.chain_id = kChainId;
    tx.nonce = nonce;
    tx.max_priority_fee_per_gas = 0;
    tx.max_fee_per_gas = 1'000'000'000;
    tx.gas_limit = 21'000;
    tx.to = to;
    tx.value = value;
    if (!chain::sign_transaction(tx, from)) throw std::runtime_error("signing failed");
    return tx;
}

struct DevnetOptions {
    size_t signers = 3;
    size_t senders = 4;
    uint64_t period_s = 0;
    uint64_t interval_ms = 300;
    /// 0 = now.
    uint64_t genesis_timestamp = 0;
};

class Devnet {
  public:
    explicit Devnet(DevnetOptions o = {}) : o_(o) {
        json genesis = {
            {"config",
             {{"chainId", kChainId}, {"clique", {{"period", o.period_s}, {"epoch", 30000}}}, {"baseFeePerGas", 0}}},
            {"timestamp", o.genesis_timestamp ? o.genesis_timestamp : static_cast<uint64_t>(std::time(nullptr))},
            {"gasLimit", 30000000},
            {"signers", json::array()},
            {"alloc", json::object()}};
        for (size_t i = 0; i < o.signers; ++i) {
            signer_keys.push_back(key_from_index(0x51, static_cast<uint8_t>(i)));
            genesis["signers"].push_back(signer_keys.back().address().hex());
            std::ofstream(key_path(i)) << to_hex_0x(bytes(signer_keys.back().secret().data(), 32)) << "\n";
        }
        for (size_t i = 0; i < o.senders; ++i) {
            sender_keys.push_back(key_from_index(0x5e, static_cast<uint8_t>(i)));
            genesis["alloc"][sender_keys.back().address().hex()] = {{"balance", "0x3635c9adc5dea00000"}};
        }
        genesis_json = genesis;
        std::ofstream(genesis_path()) << genesis.dump(2);
    }
    ~Devnet() {
        // Stop all at once (SIGTERM to each first) so that the shutdown does not take N timeouts.
        for (auto& p : procs_)
            if (p) p->request_stop();
        for (auto& p : procs_)
            if (p) p->terminate(std::chrono::seconds(5));
        procs_.clear();
    }
    Devnet(const Devnet&) = delete;
    Devnet& operator=(const Devnet&) = delete;

    fs::path genesis_path() const { return dir.path() / "genesis.json"; }
    fs::path key_path(size_t i) const { return dir.path() / ("key" + std::to_string(i)); }
    fs::path datadir(size_t i) const { return dir.path() / ("data" + std::to_string(i)); }
    fs::path log_path(size_t i) const { return dir.path() / ("node" + std::to_string(i) + ".log"); }

    /// Starts node i (a signer with key i when i < signers) dialing `peers` (node indices that run now).
    /// Returns false (with the log) when it does not print its ports in time.
    ::testing::AssertionResult start(size_t i, const std::vector<size_t>& peers, std::vector<std::string> extra = {}) {
        if (procs_.size() <= i) {
            procs_.resize(i + 1);
            rpc_ports_.resize(i + 1);
            p2p_ports_.resize(i + 1);
        }
        std::vector<std::string> args = {
            SWARM_NODE_BINARY, "--datadir", datadir(i).string(), "--genesis", genesis_path().string(),
            "--p2p-port",      "0",         "--rpc-port",        "0",         "--admin-rpc",
            "--log-level",     "debug"};
        if (o_.interval_ms > 0) args.insert(args.end(), {"--block-interval-ms", std::to_string(o_.interval_ms)});
        if (i < o_.signers) args.insert(args.end(), {"--key", key_path(i).string()});
        std::string list;
        for (size_t p : peers) {
            if (p == i || p >= p2p_ports_.size() || p2p_ports_[p] == 0) continue;
            if (!list.empty()) list += ",";
            list += "127.0.0.1:" + std::to_string(p2p_ports_[p]);
        }
        if (!list.empty()) args.insert(args.end(), {"--peers", list});
        args.insert(args.end(), extra.begin(), extra.end());
        procs_[i] = std::make_unique<Process>(args, log_path(i), StderrMode::kAppend);
        auto deadline = after(std::chrono::seconds(15));
        auto rpc_line = procs_[i]->wait_line("rpc 127.0.0.1:", deadline);
        auto p2p_line = procs_[i]->wait_line("p2p 127.0.0.1:", deadline);
        if (!rpc_line || !p2p_line)
            return ::testing::AssertionFailure() << "node " << i << " did not start:\n" << procs_[i]->stderr_text();
        rpc_ports_[i] = static_cast<uint16_t>(std::stoul(*rpc_line));
        p2p_ports_[i] = static_cast<uint16_t>(std::stoul(*p2p_line));
        return ::testing::AssertionSuccess();
    }
    /// SIGTERM (clean stop); returns the exit code.
    int stop(size_t i) {
        int code = procs_[i] ? procs_[i]->terminate(std::chrono::seconds(10)) : 0;
        p2p_ports_[i] = 0;
        return code;
    }
    /// SIGKILL (crash).
    void kill(size_t i) {
        if (procs_[i]) procs_[i]->kill_hard();
        p2p_ports_[i] = 0;
    }
    bool running(size_t i) { return i < procs_.size() && procs_[i] && procs_[i]->running(); }

    uint16_t rpc_port(size_t i) const { return rpc_ports_[i]; }
    uint16_t p2p_port(size_t i) const { return p2p_ports_[i]; }
    std::string p2p_address(size_t i) const { return "127.0.0.1:" + std::to_string(p2p_ports_[i]); }

    json call(size_t i, const std::string& method, json params = json::array()) {
        return rpc(rpc_ports_[i], method, std::move(params));
    }
    /// eth_blockNumber (UINT64_MAX when the node does not answer).
    uint64_t head(size_t i) { return quantity(call(i, "eth_blockNumber")); }
    json block(size_t i, uint64_t n, bool full = false) {
        return call(i, "eth_getBlockByNumber", {hex_quantity(n), full});
    }
    std::string block_hash(size_t i, uint64_t n) {
        json b = block(i, n);
        return b.is_object() ? b["hash"].get<std::string>() : std::string();
    }
    size_t peer_count(size_t i) { return static_cast<size_t>(quantity(call(i, "net_peerCount"))); }

    /// Sends a signed transaction through node i; returns its hash, or "" (with the error in `error`).
    std::string send(size_t i, const chain::Transaction& tx, std::string* error = nullptr) {
        json r = rpc_raw(rpc_ports_[i], "eth_sendRawTransaction", {to_hex_0x(chain::encode_transaction(tx))});
        if (r.is_object() && r.contains("result") && r["result"].is_string()) return r["result"].get<std::string>();
        if (error) *error = r.dump();
        return "";
    }

    /// Waits until every node in `nodes` has a head >= `min_head` and they all hold the same block at the
    /// lowest of their heads minus `margin`. Returns that block number, or nullopt at the deadline.
    std::optional<uint64_t> wait_agreement(const std::vector<size_t>& nodes, uint64_t min_head,
                                           Clock::time_point deadline, uint64_t margin = 1) {
        std::optional<uint64_t> agreed;
        eventually(
            [&] {
                uint64_t low = UINT64_MAX;
                for (size_t i : nodes) low = std::min(low, head(i));
                if (low == UINT64_MAX || low < min_head || low < margin) return false;
                const uint64_t n = low - margin;
                const std::string h = block_hash(nodes[0], n);
                if (h.empty()) return false;
                for (size_t i : nodes)
                    if (block_hash(i, n) != h) return false;
                agreed = n;
                return true;
            },
            deadline, std::chrono::milliseconds(150));
        return agreed;
    }

    /// Every transaction hash in canonical blocks 1..n of node i, in chain order.
    std::vector<std::string> tx_hashes(size_t i, uint64_t n) {
        std::vector<std::string> out;
        for (uint64_t b = 1; b <= n; ++b) {
            json blk = block(i, b);
            if (!blk.is_object()) continue;
            for (const auto& t : blk["transactions"]) out.push_back(t.get<std::string>());
        }
        return out;
    }

    std::string log(size_t i) const {
        std::ifstream in(log_path(i));
        return std::string(std::istreambuf_iterator<char>(in), {});
    }
    /// Size in bytes of node i's log now (an offset for log_contains).
    size_t log_size(size_t i) const {
        std::error_code ec;
        auto n = fs::file_size(log_path(i), ec);
        return ec ? 0 : static_cast<size_t>(n);
    }
    /// True when node i's log, from byte `from` on, contains `text`.
    bool log_contains(size_t i, const std::string& text, size_t from = 0) const {
        std::string l = log(i);
        return from <= l.size() && l.find(text, from) != std::string::npos;
    }
    std::string logs() const {
        std::string all;
        for (size_t i = 0; i < procs_.size(); ++i) {
            std::string l = log(i);
            // Only the tail: the full debug logs are long.
            if (l.size() > 6000) l = "...\n" + l.substr(l.size() - 6000);
            all += "--- node " + std::to_string(i) + "\n" + l;
        }
        return all;
    }

    TempDir dir;
    std::vector<PrivateKey> signer_keys;
    std::vector<PrivateKey> sender_keys;
    json genesis_json;

  private:
    DevnetOptions o_;
    std::vector<std::unique_ptr<Process>> procs_;
    std::vector<uint16_t> rpc_ports_, p2p_ports_;
};

/// Checks that every hash in `sent` occurs exactly once in `included` and nothing else does.
inline ::testing::AssertionResult included_exactly_once(const std::vector<std::string>& sent,
                                                        const std::vector<std::string>& included) {
    std::map<std::string, size_t> count;
    for (const auto& h : included) ++count[h];
    std::set<std::string> expected(sent.begin(), sent.end());
    for (const auto& h : sent)
        if (count[h] != 1)
            return ::testing::AssertionFailure() << "transaction " << h << " included " << count[h] << " times";
    for (const auto& [h, c] : count)
        if (!expected.contains(h)) return ::testing::AssertionFailure() << "unexpected transaction " << h;
    return ::testing::AssertionSuccess();
}

}  // namespace swarm::test
