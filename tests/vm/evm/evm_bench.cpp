// Interpreter throughput on the evm-benchmarks set, run the way evmone runs them: every state test's `to`
// contract executes directly (no transaction processing) with the test's calldata, one benchmark case per
// data entry, against the in-memory TestHost. Reports gas/s.
//
//   evm_bench [--benchmark_filter=snailtracer] [benchmark options]
//   SWARM_EVM_BENCH_DIR overrides the directory of *.json state tests.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/vm/evm/test_host.hpp"
#include "vm/evm/vm.hpp"

namespace {

using namespace swarm;
using namespace swarm::vm;

struct BenchCase {
    std::string name;
    test::TestHost host;
    Address to;
    Address sender;
    bytes code;
    bytes input;
    int64_t gas = 0;
};

bytes hex_bytes(const std::string& s) {
    auto b = from_hex(s);
    if (!b) throw std::runtime_error("bad hex: " + s.substr(0, 40));
    return *b;
}

uint256 hex_word(const std::string& s) {
    auto v = parse_uint256(s);
    if (!v) throw std::runtime_error("bad number: " + s);
    return *v;
}

std::vector<BenchCase> load_cases(const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());

    std::vector<BenchCase> cases;
    for (const auto& file : files) {
        std::ifstream in(file);
        const nlohmann::json doc = nlohmann::json::parse(in);
        for (const auto& [test_name, t] : doc.items()) {
            test::TestHost host;
            for (const auto& [addr_hex, acc] : t.at("pre").items()) {
                const Address addr = *Address::from_hex(addr_hex);
                test::TestAccount& a = host.accounts[addr];
                a.balance = hex_word(acc.at("balance").get<std::string>());
                a.nonce = hex_word(acc.at("nonce").get<std::string>()).low64();
                a.code = hex_bytes(acc.at("code").get<std::string>());
                for (const auto& [k, v] : acc.at("storage").items())
                    a.storage[hex_word(k)] = {hex_word(v.get<std::string>()), {}};
            }
            host.begin_transaction();
            const auto& env = t.at("env");
            host.tx.block_number = static_cast<int64_t>(hex_word(env.at("currentNumber").get<std::string>()).low64());
            host.tx.timestamp = static_cast<int64_t>(hex_word(env.at("currentTimestamp").get<std::string>()).low64());
            host.tx.gas_limit = static_cast<int64_t>(hex_word(env.at("currentGasLimit").get<std::string>()).low64());
            host.tx.coinbase = *Address::from_hex(env.at("currentCoinbase").get<std::string>());
            if (env.contains("currentBaseFee"))
                host.tx.base_fee = hex_word(env.at("currentBaseFee").get<std::string>());

            const auto& tx = t.at("transaction");
            const Address to = *Address::from_hex(tx.at("to").get<std::string>());
            const Address sender = *Address::from_hex(tx.at("sender").get<std::string>());
            host.tx.origin = sender;
            const int64_t gas = static_cast<int64_t>(hex_word(tx.at("gasLimit").at(0).get<std::string>()).low64());
            const auto& data = tx.at("data");
            const auto& labels = t.at("_info").value("labels", nlohmann::json::object());
            for (size_t i = 0; i < data.size(); ++i) {
                std::string label = labels.contains(std::to_string(i)) ? labels.at(std::to_string(i)).get<std::string>()
                                                                       : std::to_string(i);
                BenchCase c;
                c.name = test_name + "/" + label;
                c.host = host;
                c.to = to;
                c.sender = sender;
                c.code = host.accounts.at(to).code;
                c.input = hex_bytes(data.at(i).get<std::string>());
                c.gas = gas;
                cases.push_back(std::move(c));
            }
        }
    }
    return cases;
}

void run_case(benchmark::State& state, BenchCase* c) {
    const AnalyzedCode code = analyze(c->code);
    Message msg;
    msg.recipient = c->to;
    msg.code_address = c->to;
    msg.sender = c->sender;
    msg.input = c->input;
    msg.gas = c->gas;

    // One untimed run to check the case works and to know its gas.
    test::TestHost probe = c->host;
    const ExecResult first = execute(probe, msg, code);
    if (first.status != StatusCode::success && first.status != StatusCode::revert) {
        state.SkipWithError((std::string{"execution failed: "} + to_string(first.status)).c_str());
        return;
    }
    const int64_t gas_used = msg.gas - first.gas_left;

    test::TestHost host = c->host;
    for (auto _ : state) {
        const ExecResult r = execute(host, msg, code);
        benchmark::DoNotOptimize(r.gas_left);
        if (r.gas_left != first.gas_left) {
            state.SkipWithError("gas differs between runs");
            break;
        }
        // Undo storage writes and warm accounts so every iteration sees the pre-state again.
        host.reset_to_original();
    }
    state.counters["gas_used"] = static_cast<double>(gas_used);
    state.counters["gas_rate"] =
        benchmark::Counter(static_cast<double>(gas_used), benchmark::Counter::kIsIterationInvariantRate);
    state.SetLabel(to_string(first.status));
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const char* env_dir = std::getenv("SWARM_EVM_BENCH_DIR");
        const std::filesystem::path dir =
            env_dir ? std::filesystem::path{env_dir}
                    : std::filesystem::path{SWARM_FIXTURES_DIR} / "evm-benchmarks" / "benchmarks" / "main";
        static std::vector<BenchCase> cases = load_cases(dir);
        if (cases.empty()) {
            std::cerr << "no benchmark cases in " << dir << "\n";
            return 1;
        }
        for (auto& c : cases) benchmark::RegisterBenchmark(c.name.c_str(), run_case, &c)->Unit(benchmark::kMicrosecond);
    } catch (const std::exception& e) {
        std::cerr << "evm_bench: " << e.what() << "\n";
        return 1;
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
