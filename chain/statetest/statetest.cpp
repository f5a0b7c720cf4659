#include "chain/statetest/statetest.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>
#include <thread>

#include "chain/state/state_root.hpp"
#include "vm/crypto/keccak.hpp"

namespace swarm::chain::statetest {

namespace {

using nlohmann::json;

/// Thrown while loading one file; caught in load_file and turned into an Error.
struct FixtureError {
    std::string message;
};

[[noreturn]] void bad(const std::string& what) {
    throw FixtureError{what};
}

const json& field(const json& obj, const char* name) {
    const auto it = obj.find(name);
    if (it == obj.end()) bad(std::string("missing field '") + name + "'");
    return *it;
}

const std::string& str(const json& v, const char* what) {
    if (!v.is_string()) bad(std::string("field '") + what + "' is not a string");
    return v.get_ref<const std::string&>();
}

/// A fixture integer ("0x..", hex or decimal); nullopt when it does not fit 256 bits or is not a number
/// (ethereum/tests marks deliberately oversized values as "0x:bigint 0x...").
std::optional<uint256> try_u256(const std::string& s) {
    if (s == "0x" || s == "0X") return uint256{};
    return parse_uint256(s);
}

uint256 u256(const json& v, const char* what) {
    const auto r = try_u256(str(v, what));
    if (!r) bad(std::string("field '") + what + "' is not a 256-bit integer");
    return *r;
}

std::optional<uint64_t> try_u64(const std::string& s) {
    const auto r = try_u256(s);
    if (!r || !r->fits64()) return std::nullopt;
    return r->low64();
}

uint64_t u64(const json& v, const char* what) {
    const auto r = try_u64(str(v, what));
    if (!r) bad(std::string("field '") + what + "' is not a 64-bit integer");
    return *r;
}

int64_t i64_saturated(const json& v, const char* what) {
    const uint256 x = u256(v, what);
    if (!x.fits64() || x.low64() > static_cast<uint64_t>(INT64_MAX)) return INT64_MAX;
    return static_cast<int64_t>(x.low64());
}

bytes hex_bytes(const json& v, const char* what) {
    auto b = from_hex(str(v, what));
    if (!b) bad(std::string("field '") + what + "' is not hex");
    return std::move(*b);
}

Address address(const json& v, const char* what) {
    auto a = Address::from_hex(str(v, what));
    if (!a) bad(std::string("field '") + what + "' is not an address");
    return *a;
}

Hash hash(const json& v, const char* what) {
    const std::string& s = str(v, what);
    auto b = from_hex(s);
    if (!b || b->size() > 32) bad(std::string("field '") + what + "' is not a 32-byte value");
    return Hash::from_view(*b);
}

AccessList access_list(const json& list) {
    AccessList out;
    if (!list.is_array()) bad("access list is not an array");
    for (const json& entry : list) {
        AccessListEntry e;
        e.address = address(field(entry, "address"), "address");
        for (const json& key : field(entry, "storageKeys")) e.storage_keys.push_back(hash(key, "storageKeys"));
        out.push_back(std::move(e));
    }
    return out;
}

/// BLOCKHASH in state tests: keccak256 of the block number written in decimal (the convention of the
/// reference state-test runners, since a state test has no real chain behind it).
class FixtureBlockHashes final : public BlockHashSource {
  public:
    Hash block_hash(int64_t number) const noexcept override {
        const std::string s = std::to_string(number);
        return keccak256(as_bytes(s));
    }
};

const FixtureBlockHashes kFixtureBlockHashes;

BlockEnv load_env(const json& env) {
    BlockEnv e;
    e.coinbase = address(field(env, "currentCoinbase"), "currentCoinbase");
    e.gas_limit = i64_saturated(field(env, "currentGasLimit"), "currentGasLimit");
    e.number = i64_saturated(field(env, "currentNumber"), "currentNumber");
    e.timestamp = i64_saturated(field(env, "currentTimestamp"), "currentTimestamp");
    if (const auto it = env.find("currentRandom"); it != env.end())
        e.prev_randao = u256(*it, "currentRandom");
    else
        e.prev_randao = u256(field(env, "currentDifficulty"), "currentDifficulty");
    if (const auto it = env.find("currentBaseFee"); it != env.end()) e.base_fee = u256(*it, "currentBaseFee");
    if (const auto it = env.find("currentExcessBlobGas"); it != env.end())
        e.excess_blob_gas = u64(*it, "currentExcessBlobGas");
    e.chain_id = 1;
    e.block_hashes = &kFixtureBlockHashes;
    return e;
}

State load_pre(const json& pre) {
    State state;
    if (!pre.is_object()) bad("'pre' is not an object");
    for (const auto& [addr_hex, acc] : pre.items()) {
        const auto addr = Address::from_hex(addr_hex);
        if (!addr) bad("pre-state key is not an address: " + addr_hex);
        std::map<uint256, uint256> storage;
        for (const auto& [k, v] : field(acc, "storage").items()) {
            const auto key = try_u256(k);
            if (!key) bad("storage key is not a 256-bit integer: " + k);
            storage[*key] = u256(v, "storage value");
        }
        state.put_account(*addr, u64(field(acc, "nonce"), "nonce"), u256(field(acc, "balance"), "balance"),
                          hex_bytes(field(acc, "code"), "code"), storage);
    }
    return state;
}

TxTemplate load_tx(const json& t) {
    TxTemplate tx;
    tx.nonce = u64(field(t, "nonce"), "nonce");
    if (const auto it = t.find("maxFeePerGas"); it != t.end()) {
        tx.type = TxType::kDynamicFee;
        tx.max_fee_per_gas = u256(*it, "maxFeePerGas");
        tx.max_priority_fee_per_gas = u256(field(t, "maxPriorityFeePerGas"), "maxPriorityFeePerGas");
    } else {
        tx.max_fee_per_gas = u256(field(t, "gasPrice"), "gasPrice");
        tx.max_priority_fee_per_gas = tx.max_fee_per_gas;
    }
    if (const auto it = t.find("blobVersionedHashes"); it != t.end()) {
        tx.type = TxType::kBlob;
        for (const json& h : *it) tx.blob_versioned_hashes.push_back(hash(h, "blobVersionedHashes"));
        tx.max_fee_per_blob_gas = u256(field(t, "maxFeePerBlobGas"), "maxFeePerBlobGas");
    }
    const std::string& to = str(field(t, "to"), "to");
    if (!to.empty()) tx.to = address(field(t, "to"), "to");
    if (const auto it = t.find("sender"); it != t.end()) {
        tx.sender = address(*it, "sender");
    } else {
        const auto key = PrivateKey::from_bytes(hex_bytes(field(t, "secretKey"), "secretKey"));
        if (!key) bad("bad secretKey");
        tx.sender = key->address();
    }
    for (const json& d : field(t, "data")) tx.data.push_back(hex_bytes(d, "data"));
    for (const json& g : field(t, "gasLimit")) tx.gas_limit.push_back(try_u64(str(g, "gasLimit")));
    for (const json& v : field(t, "value")) tx.value.push_back(try_u256(str(v, "value")));
    if (const auto it = t.find("accessLists"); it != t.end()) {
        for (const json& list : *it) {
            if (list.is_null())
                tx.access_lists.emplace_back();
            else
                tx.access_lists.emplace_back(access_list(list));
        }
    }
    return tx;
}

std::vector<std::string> split_exceptions(const std::string& s) {
    constexpr std::string_view kPrefix = "TransactionException.";
    std::vector<std::string> out;
    size_t start = 0;
    while (start <= s.size()) {
        size_t end = s.find('|', start);
        if (end == std::string::npos) end = s.size();
        std::string part = s.substr(start, end - start);
        if (part.starts_with(kPrefix)) part.erase(0, kPrefix.size());
        if (!part.empty()) out.push_back(std::move(part));
        start = end + 1;
    }
    return out;
}

std::vector<PostCase> load_post(const json& post, std::string_view fork) {
    std::vector<PostCase> cases;
    const auto it = post.find(std::string(fork));
    if (it == post.end()) return cases;
    for (const json& c : *it) {
        PostCase pc;
        const json& idx = field(c, "indexes");
        pc.data_index = field(idx, "data").get<size_t>();
        pc.gas_index = field(idx, "gas").get<size_t>();
        pc.value_index = field(idx, "value").get<size_t>();
        pc.state_root = hash(field(c, "hash"), "hash");
        pc.logs_hash = hash(field(c, "logs"), "logs");
        if (const auto e = c.find("expectException"); e != c.end())
            pc.expected_exceptions = split_exceptions(str(*e, "expectException"));
        cases.push_back(std::move(pc));
    }
    return cases;
}

std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& s : v) {
        if (!out.empty()) out += '|';
        out += s;
    }
    return out;
}

}  // namespace

