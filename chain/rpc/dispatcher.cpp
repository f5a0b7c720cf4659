#include "chain/rpc/dispatcher.hpp"

#include <algorithm>
#include <exception>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "chain/execution/sender_cache.hpp"
#include "chain/execution/transition.hpp"
#include "chain/rpc/call.hpp"
#include "chain/rpc/encode.hpp"
#include "vm/crypto/keccak.hpp"

#ifndef SWARM_VERSION
#define SWARM_VERSION "0.0.0"
#endif

namespace swarm::chain::rpc {

using nlohmann::json;

namespace {

// JSON-RPC 2.0 section 5.1 and EIP-1474.
constexpr int kParseError = -32700;
constexpr int kInvalidRequest = -32600;
constexpr int kMethodNotFound = -32601;
constexpr int kInvalidParams = -32602;
constexpr int kInternalError = -32603;
constexpr int kServerError = -32000;
constexpr int kLimitExceeded = -32005;
/// geth: a reverted call is error 3 with the revert data in `data`.
constexpr int kExecutionReverted = 3;

/// geth's txMaxSize: larger raw transactions are refused before decoding.
constexpr size_t kMaxRawTransactionBytes = 128 * 1024;

/// An error answer; thrown inside a method, caught in handle_one().
struct RpcError {
    int code;
    std::string message;
    json data;  // null: no `data` member
};

[[noreturn]] void throw_error(int code, std::string message, json data = nullptr) {
    throw RpcError{code, std::move(message), std::move(data)};
}
[[noreturn]] void bad_params(const std::string& message) {
    throw_error(kInvalidParams, "invalid argument: " + message);
}

std::string dump(const json& j) {
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

json error_response(const json& id, int code, std::string message, const json& data = nullptr) {
    json err = {{"code", code}, {"message", std::move(message)}};
    if (!data.is_null()) err["data"] = data;
    return {{"jsonrpc", "2.0"}, {"id", id}, {"error", std::move(err)}};
}

bool is_hex_digit(char c) noexcept {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

/// The string value of `j` with a 0x prefix and only hex digits after it, else an invalid-params error.
std::string_view hex_string(const json& j, const char* what) {
    if (!j.is_string()) bad_params(std::string(what) + ": expected a 0x-prefixed hex string");
    const std::string& s = j.get_ref<const std::string&>();
    if (s.size() < 2 || s[0] != '0' || (s[1] != 'x' && s[1] != 'X'))
        bad_params(std::string(what) + ": hex string without 0x prefix");
    for (size_t i = 2; i < s.size(); ++i)
        if (!is_hex_digit(s[i])) bad_params(std::string(what) + ": invalid hex digit");
    return s;
}

/// A JSON-RPC quantity: 0x followed by minimal hex digits ("0x0" for zero), as geth's hexutil is strict.
uint256 parse_quantity(const json& j, const char* what) {
    const std::string_view s = hex_string(j, what);
    if (s.size() == 2) bad_params(std::string(what) + ": empty hex number");
    if (s.size() > 3 && s[2] == '0') bad_params(std::string(what) + ": hex number with leading zero digits");
    if (s.size() > 66) bad_params(std::string(what) + ": hex number larger than 256 bits");
    auto v = parse_uint256(s);
    if (!v) bad_params(std::string(what) + ": invalid hex number");
    return *v;
}

uint64_t parse_u64(const json& j, const char* what) {
    const uint256 v = parse_quantity(j, what);
    if (!v.fits64()) bad_params(std::string(what) + ": hex number larger than 64 bits");
    return v.w[0];
}

bytes parse_data(const json& j, const char* what) {
    const std::string_view s = hex_string(j, what);
    if (s.size() % 2 != 0) bad_params(std::string(what) + ": hex string of odd length");
    auto b = from_hex(s);
    if (!b) bad_params(std::string(what) + ": invalid hex data");
    return *b;
}

Address parse_address(const json& j, const char* what) {
    const bytes b = parse_data(j, what);
    if (b.size() != 20) bad_params(std::string(what) + ": an address is 20 bytes");
    return Address::from_view(b);
}

Hash parse_hash(const json& j, const char* what) {
    const bytes b = parse_data(j, what);
    if (b.size() != 32) bad_params(std::string(what) + ": a hash is 32 bytes");
    return Hash::from_view(b);
}

bool parse_bool(const json& j, const char* what) {
    if (!j.is_boolean()) bad_params(std::string(what) + ": expected a boolean");
    return j.get<bool>();
}

/// The i-th positional parameter, or null when absent.
const json& param(const json& params, size_t i) {
    static const json kNull = nullptr;
    return i < params.size() ? params[i] : kNull;
}

void max_params(const json& params, size_t n) {
    if (params.size() > n) bad_params("too many arguments, want at most " + std::to_string(n));
}

void min_params(const json& params, size_t n) {
    if (params.size() < n) bad_params("missing value for required argument " + std::to_string(params.size()));
}

/// A block tag or number; null means "latest". Returns the number (it may lie above the head).
uint64_t block_number(const Blockchain& chain, const json& tag) {
    if (tag.is_null()) return chain.head().number;
    if (tag.is_string()) {
        const auto& s = tag.get_ref<const std::string&>();
        // A swarm chain has immediate finality for RPC purposes: safe and finalized are the head, and the
        // pending block is the head too (the pool is not executed speculatively).
        if (s == "latest" || s == "pending" || s == "safe" || s == "finalized") return chain.head().number;
        if (s == "earliest") return 0;
    }
    return parse_u64(tag, "block number");
}

/// The state argument of balance/nonce/code/storage/call: only the head state is served.
void require_head_state(const Blockchain& chain, const json& tag) {
    const Header head = chain.head();
    if (tag.is_object()) {
        // EIP-1898: { "blockNumber": q } or { "blockHash": h }.
        if (tag.contains("blockHash")) {
            if (parse_hash(tag["blockHash"], "blockHash") != head.hash())
                throw_error(kServerError, "historical state is not available (only the head block's)");
            return;
        }
        if (tag.contains("blockNumber")) {
            if (block_number(chain, tag["blockNumber"]) != head.number)
                throw_error(kServerError, "historical state is not available (only the head block's)");
            return;
        }
        bad_params("block object without blockNumber or blockHash");
    }
    const uint64_t n = block_number(chain, tag);
    if (n > head.number) throw_error(kServerError, "header not found");
    if (n != head.number) throw_error(kServerError, "historical state is not available (only the head block's)");
}

std::optional<uint256> optional_quantity(const json& obj, const char* key) {
    if (!obj.contains(key) || obj[key].is_null()) return std::nullopt;
    return parse_quantity(obj[key], key);
}

CallRequest parse_call(const json& obj) {
    if (!obj.is_object()) bad_params("call: expected a transaction object");
    CallRequest r;
    if (obj.contains("from") && !obj["from"].is_null()) r.from = parse_address(obj["from"], "from");
    if (obj.contains("to") && !obj["to"].is_null()) r.to = parse_address(obj["to"], "to");
    if (obj.contains("gas") && !obj["gas"].is_null()) r.gas = parse_u64(obj["gas"], "gas");
    r.gas_price = optional_quantity(obj, "gasPrice");
    r.max_fee_per_gas = optional_quantity(obj, "maxFeePerGas");
    r.max_priority_fee_per_gas = optional_quantity(obj, "maxPriorityFeePerGas");
    if (r.gas_price && (r.max_fee_per_gas || r.max_priority_fee_per_gas))
        bad_params("both gasPrice and (maxFeePerGas or maxPriorityFeePerGas) specified");
    r.value = optional_quantity(obj, "value").value_or(uint256{});
    const bool has_input = obj.contains("input") && !obj["input"].is_null();
    const bool has_data = obj.contains("data") && !obj["data"].is_null();
    if (has_input) r.data = parse_data(obj["input"], "input");
    if (has_data) {
        bytes d = parse_data(obj["data"], "data");
        if (has_input && d != r.data) bad_params("both \"data\" and \"input\" are set and not equal");
        r.data = std::move(d);
    }
    if (obj.contains("accessList") && !obj["accessList"].is_null()) {
        const json& list = obj["accessList"];
        if (!list.is_array()) bad_params("accessList: expected an array");
        for (const auto& e : list) {
            if (!e.is_object() || !e.contains("address")) bad_params("accessList: expected {address, storageKeys}");
            AccessListEntry entry;
            entry.address = parse_address(e["address"], "accessList address");
            if (e.contains("storageKeys") && !e["storageKeys"].is_null()) {
                if (!e["storageKeys"].is_array()) bad_params("accessList: storageKeys must be an array");
                for (const auto& k : e["storageKeys"]) entry.storage_keys.push_back(parse_hash(k, "storage key"));
            }
            r.access_list.push_back(std::move(entry));
        }
    }
    return r;
}

/// "execution reverted: <reason>" when the revert data is an ABI Error(string), else "execution reverted".
std::string revert_message(bytes_view data) {
    std::string msg = "execution reverted";
    // Error(string) = 0x08c379a0 || abi(offset, length, bytes).
    if (data.size() < 4 + 64 || data[0] != 0x08 || data[1] != 0xc3 || data[2] != 0x79 || data[3] != 0xa0) return msg;
    const bytes_view body = data.substr(4);
    const uint256 offset = load_be(body.substr(0, 32));
    if (!offset.fits64() || offset.w[0] > body.size() - 32) return msg;
    const uint256 length = load_be(body.substr(offset.w[0], 32));
    const uint64_t start = offset.w[0] + 32;
    if (!length.fits64() || length.w[0] > body.size() - start) return msg;
    const bytes_view reason = body.substr(start, length.w[0]);
    return msg + ": " + std::string(reason.begin(), reason.end());
}

/// One block's view for filters: the address/topic criteria of eth_getLogs.
struct LogFilter {
    std::vector<Address> addresses;         // empty: any
    std::vector<std::vector<Hash>> topics;  // per position; an empty list is a wildcard

    bool bloom_may_match(const Bloom& bloom) const {
        if (!addresses.empty() &&
            std::none_of(addresses.begin(), addresses.end(), [&](const Address& a) { return bloom.may_contain(a); }))
            return false;
        for (const auto& alternatives : topics) {
            if (alternatives.empty()) continue;
            if (std::none_of(alternatives.begin(), alternatives.end(),
                             [&](const Hash& t) { return bloom.may_contain(t); }))
                return false;
        }
        return true;
    }

    bool matches(const Log& log) const {
        if (!addresses.empty() && std::find(addresses.begin(), addresses.end(), log.address) == addresses.end())
            return false;
        // geth: a filter with more topic positions than the log has never matches it.
        if (topics.size() > log.topics.size()) return false;
        for (size_t i = 0; i < topics.size(); ++i) {
            if (topics[i].empty()) continue;
            if (std::find(topics[i].begin(), topics[i].end(), log.topics[i]) == topics[i].end()) return false;
        }
        return true;
    }
};

LogFilter parse_log_filter(const json& f) {
    LogFilter filter;
    if (f.contains("address") && !f["address"].is_null()) {
        const json& a = f["address"];
        if (a.is_array()) {
            for (const auto& x : a) filter.addresses.push_back(parse_address(x, "address"));
        } else {
            filter.addresses.push_back(parse_address(a, "address"));
        }
    }
    if (f.contains("topics") && !f["topics"].is_null()) {
        const json& t = f["topics"];
        if (!t.is_array()) bad_params("topics: expected an array");
        if (t.size() > 4) bad_params("topics: at most 4 positions");
        for (const auto& pos : t) {
            std::vector<Hash> alternatives;
            if (pos.is_array()) {
                bool wildcard = false;
                for (const auto& x : pos) {
                    if (x.is_null())
                        wildcard = true;
                    else
                        alternatives.push_back(parse_hash(x, "topic"));
                }
                if (wildcard) alternatives.clear();
            } else if (!pos.is_null()) {
                alternatives.push_back(parse_hash(pos, "topic"));
            }
            filter.topics.push_back(std::move(alternatives));
        }
    }
    return filter;
}

}  // namespace

/// The method implementations (a friend of Dispatcher so that it reaches the chain and options).
class Methods {
  public:
    using Fn = json (*)(const Dispatcher&, const json&);

    static const std::map<std::string, Fn, std::less<>>& table() {
        static const std::map<std::string, Fn, std::less<>> kTable = {
            {"eth_chainId", &chain_id},
            {"net_version", &net_version},
            {"net_listening", &net_listening},
            {"net_peerCount", &net_peer_count},
            {"web3_clientVersion", &client_version},
            {"eth_syncing", &syncing},
            {"eth_accounts", &accounts},
            {"eth_blockNumber", &block_number_method},
            {"eth_getBlockByNumber", &block_by_number},
            {"eth_getBlockByHash", &block_by_hash},
            {"eth_getBlockTransactionCountByNumber", &tx_count_by_number},
            {"eth_getBlockTransactionCountByHash", &tx_count_by_hash},
            {"eth_getTransactionByHash", &transaction_by_hash},
            {"eth_getTransactionReceipt", &transaction_receipt},
            {"eth_getTransactionCount", &transaction_count},
            {"eth_getBalance", &balance},
            {"eth_getCode", &code},
            {"eth_getStorageAt", &storage_at},
            {"eth_call", &call_method},
            {"eth_estimateGas", &estimate_gas_method},
            {"eth_sendRawTransaction", &send_raw_transaction},
            {"eth_getLogs", &get_logs},
            {"eth_gasPrice", &gas_price},
            {"eth_maxPriorityFeePerGas", &max_priority_fee},
            {"eth_feeHistory", &fee_history},
            {"clique_getSigners", &clique_signers},
        };
        return kTable;
    }

  private:
    static json chain_id(const Dispatcher& d, const json& p) {
        max_params(p, 0);
        return quantity(d.chain_.config().chain_id);
    }
    static json net_version(const Dispatcher& d, const json& p) {
        max_params(p, 0);
        return std::to_string(d.chain_.config().chain_id);
    }
    static json net_listening(const Dispatcher&, const json& p) {
        max_params(p, 0);
        return true;
    }
    static json net_peer_count(const Dispatcher& d, const json& p) {
        max_params(p, 0);
        return quantity(d.peer_count_ ? d.peer_count_() : 0);
    }
    static json client_version(const Dispatcher& d, const json& p) {
        max_params(p, 0);
        return d.options_.client_version;
    }
    static json syncing(const Dispatcher&, const json& p) {
        max_params(p, 0);
        return false;
    }
    static json accounts(const Dispatcher&, const json& p) {
        max_params(p, 0);
        return json::array();
    }
    static json block_number_method(const Dispatcher& d, const json& p) {
        max_params(p, 0);
        return quantity(d.chain_.head().number);
    }

    static json block_result(const Dispatcher& d, const std::optional<Block>& b, bool full) {
        if (!b) return nullptr;
        return block_json(*b, d.chain_.total_difficulty(b->hash()).value_or(uint256{}), full);
    }
    static json block_by_number(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 2);
        const uint64_t n = block_number(d.chain_, p[0]);
        const bool full = p.size() > 1 && !p[1].is_null() && parse_bool(p[1], "full transactions");
        return block_result(d, d.chain_.block_by_number(n), full);
    }
    static json block_by_hash(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 2);
        const Hash h = parse_hash(p[0], "block hash");
        const bool full = p.size() > 1 && !p[1].is_null() && parse_bool(p[1], "full transactions");
        return block_result(d, d.chain_.block_by_hash(h), full);
    }
    static json tx_count_by_number(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 1);
        auto b = d.chain_.block_by_number(block_number(d.chain_, p[0]));
        return b ? json(quantity(b->transactions.size())) : json(nullptr);
    }
    static json tx_count_by_hash(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 1);
        auto b = d.chain_.block_by_hash(parse_hash(p[0], "block hash"));
        return b ? json(quantity(b->transactions.size())) : json(nullptr);
    }

    static json transaction_by_hash(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 1);
        const Hash h = parse_hash(p[0], "transaction hash");
        auto loc = d.chain_.tx_lookup(h);
        if (!loc) return nullptr;
        auto b = d.chain_.block_by_hash(loc->block_hash);
        if (!b || loc->index >= b->transactions.size()) return nullptr;
        return transaction_json(b->transactions[loc->index],
                                TxPosition{loc->block_hash, loc->block_number, loc->index, b->header.base_fee_per_gas});
    }
    static json transaction_receipt(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 1);
        const Hash h = parse_hash(p[0], "transaction hash");
        auto loc = d.chain_.tx_lookup(h);
        if (!loc) return nullptr;
        auto b = d.chain_.block_by_hash(loc->block_hash);
        auto receipts = d.chain_.receipts(loc->block_hash);
        if (!b || !receipts || loc->index >= b->transactions.size() || receipts->size() != b->transactions.size())
            return nullptr;
        return receipt_json(*b, *receipts, loc->index);
    }

    static json transaction_count(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 2);
        const Address a = parse_address(p[0], "address");
        const json& tag = param(p, 1);
        if (tag.is_string() && tag.get_ref<const std::string&>() == "pending") {
            uint64_t n = d.chain_.nonce(a);
            if (d.submitter_ != nullptr) n = std::max(n, d.submitter_->pending_nonce(a).value_or(0));
            return quantity(n);
        }
        require_head_state(d.chain_, tag);
        return quantity(d.chain_.nonce(a));
    }
    static json balance(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 2);
        const Address a = parse_address(p[0], "address");
        require_head_state(d.chain_, param(p, 1));
        return to_hex_quantity(d.chain_.balance(a));
    }
    static json code(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 2);
        const Address a = parse_address(p[0], "address");
        require_head_state(d.chain_, param(p, 1));
        return to_hex_0x(d.chain_.code(a));
    }
    static json storage_at(const Dispatcher& d, const json& p) {
        min_params(p, 2);
        max_params(p, 3);
        const Address a = parse_address(p[0], "address");
        // geth accepts any hex of at most 32 bytes as a slot (leading zeros allowed).
        const std::string_view s = hex_string(p[1], "storage slot");
        if (s.size() == 2 || s.size() > 66) bad_params("storage slot: hex string of 1 to 64 digits expected");
        const auto slot = parse_uint256(s);
        if (!slot) bad_params("storage slot: invalid hex");
        require_head_state(d.chain_, param(p, 2));
        return to_hex_0x(to_be_bytes(d.chain_.storage(a, *slot)));
    }

    static json call_method(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 3);  // geth accepts a state-override object third; overrides are not supported
        const CallRequest req = parse_call(p[0]);
        require_head_state(d.chain_, param(p, 1));
        if (p.size() > 2 && !p[2].is_null()) bad_params("state overrides are not supported");
        auto r = call(d.chain_, req);
        if (!r) throw_error(kServerError, r.error());
        if (r->status == vm::StatusCode::revert)
            throw_error(kExecutionReverted, revert_message(r->output), to_hex_0x(r->output));
        if (r->status != vm::StatusCode::success) throw_error(kServerError, vm::to_string(r->status));
        return to_hex_0x(r->output);
    }
    static json estimate_gas_method(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 2);
        const CallRequest req = parse_call(p[0]);
        require_head_state(d.chain_, param(p, 1));
        auto r = estimate_gas(d.chain_, req);
        if (!r) {
            if (r.error().reverted)
                throw_error(kExecutionReverted, revert_message(r.error().revert_data),
                            to_hex_0x(r.error().revert_data));
            throw_error(kServerError, r.error().message);
        }
        return quantity(*r);
    }

    static json send_raw_transaction(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 1);
        const bytes raw = parse_data(p[0], "raw transaction");
        if (raw.size() > kMaxRawTransactionBytes) throw_error(kServerError, "oversized data");
        auto tx = decode_transaction(raw);
        if (!tx) throw_error(kServerError, "invalid transaction: " + std::string(to_string(tx.error())));
        const uint64_t chain_id = d.chain_.config().chain_id;
        // geth refuses unprotected transactions over RPC by default: they replay on every chain.
        if (!tx->chain_id) throw_error(kServerError, "only replay-protected (EIP-155) transactions allowed over RPC");
        if (*tx->chain_id != chain_id)
            throw_error(kServerError, "invalid chain id: have " + std::to_string(*tx->chain_id) + ", want " +
                                          std::to_string(chain_id));
        if (auto c = check_transaction(*tx, chain_id); !c) throw_error(kServerError, std::string(to_string(c.error())));
        // Through the shared memo: the mempool's admission then does not recover the sender a second time.
        if (auto s = SenderCache::global().recover(*tx, keccak256(raw)); !s)
            throw_error(kServerError, "invalid sender: " + std::string(to_string(s.error())));
        if (d.submitter_ == nullptr) throw_error(kServerError, "transaction pool unavailable");
        auto h = d.submitter_->submit(*tx, raw);
        if (!h) throw_error(kServerError, h.error());
        return h->hex();
    }

    static json get_logs(const Dispatcher& d, const json& p) {
        min_params(p, 1);
        max_params(p, 1);
        const json& f = p[0];
        if (!f.is_object()) bad_params("filter: expected an object");
        const LogFilter filter = parse_log_filter(f);
        const uint64_t head = d.chain_.head().number;
        std::vector<Block> blocks;
        if (f.contains("blockHash") && !f["blockHash"].is_null()) {
            if ((f.contains("fromBlock") && !f["fromBlock"].is_null()) ||
                (f.contains("toBlock") && !f["toBlock"].is_null()))
                bad_params("cannot specify both blockHash and fromBlock/toBlock");
            auto b = d.chain_.block_by_hash(parse_hash(f["blockHash"], "blockHash"));
            if (!b) throw_error(kServerError, "unknown block");
            blocks.push_back(std::move(*b));
        } else {
            const uint64_t from = block_number(d.chain_, f.contains("fromBlock") ? f["fromBlock"] : json(nullptr));
            uint64_t to = block_number(d.chain_, f.contains("toBlock") ? f["toBlock"] : json(nullptr));
            if (from > to) bad_params("invalid block range: fromBlock > toBlock");
            if (from > head) return json::array();
            to = std::min(to, head);
            if (to - from >= d.options_.max_log_block_range)
                throw_error(kLimitExceeded,
                            "query exceeds max block range " + std::to_string(d.options_.max_log_block_range));
            json out = json::array();
            // Stream block by block so that a wide range never holds every block at once.
            for (uint64_t n = from; n <= to; ++n) {
                auto b = d.chain_.block_by_number(n);
                if (!b) break;
                collect_logs(d, *b, filter, out);
            }
            return out;
        }
        json out = json::array();
        for (const auto& b : blocks) collect_logs(d, b, filter, out);
        return out;
    }
    static void collect_logs(const Dispatcher& d, const Block& b, const LogFilter& filter, json& out) {
        if (!filter.bloom_may_match(b.header.logs_bloom)) return;
        const Hash hash = b.hash();
        auto receipts = d.chain_.receipts(hash);
        if (!receipts) return;
        uint64_t log_index = 0;
        for (size_t i = 0; i < receipts->size() && i < b.transactions.size(); ++i) {
            const Hash tx_hash = transaction_hash(b.transactions[i]);
            for (const auto& log : (*receipts)[i].logs) {
                if (filter.matches(log)) {
                    if (out.size() >= d.options_.max_logs)
                        throw_error(kLimitExceeded,
                                    "query returned more than " + std::to_string(d.options_.max_logs) + " results");
                    out.push_back(log_json(log, hash, b.header.number, tx_hash, i, log_index));
                }
                ++log_index;
            }
        }
    }

    static json gas_price(const Dispatcher& d, const json& p) {
        max_params(p, 0);
        return to_hex_quantity(d.chain_.head().base_fee_per_gas + d.options_.suggested_priority_fee);
    }
    static json max_priority_fee(const Dispatcher& d, const json& p) {
        max_params(p, 0);
        return to_hex_quantity(d.options_.suggested_priority_fee);
    }

    static json fee_history(const Dispatcher& d, const json& p) {
        min_params(p, 2);
        max_params(p, 3);
        uint64_t count = 0;
        if (p[0].is_number_unsigned())
            count = p[0].get<uint64_t>();
        else if (p[0].is_string())
            count = parse_u64(p[0], "block count");
        else
            bad_params("block count: expected a number");
        count = std::min(count, d.options_.max_fee_history);
        const uint64_t head = d.chain_.head().number;
        const uint64_t newest = std::min(block_number(d.chain_, p[1]), head);
        if (block_number(d.chain_, p[1]) > head) throw_error(kServerError, "requested block is beyond the head");
        std::vector<uint64_t> percentiles_x100;  // fixed point: 100 = 1 %
        const json& ps = param(p, 2);
        if (!ps.is_null()) {
            if (!ps.is_array()) bad_params("reward percentiles: expected an array");
            if (ps.size() > 100) bad_params("reward percentiles: at most 100");
            uint64_t previous = 0;
            for (const auto& x : ps) {
                if (!x.is_number()) bad_params("reward percentiles: expected numbers");
                const double v = x.get<double>();
                if (!(v >= 0.0 && v <= 100.0)) bad_params("reward percentile out of range [0, 100]");
                const auto fixed = static_cast<uint64_t>(v * 100.0 + 0.5);
                if (fixed < previous) bad_params("reward percentiles must be ascending");
                previous = fixed;
                percentiles_x100.push_back(fixed);
            }
        }
        json result = {{"oldestBlock", quantity(0)},
                       {"baseFeePerGas", json::array()},
                       {"gasUsedRatio", json::array()},
                       {"baseFeePerBlobGas", json::array()},
                       {"blobGasUsedRatio", json::array()}};
        if (count == 0) return result;
        count = std::min(count, newest + 1);
        const uint64_t oldest = newest + 1 - count;
        result["oldestBlock"] = quantity(oldest);
        json rewards = json::array();
        for (uint64_t n = oldest; n <= newest; ++n) {
            auto b = d.chain_.block_by_number(n);
            if (!b) throw_error(kInternalError, "missing canonical block " + std::to_string(n));
            const Header& h = b->header;
            result["baseFeePerGas"].push_back(to_hex_quantity(h.base_fee_per_gas));
            result["baseFeePerBlobGas"].push_back(to_hex_quantity(blob_base_fee(h.excess_blob_gas)));
            result["gasUsedRatio"].push_back(
                h.gas_limit == 0 ? 0.0 : static_cast<double>(h.gas_used) / static_cast<double>(h.gas_limit));
            result["blobGasUsedRatio"].push_back(static_cast<double>(h.blob_gas_used) /
                                                 static_cast<double>(kMaxBlobGasPerBlock));
            if (!percentiles_x100.empty()) rewards.push_back(block_rewards(d, *b, percentiles_x100));
        }
        // The entry after the newest block: the base fee is a chain constant (no EIP-1559 adjustment).
        const Header last = d.chain_.block_by_number(newest)->header;
        result["baseFeePerGas"].push_back(to_hex_quantity(d.chain_.config().base_fee_per_gas));
        result["baseFeePerBlobGas"].push_back(to_hex_quantity(blob_base_fee(last.excess_blob_gas)));
        if (!percentiles_x100.empty()) result["reward"] = std::move(rewards);
        return result;
    }
    /// geth's reward percentiles: transactions sorted by effective tip, weighted by their gas used.
    static json block_rewards(const Dispatcher& d, const Block& b, const std::vector<uint64_t>& percentiles_x100) {
        json out = json::array();
        auto receipts = d.chain_.receipts(b.hash());
        if (b.transactions.empty() || !receipts || receipts->size() != b.transactions.size()) {
            for (size_t i = 0; i < percentiles_x100.size(); ++i) out.push_back("0x0");
            return out;
        }
        const uint256& base_fee = b.header.base_fee_per_gas;
        std::vector<std::pair<uint256, uint64_t>> tips;  // (tip, gas used)
        for (size_t i = 0; i < b.transactions.size(); ++i) {
            const uint64_t previous = i == 0 ? 0 : (*receipts)[i - 1].cumulative_gas_used;
            const uint256 price = effective_gas_price(b.transactions[i], base_fee);
            tips.emplace_back(price > base_fee ? price - base_fee : uint256{},
                              (*receipts)[i].cumulative_gas_used - previous);
        }
        std::stable_sort(tips.begin(), tips.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        for (const uint64_t pct : percentiles_x100) {
            // The first transaction at which the cumulative gas reaches pct % of the block's gas used.
            const uint64_t threshold =
                static_cast<uint64_t>((static_cast<unsigned __int128>(b.header.gas_used) * pct) / 10'000);
            uint64_t cumulative = 0;
            uint256 tip = tips.back().first;
            for (const auto& [t, gas] : tips) {
                cumulative += gas;
                if (cumulative >= threshold) {
                    tip = t;
                    break;
                }
            }
            out.push_back(to_hex_quantity(tip));
        }
        return out;
    }

    static json clique_signers(const Dispatcher& d, const json& p) {
        max_params(p, 1);
        if (!p.empty()) (void)block_number(d.chain_, p[0]);  // validated; the signer set is fixed
        json out = json::array();
        for (const auto& a : d.chain_.signers().signers()) out.push_back(a.hex());
        return out;
    }

  public:
    /// One request object -> its response, or nullopt for a notification.
    static std::optional<json> handle_one(const Dispatcher& d, const json& req) {
        if (!req.is_object()) return error_response(nullptr, kInvalidRequest, "invalid request");
        const bool notification = !req.contains("id");
        json id = notification ? json(nullptr) : req["id"];
        if (!id.is_null() && !id.is_string() && !id.is_number())
            return error_response(nullptr, kInvalidRequest, "invalid request: id must be a string, number or null");
        if (!req.contains("jsonrpc") || req["jsonrpc"] != "2.0")
            return error_response(id, kInvalidRequest, "invalid request: jsonrpc must be \"2.0\"");
        if (!req.contains("method") || !req["method"].is_string())
            return error_response(id, kInvalidRequest, "invalid request: method must be a string");
        const std::string& method = req["method"].get_ref<const std::string&>();
        json params = json::array();
        if (req.contains("params") && !req["params"].is_null()) {
            params = req["params"];
            if (!params.is_array()) {
                if (notification) return std::nullopt;
                return error_response(id, kInvalidParams, "invalid params: expected a positional array");
            }
        }
        const auto& t = table();
        const auto it = t.find(method);
        json response;
        const auto extra = it == t.end() ? d.extra_.find(method) : d.extra_.end();
        if (extra != d.extra_.end()) {
            auto r = extra->second(params.dump());
            if (!r) {
                const bool bad_params = r.error().rfind("invalid params", 0) == 0;
                response = error_response(id, bad_params ? kInvalidParams : kServerError, r.error());
            } else {
                json result = json::parse(*r, nullptr, false);
                if (result.is_discarded())
                    response = error_response(id, kInternalError, "internal error");
                else
                    response = {{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}};
            }
        } else if (it == t.end()) {
            response = error_response(id, kMethodNotFound, "the method " + method + " does not exist/is not available");
        } else {
            try {
                response = {{"jsonrpc", "2.0"}, {"id", id}, {"result", it->second(d, params)}};
            } catch (const RpcError& e) {
                response = error_response(id, e.code, e.message, e.data);
            } catch (const json::exception& e) {
                response = error_response(id, kInvalidParams, std::string("invalid params: ") + e.what());
            } catch (const std::exception& e) {
                response = error_response(id, kInternalError, std::string("internal error: ") + e.what());
            } catch (...) {
                response = error_response(id, kInternalError, "internal error");
            }
        }
        if (notification) return std::nullopt;
        return response;
    }
};

Dispatcher::Dispatcher(const Blockchain& chain, TxSubmitter* submitter, DispatcherOptions options)
    : chain_(chain), submitter_(submitter), options_(std::move(options)) {
    if (options_.client_version.empty()) options_.client_version = std::string("swarmchain/") + SWARM_VERSION;
}

void Dispatcher::add_method(std::string name, ExtraMethod method) {
    extra_[std::move(name)] = std::move(method);
}

void Dispatcher::set_peer_count(std::function<size_t()> peer_count) {
    peer_count_ = std::move(peer_count);
}

std::string Dispatcher::handle(std::string_view request_body) const noexcept {
    try {
        json req;
        try {
            req = json::parse(request_body);
        } catch (const json::parse_error&) {
            return dump(error_response(nullptr, kParseError, "parse error"));
        }
        if (req.is_array()) {
            if (req.empty()) return dump(error_response(nullptr, kInvalidRequest, "empty batch"));
            if (req.size() > options_.max_batch)
                return dump(error_response(nullptr, kInvalidRequest,
                                           "batch too large (at most " + std::to_string(options_.max_batch) + ")"));
            json out = json::array();
            for (const auto& r : req)
                if (auto resp = Methods::handle_one(*this, r)) out.push_back(std::move(*resp));
            return out.empty() ? std::string() : dump(out);
        }
        auto resp = Methods::handle_one(*this, req);
        return resp ? dump(*resp) : std::string();
    } catch (...) {
        return R"({"jsonrpc":"2.0","id":null,"error":{"code":-32603,"message":"internal error"}})";
    }
}

}  // namespace swarm::chain::rpc
