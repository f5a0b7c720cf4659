#include "tests/robots/fake_node.hpp"

#include <nlohmann/json.hpp>

#include "robots/client/task_tree_abi.hpp"
#include "vm/abi/codec.hpp"
#include "vm/abi/signature.hpp"
#include "vm/crypto/keccak.hpp"

namespace swarm::robots::testing {

namespace {

using nlohmann::json;

std::string qty(uint64_t v) {
    static const char* kDigits = "0123456789abcdef";
    if (v == 0) return "0x0";
    std::string s;
    while (v != 0) {
        s.insert(s.begin(), kDigits[v & 15]);
        v >>= 4;
    }
    return "0x" + s;
}

uint64_t parse_qty(const json& j) { return std::stoull(j.get<std::string>().substr(2), nullptr, 16); }

Hash word_of(const uint256& v) {
    Hash h;
    store_be(h.bytes.data(), v);
    return h;
}

uint256 int_word(int64_t v) { return *vm::AbiValue::of_int(v).word(); }

json log_json(const LogEntry& l) {
    json topics = json::array();
    for (const Hash& t : l.topics) topics.push_back(t.hex());
    return {{"address", l.address.hex()},       {"topics", topics},
            {"data", to_hex_0x(l.data)},        {"blockNumber", qty(l.block_number)},
            {"blockHash", l.block_hash.hex()},  {"transactionHash", l.tx_hash.hex()},
            {"logIndex", qty(l.log_index)},     {"removed", false}};
}

const vm::AbiFunction& submit_fn() {
    static const vm::AbiFunction f = *vm::parse_function_signature("submitReport(int256,int256,uint8)");
    return f;
}

}  // namespace

FakeNode::FakeNode(uint64_t chain_id) : chain_id_(chain_id) {
    Block genesis;
    genesis.number = 0;
    genesis.hash = keccak256(as_bytes("genesis"));
    blocks_.push_back(genesis);
}

FakeNode::Block& FakeNode::new_block() {
    Block b;
    b.number = blocks_.back().number + 1;
    b.parent = blocks_.back().hash;
    const std::string tag = std::to_string(b.number) + "/" + std::to_string(fork_salt_);
    b.hash = keccak256(as_bytes(tag));
    blocks_.push_back(b);
    return blocks_.back();
}

uint64_t FakeNode::nonce_of(const Address& a) const {
    uint64_t n = 0;
    for (const auto& [h, inc] : included_) {
        if (inc.sender == a) n = std::max(n, inc.nonce + 1);
    }
    return n;
}

size_t FakeNode::included_count() const { return included_.size(); }

void FakeNode::execute(const Pooled& p, Block& b) {
    Included inc;
    inc.block = b.number;
    inc.sender = p.sender;
    inc.nonce = p.tx.nonce;
    auto args = vm::decode_call(submit_fn(), p.tx.data);
    inc.success = args.has_value() && !revert_next && p.tx.to == task_tree::default_address();
    revert_next = false;
    if (inc.success) {
        Report r;
        r.robot = p.sender;
        r.x_um = *task_tree::int256_to_int64(*(*args)[0].word());
        r.y_um = *task_tree::int256_to_int64(*(*args)[1].word());
        r.task = static_cast<uint8_t>((*args)[2].word()->w[0]);
        r.block_number = b.number;
        reports_.push_back(r);
        // The deposit taken at submission, as the task tree reports it.
        LogEntry l;
        l.address = task_tree::default_address();
        l.topics = {task_tree::reward_topic(), word_of(uint256{reports_.size()}), task_tree::address_topic(p.sender)};
        l.data = to_be_bytes(int_word(-25));
        l.block_number = b.number;
        l.block_hash = b.hash;
        l.tx_hash = p.hash;
        l.log_index = b.logs.size();
        b.logs.push_back(l);
        inc.logs.push_back(l);
    }
    b.txs.push_back(p.hash);
    included_[p.hash] = inc;
}

uint64_t FakeNode::mine() {
    Block& b = new_block();
    std::vector<Pooled> txs;
    for (const auto& [h, p] : pool_) txs.push_back(p);
    std::sort(txs.begin(), txs.end(), [](const Pooled& a, const Pooled& c) {
        return a.sender != c.sender ? a.sender.bytes < c.sender.bytes : a.tx.nonce < c.tx.nonce;
    });
    pool_.clear();
    for (const Pooled& p : txs) {
        if (p.tx.nonce != nonce_of(p.sender)) continue;  // a gap or a stale nonce: not includable
        execute(p, b);
    }
    return b.number;
}

void FakeNode::reorg(uint64_t keep, uint32_t count, bool reinclude) {
    ++fork_salt_;
    while (blocks_.back().number > keep) {
        for (const Hash& h : blocks_.back().txs) {
            if (reinclude) pool_[h] = known_.at(h);
            included_.erase(h);
        }
        blocks_.pop_back();
    }
    std::erase_if(reports_, [&](const Report& r) { return r.block_number > keep; });
    for (uint32_t i = 0; i < count; ++i) mine();
}

uint64_t FakeNode::reward(uint64_t report_id, int64_t amount, uint8_t new_status) {
    Block& b = new_block();
    Report& r = reports_.at(report_id - 1);
    r.status = new_status;
    LogEntry l;
    l.address = task_tree::default_address();
    l.topics = {task_tree::reward_topic(), word_of(uint256{report_id}), task_tree::address_topic(r.robot)};
    l.data = to_be_bytes(int_word(amount));
    l.block_number = b.number;
    l.block_hash = b.hash;
    l.tx_hash = keccak256(as_bytes("settle" + std::to_string(b.number)));
    l.log_index = 0;
    b.logs.push_back(l);
    return b.number;
}

uint64_t FakeNode::confirm_landmark(uint64_t id, int64_t x_um, int64_t y_um) {
    Block& b = new_block();
    LogEntry l;
    l.address = task_tree::default_address();
    l.topics = {task_tree::landmark_confirmed_topic(), word_of(uint256{id})};
    l.data = to_be_bytes(int_word(x_um)) + to_be_bytes(int_word(y_um));
    l.block_number = b.number;
    l.block_hash = b.hash;
    l.tx_hash = keccak256(as_bytes("confirm" + std::to_string(b.number)));
    b.logs.push_back(l);
    return b.number;
}

Result<std::string> FakeNode::post(std::string_view body) {
    if (down) return fail_msg("connection refused");
    const json req = json::parse(body);
    auto r = dispatch(req.at("method").get<std::string>(), req.at("params").dump());
    json resp = {{"jsonrpc", "2.0"}, {"id", req.at("id")}};
    if (r) {
        resp["result"] = json::parse(*r);
    } else {
        const std::string& m = r.error().message;
        const bool reverted = m.rfind("revert", 0) == 0;
        resp["error"] = {{"code", reverted ? 3 : -32000}, {"message", m}};
    }
    return resp.dump();
}

Result<std::string> FakeNode::dispatch(const std::string& method, const std::string& params_json) {
    const json p = json::parse(params_json);
    auto block_json = [](const Block& b) {
        return json{{"number", qty(b.number)}, {"hash", b.hash.hex()}, {"parentHash", b.parent.hex()}}.dump();
    };
    if (method == "eth_chainId") return json(qty(chain_id_)).dump();
    if (method == "eth_blockNumber") return json(qty(head())).dump();
    if (method == "eth_getBlockByNumber") {
        const std::string tag = p.at(0).get<std::string>();
        if (tag == "latest") return block_json(blocks_.back());
        const uint64_t n = parse_qty(p.at(0));
        if (n >= blocks_.size()) return std::string("null");
        return block_json(blocks_[n]);
    }
    if (method == "eth_getTransactionCount") {
        const Address a = *Address::from_hex(p.at(0).get<std::string>());
        uint64_t n = nonce_of(a);
        if (p.at(1).get<std::string>() == "pending") {
            for (const auto& [h, t] : pool_) {
                if (t.sender == a) n = std::max(n, t.tx.nonce + 1);
            }
        }
        return json(qty(n)).dump();
    }
    if (method == "eth_sendRawTransaction") {
        ++send_calls_;
        auto raw = from_hex(p.at(0).get<std::string>());
        auto tx = chain::decode_transaction(*raw);
        if (!tx) return fail_msg("bad transaction");
        if (tx->chain_id != chain_id_) return fail_msg("wrong chain id");
        auto sender = chain::recover_sender(*tx);
        if (!sender) return fail_msg("bad signature");
        const Hash h = chain::transaction_hash(*tx);
        offered_.insert(h);
        last_tx_ = *tx;
        if (reject_with) return fail_msg(*reject_with);
        if (included_.contains(h) || tx->nonce < nonce_of(*sender)) return fail_msg("nonce too low");
        if (pool_.contains(h)) return fail_msg("already known");
        Pooled pooled{*tx, *sender, h};
        pool_[h] = pooled;
        known_[h] = pooled;
        return json(h.hex()).dump();
    }
    if (method == "eth_getTransactionReceipt") {
        const Hash h = *Hash::from_hex(p.at(0).get<std::string>());
        auto it = included_.find(h);
        if (it == included_.end()) return std::string("null");
        const Block& b = blocks_.at(it->second.block);
        json logs = json::array();
        for (const LogEntry& l : it->second.logs) logs.push_back(log_json(l));
        return json{{"transactionHash", h.hex()}, {"blockNumber", qty(b.number)}, {"blockHash", b.hash.hex()},
                    {"status", it->second.success ? "0x1" : "0x0"}, {"logs", logs}}
            .dump();
    }
    if (method == "eth_getLogs") {
        const json& f = p.at(0);
        const uint64_t from = parse_qty(f.at("fromBlock"));
        const uint64_t to = parse_qty(f.at("toBlock"));
        std::vector<std::optional<Hash>> topics;
        if (f.contains("topics")) {
            for (const json& t : f.at("topics")) {
                topics.push_back(t.is_null() ? std::nullopt : Hash::from_hex(t.get<std::string>()));
            }
        }
        json out = json::array();
        for (const Block& b : blocks_) {
            if (b.number < from || b.number > to) continue;
            for (const LogEntry& l : b.logs) {
                bool match = true;
                for (size_t i = 0; i < topics.size(); ++i) {
                    if (topics[i] && (i >= l.topics.size() || l.topics[i] != *topics[i])) match = false;
                }
                if (match) out.push_back(log_json(l));
            }
        }
        return out.dump();
    }
    if (method == "eth_call") {
        const bytes data = *from_hex(p.at(0).at("data").get<std::string>());
        const Address to = *Address::from_hex(p.at(0).at("to").get<std::string>());
        auto ret = [](const bytes& b) { return json(to_hex_0x(b)).dump(); };
        auto sel = [&](std::string_view sig) {
            const vm::Selector s = vm::selector(sig);
            return data.size() >= 4 && std::equal(s.begin(), s.end(), data.begin());
        };
        auto word_arg = [&](size_t i) { return load_be(bytes_view(data).substr(4 + 32 * i, 32)); };
        if (to == task_tree::token_address() && sel("decimals()")) return ret(to_be_bytes(uint256{18}));
        if (to != task_tree::default_address()) return fail_msg("revert: no code");
        if (sel("balanceOf(address)")) {
            Address a;
            for (size_t i = 0; i < 20; ++i) a.bytes[i] = data[4 + 12 + i];
            return ret(to_be_bytes(uint256{balances[a]}));
        }
        if (sel("reportCount()")) return ret(to_be_bytes(uint256{reports_.size()}));
        if (sel("getReport(uint256)")) {
            const uint64_t id = word_arg(0).w[0];
            if (id == 0 || id > reports_.size()) return fail_msg("revert: no such report");
            const Report& r = reports_[id - 1];
            const vm::AbiFunction f = *vm::parse_function_signature(
                "getReport(uint256) returns (address,int256,int256,uint8,uint256,int256,uint8,uint64)");
            const std::vector<vm::AbiValue> v{vm::AbiValue::of_address(r.robot), vm::AbiValue::of_int(r.x_um),
                                              vm::AbiValue::of_int(r.y_um), vm::AbiValue::of_uint(uint256{r.task}),
                                              vm::AbiValue::of_uint(uint256{25}), vm::AbiValue::of_int(0),
                                              vm::AbiValue::of_uint(uint256{r.status}),
                                              vm::AbiValue::of_uint(uint256{r.block_number})};
            return ret(*vm::encode_return(f, v));
        }
        if (sel("reportsOf(address)")) {
            Address a;
            for (size_t i = 0; i < 20; ++i) a.bytes[i] = data[4 + 12 + i];
            vm::AbiValue::List ids;
            for (size_t i = 0; i < reports_.size(); ++i) {
                if (reports_[i].robot == a) ids.push_back(vm::AbiValue::of_uint(uint256{i + 1}));
            }
            const vm::AbiFunction f = *vm::parse_function_signature("reportsOf(address) returns (uint256[])");
            const std::vector<vm::AbiValue> v{vm::AbiValue::of_list(ids)};
            return ret(*vm::encode_return(f, v));
        }
        if (sel("proposals()")) {
            vm::AbiValue::List ids, xs, ys, ds;
            for (size_t i = 0; i < proposals.size(); ++i) {
                ids.push_back(vm::AbiValue::of_uint(uint256{i + 1}));
                xs.push_back(vm::AbiValue::of_int(proposals[i].first));
                ys.push_back(vm::AbiValue::of_int(proposals[i].second));
                ds.push_back(vm::AbiValue::of_uint(uint256{5}));
            }
            const vm::AbiFunction f =
                *vm::parse_function_signature("proposals() returns (uint256[],int256[],int256[],uint256[])");
            const std::vector<vm::AbiValue> v{vm::AbiValue::of_list(ids), vm::AbiValue::of_list(xs),
                                              vm::AbiValue::of_list(ys), vm::AbiValue::of_list(ds)};
            return ret(*vm::encode_return(f, v));
        }
        if (sel("consensusSet()")) {
            vm::AbiValue::List ids, xs, ys;
            for (size_t i = 0; i < consensus.size(); ++i) {
                ids.push_back(vm::AbiValue::of_uint(uint256{i + 1}));
                xs.push_back(vm::AbiValue::of_int(consensus[i].first));
                ys.push_back(vm::AbiValue::of_int(consensus[i].second));
            }
            const vm::AbiFunction f = *vm::parse_function_signature("consensusSet() returns (uint256[],int256[],int256[])");
            const std::vector<vm::AbiValue> v{vm::AbiValue::of_list(ids), vm::AbiValue::of_list(xs),
                                              vm::AbiValue::of_list(ys)};
            return ret(*vm::encode_return(f, v));
        }
        return fail_msg("revert: unknown selector");
    }
    return fail_msg("method not found: " + method);
}

}  // namespace swarm::robots::testing