Result<std::vector<StateTest>> load_file(const std::filesystem::path& file, std::string_view fork) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return fail_msg("cannot open " + file.string());
    std::stringstream buf;
    buf << in.rdbuf();
    std::vector<StateTest> tests;
    try {
        const json doc = json::parse(buf.str());
        if (!doc.is_object()) bad("the file is not a JSON object");
        for (const auto& [name, t] : doc.items()) {
            StateTest test;
            test.name = name;
            test.cases = load_post(field(t, "post"), fork);
            if (test.cases.empty()) continue;
            test.env = load_env(field(t, "env"));
            test.pre = load_pre(field(t, "pre"));
            test.tx = load_tx(field(t, "transaction"));
            tests.push_back(std::move(test));
        }
    } catch (const FixtureError& e) {
        return fail_msg(file.string() + ": " + e.message);
    } catch (const json::exception& e) {
        return fail_msg(file.string() + ": " + e.what());
    }
    return tests;
}

CaseOutcome run_case(const StateTest& test, const PostCase& post) {
    CaseOutcome out;
    out.expected_state_root = post.state_root;
    out.expected_logs_hash = post.logs_hash;
    out.expected_exception = join(post.expected_exceptions);
    const TxTemplate& t = test.tx;
    const size_t d = post.data_index, g = post.gas_index, v = post.value_index;
    if (d >= t.data.size() || g >= t.gas_limit.size() || v >= t.value.size()) {
        out.detail = "case indexes out of range";
        return out;
    }

    State state = test.pre;
    std::string exception;
    Hash logs = logs_hash({});
    if (!t.gas_limit[g] || !t.value[v]) {
        // The fixture's value does not fit the transaction field: no valid encoding exists.
        exception = "RLP_INVALID_VALUE";
    } else {
        Transaction tx;
        tx.type = t.type;
        if (d < t.access_lists.size() && t.access_lists[d]) {
            tx.access_list = *t.access_lists[d];
            if (tx.type == TxType::kLegacy) tx.type = TxType::kAccessList;
        }
        if (tx.type != TxType::kLegacy) tx.chain_id = 1;
        tx.nonce = t.nonce;
        tx.max_fee_per_gas = t.max_fee_per_gas;
        tx.max_priority_fee_per_gas = t.max_priority_fee_per_gas;
        tx.gas_limit = *t.gas_limit[g];
        tx.to = t.to;
        tx.value = *t.value[v];
        tx.data = t.data[d];
        tx.max_fee_per_blob_gas = t.max_fee_per_blob_gas;
        tx.blob_versioned_hashes = t.blob_versioned_hashes;

        auto result = transition(state, test.env, tx, t.sender);
        if (result)
            logs = logs_hash(result->receipt.logs);
        else
            exception = std::string(fixture_name(result.error()));
    }
    out.state_root = state_root(state);
    out.logs_hash = logs;
    out.exception = exception;

    if (!post.expected_exceptions.empty()) {
        if (exception.empty()) {
            out.detail = "expected exception " + join(post.expected_exceptions) + ", but the transaction was valid";
            return out;
        }
        if (std::find(post.expected_exceptions.begin(), post.expected_exceptions.end(), exception) ==
            post.expected_exceptions.end()) {
            out.detail = "expected exception " + join(post.expected_exceptions) + ", got " + exception;
            return out;
        }
    } else if (!exception.empty()) {
        out.detail = "unexpected exception " + exception;
        return out;
    }
    if (out.state_root != post.state_root) {
        out.detail = "state root expected " + post.state_root.hex() + " actual " + out.state_root.hex();
        return out;
    }
    if (out.logs_hash != post.logs_hash) {
        out.detail = "logs hash expected " + post.logs_hash.hex() + " actual " + out.logs_hash.hex();
        return out;
    }
    out.passed = true;
    return out;
}

