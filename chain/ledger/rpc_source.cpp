#include "chain/ledger/rpc_source.hpp"

#include <httplib.h>

#include <stdexcept>

#include "chain/rpc/encode.hpp"

namespace swarm::chain::ledger {

using nlohmann::json;

namespace {

/// Thrown inside this file only and turned into an Error at each public entry.
struct FieldError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const json& field(const json& j, const char* name) {
    if (!j.is_object() || !j.contains(name)) throw FieldError(std::string("missing field ") + name);
    return j[name];
}
std::string str(const json& j, const char* name) {
    const json& v = field(j, name);
    if (!v.is_string()) throw FieldError(std::string("field ") + name + " is not a string");
    return v.get<std::string>();
}
uint256 u256(const json& j, const char* name) {
    auto v = parse_uint256(str(j, name));
    if (!v) throw FieldError(std::string("field ") + name + " is not a quantity");
    return *v;
}
uint64_t u64(const json& j, const char* name) {
    const uint256 v = u256(j, name);
    if (v > uint256{UINT64_MAX}) throw FieldError(std::string("field ") + name + " exceeds 64 bits");
    return v.w[0];
}
Hash hash(const json& j, const char* name) {
    auto h = Hash::from_hex(str(j, name));
    if (!h) throw FieldError(std::string("field ") + name + " is not a 32-byte hash");
    return *h;
}
Address address(const json& v, const char* name) {
    if (!v.is_string()) throw FieldError(std::string("field ") + name + " is not an address");
    auto a = Address::from_hex(v.get<std::string>());
    if (!a) throw FieldError(std::string("field ") + name + " is not an address");
    return *a;
}
bytes data(const json& j, const char* name) {
    auto b = from_hex(str(j, name));
    if (!b) throw FieldError(std::string("field ") + name + " is not hex data");
    return std::move(*b);
}
Bloom bloom(const json& j, const char* name) {
    const bytes b = data(j, name);
    if (b.size() != 256) throw FieldError(std::string("field ") + name + " is not a 256-byte bloom");
    Bloom out;
    std::copy(b.begin(), b.end(), out.bytes.begin());
    return out;
}

template <class F>
auto guarded(F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const std::exception& e) {
        return fail_msg(e.what());
    }
}

Header header_fields(const json& j) {
    Header h;
    h.parent_hash = hash(j, "parentHash");
    h.ommers_hash = hash(j, "sha3Uncles");
    h.coinbase = address(field(j, "miner"), "miner");
    h.state_root = hash(j, "stateRoot");
    h.transactions_root = hash(j, "transactionsRoot");
    h.receipts_root = hash(j, "receiptsRoot");
    h.logs_bloom = bloom(j, "logsBloom");
    h.difficulty = u256(j, "difficulty");
    h.number = u64(j, "number");
    h.gas_limit = u64(j, "gasLimit");
    h.gas_used = u64(j, "gasUsed");
    h.timestamp = u64(j, "timestamp");
    h.extra_data = data(j, "extraData");
    h.mix_hash = hash(j, "mixHash");
    const bytes nonce = data(j, "nonce");
    if (nonce.size() != 8) throw FieldError("field nonce is not 8 bytes");
    std::copy(nonce.begin(), nonce.end(), h.nonce.begin());
    h.base_fee_per_gas = u256(j, "baseFeePerGas");
    h.withdrawals_root = hash(j, "withdrawalsRoot");
    h.blob_gas_used = u64(j, "blobGasUsed");
    h.excess_blob_gas = u64(j, "excessBlobGas");
    h.parent_beacon_block_root = hash(j, "parentBeaconBlockRoot");
    if (j.contains("hash") && h.hash() != hash(j, "hash"))
        throw FieldError("block " + std::to_string(h.number) + ": the rebuilt header does not hash to its hash");
    return h;
}

Transaction transaction_fields(const json& j) {
    Transaction tx;
    const uint64_t type = u64(j, "type");
    if (type > 3) throw FieldError("unknown transaction type " + std::to_string(type));
    tx.type = static_cast<TxType>(type);
    tx.nonce = u64(j, "nonce");
    tx.gas_limit = u64(j, "gas");
    const json& to = field(j, "to");
    if (!to.is_null()) tx.to = address(to, "to");
    tx.value = u256(j, "value");
    tx.data = data(j, "input");
    tx.r = u256(j, "r");
    tx.s = u256(j, "s");
    const uint256 v = u256(j, "v");
    if (tx.type == TxType::kLegacy) {
        tx.max_fee_per_gas = u256(j, "gasPrice");
        tx.max_priority_fee_per_gas = tx.max_fee_per_gas;
        // EIP-155: v = 35 + 2 * chain_id + parity, or 27 + parity for an unprotected transaction.
        if (v == uint256{27} || v == uint256{28}) {
            tx.y_parity = static_cast<uint8_t>(v.w[0] - 27);
        } else {
            if (v < uint256{35} || v > uint256{UINT64_MAX}) throw FieldError("bad legacy v");
            tx.chain_id = (v.w[0] - 35) / 2;
            tx.y_parity = static_cast<uint8_t>((v.w[0] - 35) % 2);
        }
        return tx;
    }
    tx.chain_id = u64(j, "chainId");
    if (v > uint256{1}) throw FieldError("bad y parity");
    tx.y_parity = static_cast<uint8_t>(v.w[0]);
    for (const json& e : field(j, "accessList")) {
        AccessListEntry entry;
        entry.address = address(field(e, "address"), "address");
        for (const json& k : field(e, "storageKeys")) {
            if (!k.is_string()) throw FieldError("bad storage key");
            auto h = Hash::from_hex(k.get<std::string>());
            if (!h) throw FieldError("bad storage key");
            entry.storage_keys.push_back(*h);
        }
        tx.access_list.push_back(std::move(entry));
    }
    if (tx.type == TxType::kAccessList) {
        tx.max_fee_per_gas = u256(j, "gasPrice");
        tx.max_priority_fee_per_gas = tx.max_fee_per_gas;
    } else {
        tx.max_fee_per_gas = u256(j, "maxFeePerGas");
        tx.max_priority_fee_per_gas = u256(j, "maxPriorityFeePerGas");
    }
    if (tx.type == TxType::kBlob) {
        tx.max_fee_per_blob_gas = u256(j, "maxFeePerBlobGas");
        for (const json& h : field(j, "blobVersionedHashes")) {
            auto v2 = h.is_string() ? Hash::from_hex(h.get<std::string>()) : std::nullopt;
            if (!v2) throw FieldError("bad blob versioned hash");
            tx.blob_versioned_hashes.push_back(*v2);
        }
    }
    if (j.contains("hash") && transaction_hash(tx) != hash(j, "hash"))
        throw FieldError("transaction " + str(j, "hash") + ": the rebuilt transaction does not hash to its hash");
    return tx;
}

Receipt receipt_fields(const json& j) {
    Receipt r;
    const uint64_t type = u64(j, "type");
    if (type > 3) throw FieldError("unknown receipt type");
    r.type = static_cast<TxType>(type);
    r.success = str(j, "status") == "0x1";
    r.cumulative_gas_used = u64(j, "cumulativeGasUsed");
    r.bloom = bloom(j, "logsBloom");
    for (const json& l : field(j, "logs")) {
        Log log;
        log.address = address(field(l, "address"), "address");
        for (const json& t : field(l, "topics")) {
            auto h = t.is_string() ? Hash::from_hex(t.get<std::string>()) : std::nullopt;
            if (!h) throw FieldError("bad log topic");
            log.topics.push_back(*h);
        }
        log.data = data(l, "data");
        r.logs.push_back(std::move(log));
    }
    return r;
}

}  // namespace

