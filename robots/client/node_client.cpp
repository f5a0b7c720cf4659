#include "robots/client/node_client.hpp"

#include <charconv>
#include <nlohmann/json.hpp>

namespace swarm::robots {

namespace {

using nlohmann::json;

ClientFailure bad(std::string message) { return {ClientError::kBadResponse, std::move(message), 0}; }

std::string quantity(uint64_t v) {
    char buf[20];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, 16);
    std::string s("0x");
    s.append(buf, r.ptr);
    return s;
}

/// A JSON-RPC quantity ("0x1a"). Throws on anything else (caught by the caller's try).
uint64_t parse_quantity(const json& j, const char* what) {
    if (!j.is_string()) throw std::runtime_error(std::string(what) + ": not a quantity string");
    const std::string& s = j.get_ref<const std::string&>();
    if (s.size() < 3 || s[0] != '0' || (s[1] != 'x' && s[1] != 'X')) {
        throw std::runtime_error(std::string(what) + ": bad quantity '" + s + "'");
    }
    uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data() + 2, s.data() + s.size(), v, 16);
    if (ec != std::errc{} || end != s.data() + s.size()) {
        throw std::runtime_error(std::string(what) + ": bad quantity '" + s + "'");
    }
    return v;
}

Hash parse_hash(const json& j, const char* what) {
    if (!j.is_string()) throw std::runtime_error(std::string(what) + ": not a hash string");
    auto h = Hash::from_hex(j.get_ref<const std::string&>());
    if (!h) throw std::runtime_error(std::string(what) + ": bad hash");
    return *h;
}

Address parse_address(const json& j, const char* what) {
    if (!j.is_string()) throw std::runtime_error(std::string(what) + ": not an address string");
    auto a = Address::from_hex(j.get_ref<const std::string&>());
    if (!a) throw std::runtime_error(std::string(what) + ": bad address");
    return *a;
}

bytes parse_data(const json& j, const char* what) {
    if (!j.is_string()) throw std::runtime_error(std::string(what) + ": not a data string");
    auto b = from_hex(j.get_ref<const std::string&>());
    if (!b) throw std::runtime_error(std::string(what) + ": bad hex data");
    return *b;
}

LogEntry parse_log(const json& j) {
    LogEntry e;
    e.address = parse_address(j.at("address"), "log.address");
    for (const json& t : j.at("topics")) e.topics.push_back(parse_hash(t, "log.topics"));
    e.data = parse_data(j.at("data"), "log.data");
    e.block_number = parse_quantity(j.at("blockNumber"), "log.blockNumber");
    e.block_hash = parse_hash(j.at("blockHash"), "log.blockHash");
    e.tx_hash = parse_hash(j.at("transactionHash"), "log.transactionHash");
    e.log_index = parse_quantity(j.at("logIndex"), "log.logIndex");
    if (j.contains("removed") && j.at("removed").is_boolean()) e.removed = j.at("removed").get<bool>();
    return e;
}

BlockInfo parse_block(const json& j) {
    BlockInfo b;
    b.number = parse_quantity(j.at("number"), "block.number");
    b.hash = parse_hash(j.at("hash"), "block.hash");
    b.parent_hash = parse_hash(j.at("parentHash"), "block.parentHash");
    return b;
}

/// Runs `f(result_json)` and turns any exception into kBadResponse naming the method.
template <class T, class F>
ClientResult<T> decode(std::string_view method, const std::string& result, F&& f) {
    try {
        const json j = json::parse(result);
        return f(j);
    } catch (const std::exception& e) {
        return fail(bad(std::string(method) + ": " + e.what()));
    }
}

}  // namespace

std::string_view to_string(ClientError e) noexcept {
    switch (e) {
        case ClientError::kUnreachable: return "node unreachable";
        case ClientError::kRpcError: return "rpc error";
        case ClientError::kReverted: return "execution reverted";
        case ClientError::kBadResponse: return "bad response";
        case ClientError::kSigning: return "signing failed";
        case ClientError::kAbi: return "abi error";
    }
    return "unknown client error";
}

std::string to_string(const ClientFailure& f) {
    std::string s(to_string(f.code));
    if (f.code == ClientError::kRpcError || f.code == ClientError::kReverted) {
        s += ' ';
        s += std::to_string(f.rpc_code);
    }
    if (!f.message.empty()) {
        s += ": ";
        s += f.message;
    }
    return s;
}

ClientResult<std::string> NodeClient::request(std::string_view method, const std::string& params_json) {
    const uint64_t id = next_id_++;
    std::string body = R"({"jsonrpc":"2.0","id":)" + std::to_string(id) + R"(,"method":")" + std::string(method) +
                       R"(","params":)" + params_json + "}";
    auto response = transport_.post(body);
    if (!response) return fail(ClientFailure{ClientError::kUnreachable, response.error().message, 0});
    try {
        const json j = json::parse(*response);
        if (!j.is_object()) return fail(bad(std::string(method) + ": response is not an object"));
        if (auto it = j.find("error"); it != j.end() && !it->is_null()) {
            ClientFailure f{ClientError::kRpcError, "", 0};
            if (it->contains("code") && it->at("code").is_number_integer()) f.rpc_code = it->at("code").get<int64_t>();
            if (it->contains("message") && it->at("message").is_string()) f.message = it->at("message").get<std::string>();
            if (f.rpc_code == 3) f.code = ClientError::kReverted;
            return fail(std::move(f));
        }
        auto it = j.find("result");
        if (it == j.end()) return fail(bad(std::string(method) + ": response has no result"));
        return it->dump();
    } catch (const std::exception& e) {
        return fail(bad(std::string(method) + ": " + e.what()));
    }
}