std::string CaseReport::id() const {
    return file + ":" + test + ":d" + std::to_string(data_index) + "g" + std::to_string(gas_index) + "v" +
           std::to_string(value_index);
}

std::vector<std::filesystem::path> collect_files(const std::vector<std::filesystem::path>& paths) {
    namespace fs = std::filesystem;
    std::vector<fs::path> files;
    for (const fs::path& p : paths) {
        std::error_code ec;
        if (fs::is_directory(p, ec)) {
            for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::recursive_directory_iterator();
                 it.increment(ec)) {
                if (it->is_regular_file(ec) && it->path().extension() == ".json") files.push_back(it->path());
            }
        } else {
            files.push_back(p);
        }
    }
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());
    return files;
}

namespace {

/// The outcome of every case of one file (or why the file could not be loaded).
struct FileResult {
    std::vector<CaseReport> cases;
    std::optional<std::string> load_error;
};

FileResult run_file(const std::filesystem::path& file, const RunOptions& options) {
    FileResult out;
    std::string shown = file.string();
    if (!options.relative_to.empty()) shown = file.lexically_relative(options.relative_to).string();
    auto tests = load_file(file, options.fork);
    if (!tests) {
        out.load_error = tests.error().message;
        return out;
    }
    for (const StateTest& test : *tests) {
        if (!options.filter.empty() && shown.find(options.filter) == std::string::npos &&
            test.name.find(options.filter) == std::string::npos)
            continue;
        for (const PostCase& post : test.cases) {
            CaseReport report;
            report.file = shown;
            report.test = test.name;
            report.data_index = post.data_index;
            report.gas_index = post.gas_index;
            report.value_index = post.value_index;
            report.outcome = run_case(test, post);
            out.cases.push_back(std::move(report));
        }
    }
    return out;
}

}  // namespace