Result<Header> header_from_json(const json& j) {
    return guarded([&]() -> Result<Header> { return header_fields(j); });
}
Result<Transaction> transaction_from_json(const json& j) {
    return guarded([&]() -> Result<Transaction> { return transaction_fields(j); });
}
Result<Receipt> receipt_from_json(const json& j) {
    return guarded([&]() -> Result<Receipt> { return receipt_fields(j); });
}

struct RpcSource::Client {
    explicit Client(const std::string& base) : http(base) {}
    httplib::Client http;
};

RpcSource::~RpcSource() = default;

Result<std::unique_ptr<RpcSource>> RpcSource::open(const std::string& url) {
    return guarded([&]() -> Result<std::unique_ptr<RpcSource>> {
        std::unique_ptr<RpcSource> s(new RpcSource());
        s->url_ = url;
        // httplib wants scheme://host:port for the client and the path per request.
        const size_t scheme = url.find("://");
        const size_t slash = url.find('/', scheme == std::string::npos ? 0 : scheme + 3);
        const std::string base = slash == std::string::npos ? url : url.substr(0, slash);
        s->path_ = slash == std::string::npos ? "/" : url.substr(slash);
        s->client_ = std::make_unique<Client>(base);
        if (!s->client_->http.is_valid()) return fail_msg("bad RPC URL " + url);
        s->client_->http.set_connection_timeout(5);
        s->client_->http.set_read_timeout(30);
        auto probe = s->request("eth_blockNumber", json::array());
        if (!probe) return fail(probe.error());
        return s;
    });
}

Result<json> RpcSource::request(const std::string& method, json params) {
    return guarded([&]() -> Result<json> {
        const json req = {{"jsonrpc", "2.0"}, {"id", next_id_++}, {"method", method}, {"params", std::move(params)}};
        auto res = client_->http.Post(path_, req.dump(), "application/json");
        if (!res) return fail_msg("rpc " + url_ + ": " + method + ": " + httplib::to_string(res.error()));
        if (res->status != 200)
            return fail_msg("rpc " + url_ + ": " + method + ": HTTP " + std::to_string(res->status));
        json j = json::parse(res->body, nullptr, false);
        if (j.is_discarded()) return fail_msg("rpc " + url_ + ": " + method + ": the answer is not JSON");
        if (j.contains("error")) {
            const json& e = j["error"];
            std::string msg = e.is_object() && e.contains("message") && e["message"].is_string()
                                  ? e["message"].get<std::string>()
                                  : e.dump();
            return fail_msg("rpc " + method + ": " + msg);
        }
        if (!j.contains("result")) return fail_msg("rpc " + method + ": no result");
        return j["result"];
    });
}

