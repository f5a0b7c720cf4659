// Sustained transaction throughput of a 4-node swarm chain on loopback.
//
// Starts N real swarm-node processes (all Clique signers, full mesh, ephemeral ports), pre-signs every
// transaction before the clock starts (transfers from many senders, each sender's nonces sent to one node in
// order), submits them in JSON-RPC batches spread over the nodes at a fixed offered rate, and watches every
// node's chain. A transaction counts when the block holding it is canonical on all N nodes. Prints:
//   - sustained tx/s: transactions included / (time the last one was on all nodes - first submission);
//   - inclusion latency in block periods (submission -> on all N nodes), p50 / p99 / max;
//   - RSS per node (VmRSS from /proc) idle before the load, peak under load, and the CPU each node used.
// Exit code 0 when every transaction was included on every node in time (the --smoke run is a CTest test).

#include <httplib.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "chain/types/transaction.hpp"
#include "tests/support/process.hpp"
#include "vm/base/bytes.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0, Clock::time_point t) {
    return std::chrono::duration<double>(t - t0).count();
}

using swarm::test::Process;

/// VmRSS of a process in KiB (0 when unreadable).
uint64_t rss_kib(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6));
    return 0;
}

/// utime + stime of a process in seconds.
double cpu_seconds(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string all((std::istreambuf_iterator<char>(in)), {});
    const size_t close_paren = all.rfind(')');
    if (close_paren == std::string::npos) return 0;
    std::istringstream rest(all.substr(close_paren + 2));
    std::string field;
    uint64_t utime = 0, stime = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
        if (i == 14) utime = std::stoull(field);
        if (i == 15) stime = std::stoull(field);
    }
    return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

/// A keep-alive JSON-RPC client for one node. Not thread-safe: one per thread.
class Rpc {
  public:
    explicit Rpc(uint16_t port) : client_("127.0.0.1", port) {
        client_.set_keep_alive(true);
        client_.set_tcp_nodelay(true);
        client_.set_connection_timeout(5);
        client_.set_read_timeout(30);
        client_.set_write_timeout(30);
    }
    /// The parsed answer, or null on a transport error.
    json post(const std::string& body) {
        auto res = client_.Post("/", body, "application/json");
        if (!res || res->status != 200) return nullptr;
        json j = json::parse(res->body, nullptr, false);
        return j.is_discarded() ? json(nullptr) : j;
    }
    json call(const std::string& method, json params) {
        json j = post(json{{"jsonrpc", "2.0"}, {"id", 1}, {"method", method}, {"params", std::move(params)}}.dump());
        if (!j.is_object() || !j.contains("result")) return nullptr;
        return j["result"];
    }

  private:
    httplib::Client client_;
};

uint64_t quantity(const json& j) {
    return j.is_string() ? std::stoull(j.get<std::string>(), nullptr, 16) : 0;
}

PrivateKey key_from_index(uint32_t i, uint8_t domain) {
    bytes secret(32, 0);
    secret[0] = domain;
    // i + 1: never the zero scalar.
    for (int b = 0; b < 4; ++b) secret[31 - b] = static_cast<uint8_t>((i + 1) >> (8 * b));
    return *PrivateKey::from_bytes(secret);
}

struct Options {
    std::string node_binary = SWARM_NODE_BINARY;
    size_t nodes = 4;
    size_t senders = 256;
    double rate = 2500;
    double duration_s = 20;
    uint64_t period_s = 1;
    uint64_t gas_limit = 21000ULL * 4000;
    double idle_s = 4;
    double drain_s = 20;
    bool keep = false;
    std::string log_level = "warn";
    bool timeline = false;
};

struct PendingTx {
    Hash hash;
    size_t node = 0;
    size_t slot = 0;
};