ClientResult<uint64_t> NodeClient::chain_id() {
    auto r = request("eth_chainId", "[]");
    if (!r) return fail(r.error());
    return decode<uint64_t>("eth_chainId", *r, [](const json& j) { return parse_quantity(j, "chain id"); });
}

ClientResult<uint64_t> NodeClient::block_number() {
    auto r = request("eth_blockNumber", "[]");
    if (!r) return fail(r.error());
    return decode<uint64_t>("eth_blockNumber", *r, [](const json& j) { return parse_quantity(j, "block number"); });
}

ClientResult<std::optional<BlockInfo>> NodeClient::block_by_number(uint64_t number) {
    auto r = request("eth_getBlockByNumber", R"([")" + quantity(number) + R"(",false])");
    if (!r) return fail(r.error());
    return decode<std::optional<BlockInfo>>("eth_getBlockByNumber", *r, [](const json& j) -> std::optional<BlockInfo> {
        if (j.is_null()) return std::nullopt;
        return parse_block(j);
    });
}

ClientResult<BlockInfo> NodeClient::latest_block() {
    auto r = request("eth_getBlockByNumber", R"(["latest",false])");
    if (!r) return fail(r.error());
    return decode<BlockInfo>("eth_getBlockByNumber", *r, [](const json& j) {
        if (j.is_null()) throw std::runtime_error("no latest block");
        return parse_block(j);
    });
}

ClientResult<uint64_t> NodeClient::transaction_count(const Address& address, std::string_view tag) {
    auto r = request("eth_getTransactionCount", R"([")" + address.hex() + R"(",")" + std::string(tag) + R"("])");
    if (!r) return fail(r.error());
    return decode<uint64_t>("eth_getTransactionCount", *r, [](const json& j) { return parse_quantity(j, "nonce"); });
}

ClientResult<Hash> NodeClient::send_raw_transaction(bytes_view raw) {
    auto r = request("eth_sendRawTransaction", R"([")" + to_hex_0x(raw) + R"("])");
    if (!r) return fail(r.error());
    return decode<Hash>("eth_sendRawTransaction", *r, [](const json& j) { return parse_hash(j, "tx hash"); });
}

ClientResult<std::optional<ReceiptInfo>> NodeClient::transaction_receipt(const Hash& tx_hash) {
    auto r = request("eth_getTransactionReceipt", R"([")" + tx_hash.hex() + R"("])");
    if (!r) return fail(r.error());
    return decode<std::optional<ReceiptInfo>>(
        "eth_getTransactionReceipt", *r, [](const json& j) -> std::optional<ReceiptInfo> {
            if (j.is_null()) return std::nullopt;
            ReceiptInfo info;
            info.tx_hash = parse_hash(j.at("transactionHash"), "receipt.transactionHash");
            info.block_number = parse_quantity(j.at("blockNumber"), "receipt.blockNumber");
            info.block_hash = parse_hash(j.at("blockHash"), "receipt.blockHash");
            info.success = parse_quantity(j.at("status"), "receipt.status") == 1;
            for (const json& l : j.at("logs")) info.logs.push_back(parse_log(l));
            return info;
        });
}

ClientResult<bytes> NodeClient::call(const Address& to, bytes_view data, const std::optional<Address>& from) {
    json tx = {{"to", to.hex()}, {"data", to_hex_0x(data)}};
    if (from) tx["from"] = from->hex();
    auto r = request("eth_call", json::array({tx, "latest"}).dump());
    if (!r) return fail(r.error());
    return decode<bytes>("eth_call", *r, [](const json& j) { return parse_data(j, "call result"); });
}

ClientResult<std::vector<LogEntry>> NodeClient::get_logs(const LogFilter& filter) {
    json f = {{"fromBlock", quantity(filter.from_block)}, {"toBlock", quantity(filter.to_block)}};
    if (filter.address) f["address"] = filter.address->hex();
    if (!filter.topics.empty()) {
        json topics = json::array();
        for (const auto& t : filter.topics) topics.push_back(t ? json(t->hex()) : json(nullptr));
        f["topics"] = std::move(topics);
    }
    auto r = request("eth_getLogs", json::array({f}).dump());
    if (!r) return fail(r.error());
    return decode<std::vector<LogEntry>>("eth_getLogs", *r, [](const json& j) {
        std::vector<LogEntry> out;
        for (const json& l : j) out.push_back(parse_log(l));
        return out;
    });
}

}  // namespace swarm::robots