Result<uint64_t> RpcSource::head_number() {
    auto r = request("eth_blockNumber", json::array());
    if (!r) return fail(r.error());
    return guarded([&]() -> Result<uint64_t> { return u64(json{{"n", *r}}, "n"); });
}

Result<std::optional<Block>> RpcSource::block_from(const json& j) {
    if (j.is_null()) return std::optional<Block>{};
    return guarded([&]() -> Result<std::optional<Block>> {
        Block b;
        b.header = header_fields(j);
        for (const json& t : field(j, "transactions")) b.transactions.push_back(transaction_fields(t));
        return std::optional<Block>{std::move(b)};
    });
}

Result<std::optional<Hash>> RpcSource::canonical_hash(uint64_t number) {
    auto r = request("eth_getBlockByNumber", {rpc::quantity(number), false});
    if (!r) return fail(r.error());
    if (r->is_null()) return std::optional<Hash>{};
    return guarded([&]() -> Result<std::optional<Hash>> { return std::optional<Hash>{hash(*r, "hash")}; });
}

Result<std::optional<Block>> RpcSource::block_by_hash(const Hash& h) {
    auto r = request("eth_getBlockByHash", {h.hex(), true});
    if (!r) return fail(r.error());
    return block_from(*r);
}

Result<std::optional<Block>> RpcSource::block_by_number(uint64_t number) {
    auto r = request("eth_getBlockByNumber", {rpc::quantity(number), true});
    if (!r) return fail(r.error());
    return block_from(*r);
}

Result<std::optional<std::vector<Receipt>>> RpcSource::receipts(const Block& block) {
    std::vector<Receipt> out;
    for (const Transaction& tx : block.transactions) {
        auto r = request("eth_getTransactionReceipt", {transaction_hash(tx).hex()});
        if (!r) return fail(r.error());
        if (r->is_null()) return std::optional<std::vector<Receipt>>{};
        auto rc = receipt_from_json(*r);
        if (!rc) return fail(rc.error());
        out.push_back(std::move(*rc));
    }
    return std::optional<std::vector<Receipt>>{std::move(out)};
}

Result<std::optional<TxLocation>> RpcSource::tx_location(const Hash& tx_hash) {
    auto r = request("eth_getTransactionByHash", {tx_hash.hex()});
    if (!r) return fail(r.error());
    if (r->is_null() || (*r)["blockNumber"].is_null()) return std::optional<TxLocation>{};
    return guarded([&]() -> Result<std::optional<TxLocation>> {
        return std::optional<TxLocation>{TxLocation{u64(*r, "blockNumber"), u64(*r, "transactionIndex")}};
    });
}

Result<AccountInfo> RpcSource::account(const Address& a) {
    AccountInfo info;
    auto balance = request("eth_getBalance", {a.hex(), "latest"});
    auto nonce = request("eth_getTransactionCount", {a.hex(), "latest"});
    auto code = request("eth_getCode", {a.hex(), "latest"});
    if (!balance) return fail(balance.error());
    if (!nonce) return fail(nonce.error());
    if (!code) return fail(code.error());
    return guarded([&]() -> Result<AccountInfo> {
        const json j = {{"b", *balance}, {"n", *nonce}, {"c", *code}};
        info.balance = u256(j, "b");
        info.nonce = u64(j, "n");
        info.code = data(j, "c");
        return info;
    });
}

Result<uint256> RpcSource::storage(const Address& a, const uint256& slot) {
    auto r = request("eth_getStorageAt", {a.hex(), to_hex_quantity(slot), "latest"});
    if (!r) return fail(r.error());
    return guarded([&]() -> Result<uint256> {
        const bytes b = data(json{{"v", *r}}, "v");
        return load_be(b);
    });
}

Result<CallResult> RpcSource::call(const Address& to, const bytes& input) {
    return guarded([&]() -> Result<CallResult> {
        const json req = {{"jsonrpc", "2.0"},
                          {"id", next_id_++},
                          {"method", "eth_call"},
                          {"params", {{{"to", to.hex()}, {"data", to_hex_0x(input)}}, "latest"}}};
        auto res = client_->http.Post(path_, req.dump(), "application/json");
        if (!res) return fail_msg("rpc " + url_ + ": eth_call: " + httplib::to_string(res.error()));
        json j = json::parse(res->body, nullptr, false);
        if (j.is_discarded()) return fail_msg("rpc eth_call: the answer is not JSON");
        // geth: a reverted call is error 3 with the revert data in `data`.
        if (j.contains("error")) {
            const json& e = j["error"];
            if (e.is_object() && e.contains("code") && e["code"] == 3) {
                CallResult out;
                if (e.contains("data") && e["data"].is_string())
                    if (auto d = from_hex(e["data"].get<std::string>())) out.output = std::move(*d);
                return out;
            }
            return fail_msg("rpc eth_call: " + e.dump());
        }
        return CallResult{true, data(j, "result")};
    });
}

}  // namespace swarm::chain::ledger