RunSummary run_paths(const std::vector<std::filesystem::path>& paths, const RunOptions& options) {
    const std::vector<std::filesystem::path> files = collect_files(paths);
    RunSummary summary;
    auto consume = [&](FileResult&& r) {
        if (r.load_error) {
            summary.load_errors.push_back(std::move(*r.load_error));
            ++summary.failed;
        }
        for (CaseReport& report : r.cases) {
            if (report.outcome.passed)
                ++summary.passed;
            else
                ++summary.failed;
            if (options.on_case) options.on_case(report);
            if (!report.outcome.passed) summary.failures.push_back(std::move(report));
        }
    };

    const unsigned jobs = std::max(1u, std::min<unsigned>(options.jobs, static_cast<unsigned>(files.size())));
    if (jobs <= 1) {
        for (const auto& file : files) consume(run_file(file, options));
        return summary;
    }

    // Workers take files in order; results are reported in file order whatever order they finish in.
    std::vector<std::optional<FileResult>> results(files.size());
    std::mutex mutex;
    std::condition_variable ready;
    std::atomic<size_t> next{0};
    std::vector<std::thread> workers;
    for (unsigned w = 0; w < jobs; ++w) {
        workers.emplace_back([&] {
            for (size_t i = next++; i < files.size(); i = next++) {
                FileResult r = run_file(files[i], options);
                const std::lock_guard lock(mutex);
                results[i] = std::move(r);
                ready.notify_all();
            }
        });
    }
    for (size_t i = 0; i < files.size(); ++i) {
        std::unique_lock lock(mutex);
        ready.wait(lock, [&] { return results[i].has_value(); });
        FileResult r = std::move(*results[i]);
        results[i].reset();
        lock.unlock();
        consume(std::move(r));
    }
    for (auto& t : workers) t.join();
    return summary;
}

}  // namespace swarm::chain::statetest