int run(const Options& o) {
    std::string tmpl = (fs::temp_directory_path() / "swarm-bench-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    const fs::path dir = tmpl;

    // Genesis: N signers, period P, every sender funded (gas price 0 still needs no balance, but a value does).
    json genesis = {
        {"config", {{"chainId", 1337}, {"clique", {{"period", o.period_s}, {"epoch", 30000}}}, {"baseFeePerGas", 0}}},
        {"timestamp", static_cast<uint64_t>(std::time(nullptr))},
        {"gasLimit", o.gas_limit},
        {"signers", json::array()},
        {"alloc", json::object()}};
    for (size_t i = 0; i < o.nodes; ++i) {
        const PrivateKey k = key_from_index(static_cast<uint32_t>(i), 0x51);
        genesis["signers"].push_back(k.address().hex());
        std::ofstream(dir / ("key" + std::to_string(i)))
            << to_hex_0x(bytes(k.secret().data(), k.secret().size())) << "\n";
    }
    std::vector<PrivateKey> senders;
    for (size_t s = 0; s < o.senders; ++s) {
        senders.push_back(key_from_index(static_cast<uint32_t>(s), 0x5e));
        genesis["alloc"][senders.back().address().hex()] = {{"balance", "0x3635c9adc5dea00000"}};
    }
    std::ofstream(dir / "genesis.json") << genesis.dump(1);

    // Pre-sign everything: tx k is sender k % S, nonce k / S; sender s always goes to node s % N.
    const size_t total = static_cast<size_t>(o.rate * o.duration_s);
    const double slot_s = 0.02;
    const size_t slots = static_cast<size_t>(o.duration_s / slot_s);
    std::vector<std::string> raw(total);
    std::vector<PendingTx> txs(total);
    {
        const auto t0 = Clock::now();
        std::vector<std::thread> signers;
        const size_t threads = 2;
        for (size_t t = 0; t < threads; ++t) {
            signers.emplace_back([&, t] {
                for (size_t k = t; k < total; k += threads) {
                    const size_t s = k % o.senders;
                    Transaction tx;
                    tx.type = TxType::kDynamicFee;
                    tx.chain_id = 1337;
                    tx.nonce = k / o.senders;
                    tx.gas_limit = 21000;
                    Address to;
                    to.bytes[0] = 0xee;
                    to.bytes[19] = static_cast<uint8_t>(s);
                    tx.to = to;
                    tx.value = uint256{1};
                    if (!sign_transaction(tx, senders[s])) std::abort();
                    const bytes enc = encode_transaction(tx);
                    raw[k] = to_hex_0x(enc);
                    txs[k].hash = transaction_hash(tx);
                    txs[k].node = s % o.nodes;
                    txs[k].slot = std::min(slots - 1, static_cast<size_t>(static_cast<double>(k) / o.rate / slot_s));
                }
            });
        }
        for (auto& t : signers) t.join();
        std::printf("pre-signed %zu transactions from %zu senders in %.1f s\n", total, o.senders,
                    seconds_since(t0, Clock::now()));
    }
    // One batch body per (node, slot).
    std::vector<std::vector<std::string>> bodies(o.nodes, std::vector<std::string>(slots));
    std::vector<std::vector<std::vector<size_t>>> members(o.nodes, std::vector<std::vector<size_t>>(slots));
    for (size_t k = 0; k < total; ++k) members[txs[k].node][txs[k].slot].push_back(k);
    for (size_t n = 0; n < o.nodes; ++n)
        for (size_t sl = 0; sl < slots; ++sl) {
            if (members[n][sl].empty()) continue;
            std::string b = "[";
            for (size_t i = 0; i < members[n][sl].size(); ++i) {
                const size_t k = members[n][sl][i];
                if (i) b += ",";
                b += R"({"jsonrpc":"2.0","id":)" + std::to_string(k) +
                     R"(,"method":"eth_sendRawTransaction","params":[")" + raw[k] + "\"]}";
            }
            b += "]";
            bodies[n][sl] = std::move(b);
        }

    // Start the nodes, each peering with every earlier one (a full mesh).
    std::vector<std::unique_ptr<Process>> nodes;
    std::vector<uint16_t> rpc_ports;
    std::string peers;
    for (size_t i = 0; i < o.nodes; ++i) {
        std::vector<std::string> args = {o.node_binary,
                                         "--datadir",
                                         (dir / ("data" + std::to_string(i))).string(),
                                         "--genesis",
                                         (dir / "genesis.json").string(),
                                         "--key",
                                         (dir / ("key" + std::to_string(i))).string(),
                                         "--p2p-port",
                                         "0",
                                         "--rpc-port",
                                         "0",
                                         "--log-level",
                                         o.log_level};
        if (!peers.empty()) args.insert(args.end(), {"--peers", peers});
        nodes.push_back(std::make_unique<Process>(args, dir / ("node" + std::to_string(i) + ".log")));
        const auto deadline = Clock::now() + std::chrono::seconds(20);
        auto rpc_line = nodes.back()->wait_line("rpc 127.0.0.1:", deadline);
        auto p2p_line = nodes.back()->wait_line("p2p 127.0.0.1:", deadline);
        if (!rpc_line || !p2p_line) {
            std::fprintf(stderr, "node %zu did not start (see %s)\n", i,
                         (dir / ("node" + std::to_string(i) + ".log")).c_str());
            return 2;
        }
        rpc_ports.push_back(static_cast<uint16_t>(std::stoul(*rpc_line)));
        if (!peers.empty()) peers += ",";
        peers += "127.0.0.1:" + *p2p_line;
    }
    // Idle: connected, sealing empty blocks.
    {
        std::vector<std::unique_ptr<Rpc>> clients;
        for (uint16_t p : rpc_ports) clients.push_back(std::make_unique<Rpc>(p));
        const auto deadline = Clock::now() + std::chrono::seconds(30);
        for (;;) {
            bool ready = true;
            for (auto& c : clients) ready = ready && quantity(c->call("net_peerCount", json::array())) + 1 >= o.nodes;
            if (ready || Clock::now() > deadline) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int64_t>(o.idle_s * 1000)));
    }
    std::vector<uint64_t> idle_rss;
    for (auto& p : nodes) idle_rss.push_back(rss_kib(p->pid()));
    std::vector<double> cpu_before;
    for (auto& p : nodes) cpu_before.push_back(cpu_seconds(p->pid()));

    // Observers: one per node, polling its head and the blocks it imports.
    std::atomic<bool> done{false};
    struct Seen {
        Hash block;
        uint64_t number = 0;
        double at_s = 0;
    };
    std::vector<std::unordered_map<Hash, Seen, FixedBytesHasher>> seen(o.nodes);  // tx hash -> where/when
    std::vector<std::map<uint64_t, std::pair<std::string, double>>> blocks_seen(o.nodes);
    std::vector<uint64_t> peak_rss(o.nodes, 0);
    std::vector<std::atomic<size_t>> seen_count(o.nodes);
    std::vector<std::atomic<size_t>> reorgs_seen(o.nodes);
    const auto t0 = Clock::now();
    std::vector<std::thread> observers;
    for (size_t n = 0; n < o.nodes; ++n) {
        observers.emplace_back([&, n] {
            Rpc c(rpc_ports[n]);
            const uint64_t first = quantity(c.call("eth_blockNumber", json::array())) + 1;
            uint64_t next = first;
            std::map<uint64_t, std::string> hash_at;  // what this node had at each height when last fetched
            int tick = 0;
            while (!done) {
                const uint64_t head = quantity(c.call("eth_blockNumber", json::array()));
                while (next <= head) {
                    char number_hex[24];
                    std::snprintf(number_hex, sizeof number_hex, "0x%llx", static_cast<unsigned long long>(next));
                    json b = c.call("eth_getBlockByNumber", {number_hex, false});
                    if (!b.is_object()) break;
                    // A reorg replaced blocks we already read: step back until the parent matches.
                    auto parent = hash_at.find(next - 1);
                    if (next > first && parent != hash_at.end() &&
                        parent->second != b["parentHash"].get<std::string>()) {
                        --next;
                        ++reorgs_seen[n];
                        continue;
                    }
                    const double at = seconds_since(t0, Clock::now());
                    hash_at[next] = b["hash"].get<std::string>();
                    blocks_seen[n][next] = {b["hash"].get<std::string>(), at};
                    const Hash bh = *Hash::from_hex(b["hash"].get<std::string>());
                    for (const auto& th : b["transactions"]) {
                        auto [it, fresh] =
                            seen[n].insert_or_assign(*Hash::from_hex(th.get<std::string>()), Seen{bh, next, at});
                        if (fresh) ++seen_count[n];
                    }
                    ++next;
                }
                if (++tick % 10 == 0) peak_rss[n] = std::max(peak_rss[n], rss_kib(nodes[n]->pid()));
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
        });
    }

    // Submitters: one per node, each sending its batches at the slot times.
    std::vector<double> submitted_at(total, 0);
    std::atomic<size_t> rejected{0};
    std::mutex first_error_mutex;
    std::string first_error;
    std::vector<std::thread> submitters;
    for (size_t n = 0; n < o.nodes; ++n) {
        submitters.emplace_back([&, n] {
            Rpc c(rpc_ports[n]);
            for (size_t sl = 0; sl < slots; ++sl) {
                if (bodies[n][sl].empty()) continue;
                const auto when =
                    t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sl * slot_s));
                std::this_thread::sleep_until(when);
                const double at = seconds_since(t0, Clock::now());
                for (size_t k : members[n][sl]) submitted_at[k] = at;
                json r = c.post(bodies[n][sl]);
                if (!r.is_array()) {
                    rejected += members[n][sl].size();
                    continue;
                }
                for (const auto& item : r)
                    if (item.contains("error")) {
                        ++rejected;
                        std::lock_guard lock(first_error_mutex);
                        if (first_error.empty()) first_error = item["error"].dump();
                    }
            }
        });
    }
    for (auto& t : submitters) t.join();
    std::printf("submission took %.2f s (scheduled %.2f s)\n", seconds_since(t0, Clock::now()), o.duration_s);

    // Drain: wait until every transaction is on every node (or the drain time runs out).
    const auto drain_deadline = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(o.drain_s * 1000));
    while (Clock::now() < drain_deadline) {
        size_t least = total;
        for (size_t n = 0; n < o.nodes; ++n) least = std::min(least, seen_count[n].load());
        if (least >= total) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    done = true;
    for (auto& t : observers) t.join();
    std::vector<double> cpu_used;
    for (size_t n = 0; n < o.nodes; ++n) cpu_used.push_back(cpu_seconds(nodes[n]->pid()) - cpu_before[n]);
    std::vector<uint64_t> after_rss;
    for (auto& p : nodes) after_rss.push_back(rss_kib(p->pid()));

    // Agreement: every block number seen on every node has the same hash.
    size_t disagreements = 0;
    for (size_t n = 1; n < o.nodes; ++n)
        for (const auto& [num, hv] : blocks_seen[n]) {
            auto it = blocks_seen[0].find(num);
            if (it != blocks_seen[0].end() && it->second.first != hv.first) ++disagreements;
        }

    std::vector<double> latency_periods;
    size_t included = 0;
    double last_included_s = 0;
    std::map<uint64_t, size_t> per_block;
    for (size_t k = 0; k < total; ++k) {
        double worst = 0;
        bool everywhere = true;
        uint64_t number = 0;
        for (size_t n = 0; n < o.nodes && everywhere; ++n) {
            auto it = seen[n].find(txs[k].hash);
            auto at_height = it == seen[n].end() ? blocks_seen[n].end() : blocks_seen[n].find(it->second.number);
            if (it == seen[n].end() || at_height == blocks_seen[n].end() ||
                *Hash::from_hex(at_height->second.first) != it->second.block) {
                everywhere = false;
                break;
            }
            worst = std::max(worst, it->second.at_s);
            number = it->second.number;
        }
        if (!everywhere) continue;
        ++included;
        ++per_block[number];
        last_included_s = std::max(last_included_s, worst);
        latency_periods.push_back((worst - submitted_at[k]) / static_cast<double>(o.period_s));
    }
    std::sort(latency_periods.begin(), latency_periods.end());
    auto pct = [&](double p) {
        if (latency_periods.empty()) return 0.0;
        size_t i = static_cast<size_t>(p * static_cast<double>(latency_periods.size() - 1) + 0.5);
        return latency_periods[std::min(i, latency_periods.size() - 1)];
    };
    if (o.timeline) {
        for (const auto& [num, hv] : blocks_seen[0]) {
            double first_s = 1e18, last_s = 0;
            for (size_t n = 0; n < o.nodes; ++n) {
                auto it = blocks_seen[n].find(num);
                if (it == blocks_seen[n].end()) continue;
                first_s = std::min(first_s, it->second.second);
                last_s = std::max(last_s, it->second.second);
            }
            auto c = per_block.find(num);
            std::printf("block %llu: %zu bench tx, on a node at %.2f s, on all at %.2f s\n",
                        static_cast<unsigned long long>(num), c == per_block.end() ? size_t{0} : c->second, first_s,
                        last_s);
        }
    }
    size_t max_block = 0;
    for (const auto& [num, c] : per_block) max_block = std::max(max_block, c);

    std::printf("nodes %zu, period %llu s, gas limit %llu, offered %.0f tx/s for %.1f s (%zu tx, %zu rejected%s%s)\n",
                o.nodes, static_cast<unsigned long long>(o.period_s), static_cast<unsigned long long>(o.gas_limit),
                o.rate, o.duration_s, total, rejected.load(),
                first_error.empty() ? "" : ", first: ", first_error.c_str());
    size_t reorgs = 0;
    for (size_t n = 0; n < o.nodes; ++n) reorgs += reorgs_seen[n];
    std::printf(
        "included on all %zu nodes: %zu / %zu in %zu blocks (largest %zu tx), hash disagreements %zu, "
        "reorged heights seen %zu\n",
        o.nodes, included, total, per_block.size(), max_block, disagreements, reorgs);
    // Steady state: the transactions of every bench block after the first, over the time between the first and
    // the last bench block being on all nodes (excludes the ramp-up and the drain tail).
    double steady = 0;
    if (per_block.size() >= 2) {
        auto all_nodes_at = [&](uint64_t number) {
            double t = 0;
            for (size_t n = 0; n < o.nodes; ++n) {
                auto it = blocks_seen[n].find(number);
                if (it != blocks_seen[n].end()) t = std::max(t, it->second.second);
            }
            return t;
        };
        size_t after_first = 0;
        for (auto it = std::next(per_block.begin()); it != per_block.end(); ++it) after_first += it->second;
        const double span = all_nodes_at(per_block.rbegin()->first) - all_nodes_at(per_block.begin()->first);
        if (span > 0) steady = static_cast<double>(after_first) / span;
    }
    std::printf(
        "throughput: steady %.0f tx/s (bench blocks after the first / their span on all nodes), "
        "end to end %.0f tx/s (included / (last on all nodes - first submission))\n",
        steady, last_included_s > 0 ? static_cast<double>(included) / last_included_s : 0.0);
    std::printf("inclusion latency (block periods): p50 %.2f  p99 %.2f  max %.2f\n", pct(0.5), pct(0.99),
                latency_periods.empty() ? 0.0 : latency_periods.back());
    for (size_t n = 0; n < o.nodes; ++n)
        std::printf("node %zu: RSS idle %.1f MB, peak under load %.1f MB, after %.1f MB; CPU %.1f s\n", n,
                    static_cast<double>(idle_rss[n]) / 1024.0, static_cast<double>(peak_rss[n]) / 1024.0,
                    static_cast<double>(after_rss[n]) / 1024.0, cpu_used[n]);

    int codes = 0;
    for (auto& p : nodes) codes |= p->terminate(std::chrono::seconds(10)) != 0;
    if (!o.keep)
        fs::remove_all(dir);
    else
        std::printf("kept %s\n", dir.c_str());
    const bool ok = included == total && disagreements == 0 && codes == 0;
    if (!ok)
        std::printf("FAILED: %s\n", included != total ? "not every transaction was included everywhere"
                                    : disagreements   ? "nodes disagree"
                                                      : "a node exited badly");
    return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    bool smoke = false;
    CLI::App app{"swarm chain throughput: N nodes on loopback, pre-signed transfers over JSON-RPC"};
    app.add_option("--node", o.node_binary, "swarm-node binary");
    app.add_option("--nodes", o.nodes, "number of nodes (all signers)");
    app.add_option("--senders", o.senders, "distinct sending accounts");
    app.add_option("--rate", o.rate, "offered load in tx/s");
    app.add_option("--duration", o.duration_s, "seconds of load");
    app.add_option("--period", o.period_s, "Clique block period in seconds");
    app.add_option("--gas-limit", o.gas_limit, "block gas limit");
    app.add_option("--idle", o.idle_s, "seconds idle before the load (idle RSS is read after)");
    app.add_flag("--keep", o.keep, "keep the data directory and logs");
    app.add_flag("--timeline", o.timeline, "print each block: transactions, first and last sighting on the nodes");
    app.add_option("--log-level", o.log_level, "the nodes' --log-level (their logs are kept with --keep)");
    app.add_flag("--smoke", smoke, "a short run (200 tx/s for 3 s, 16 senders)");
    CLI11_PARSE(app, argc, argv);
    if (smoke) {
        o.rate = 200;
        o.duration_s = 3;
        o.senders = 16;
        o.idle_s = 1;
    }
    if (o.nodes == 0 || o.senders == 0 || o.rate <= 0 || o.duration_s <= 0 || o.period_s == 0) {
        std::fprintf(stderr, "error: nodes, senders, rate, duration and period must be positive\n");
        return 2;
    }
    try {
        return run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
}
