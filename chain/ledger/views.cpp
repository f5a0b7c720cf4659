#include "chain/ledger/views.hpp"

#include <algorithm>
#include <set>

#include "chain/consensus/clique.hpp"
#include "vm/abi/revert.hpp"

namespace swarm::chain::ledger {

using nlohmann::json;

Result<std::vector<vm::AbiValue>> call_view(ChainSource& source, const AbiCatalog& catalog, const Address& to,
                                            const std::string& function_name, std::span<const vm::AbiValue> args) {
    const KnownContract* k = catalog.at(to);
    const vm::AbiFunction* f = k != nullptr ? k->abi.find_function(function_name) : nullptr;
    if (f == nullptr) return fail_msg("no ABI with a function " + function_name + " for " + to.hex());
    auto input = vm::encode_call(*f, args);
    if (!input) return fail_msg(function_name + ": cannot encode the arguments");
    auto acc = source.account(to);
    if (!acc) return fail(acc.error());
    if (acc->code.empty()) return fail_msg("no contract at " + to.hex() + " (" + k->name + " not deployed)");
    auto r = source.call(to, *input);
    if (!r) return fail(r.error());
    if (!r->success) {
        std::string why = "reverted";
        if (auto msg = vm::decode_error_string(r->output)) why += ": " + *msg;
        return fail_msg(k->name + "." + function_name + " " + why);
    }
    auto values = vm::decode_return(*f, r->output);
    if (!values) return fail_msg(k->name + "." + function_name + ": the return data does not decode");
    return std::move(*values);
}

namespace {

const vm::AbiType kInt = vm::AbiType::signed_int(256);
const vm::AbiType kUint = vm::AbiType::unsigned_int(256);

std::string as_int(const vm::AbiValue& v) {
    return format_value(kInt, v);
}
std::string as_uint(const vm::AbiValue& v) {
    return format_value(kUint, v);
}

const vm::AbiValue::List* list(const std::vector<vm::AbiValue>& values, size_t i) {
    return i < values.size() ? values[i].list() : nullptr;
}

/// Columns of equal length from parallel arrays (ids, xs, ys, ...).
Result<std::vector<const vm::AbiValue::List*>> columns(const std::vector<vm::AbiValue>& values, size_t count,
                                                       const std::string& what) {
    std::vector<const vm::AbiValue::List*> out;
    for (size_t i = 0; i < count; ++i) {
        const auto* l = list(values, i);
        if (l == nullptr || (i > 0 && l->size() != out[0]->size()))
            return fail_msg(what + ": the returned arrays differ in length");
        out.push_back(l);
    }
    return out;
}

/// Every log of the canonical chain, with its position.
template <class F>
Result<void> for_each_log(ChainSource& source, F&& f) {
    auto head = source.head_number();
    if (!head) return fail(head.error());
    for (uint64_t n = 1; n <= *head; ++n) {
        auto b = source.block_by_number(n);
        if (!b) return fail(b.error());
        if (!*b || (*b)->transactions.empty()) continue;
        auto rs = source.receipts(**b);
        if (!rs) return fail(rs.error());
        if (!*rs) continue;
        for (size_t i = 0; i < (*rs)->size(); ++i)
            for (const Log& log : (**rs)[i].logs) f(**b, i, log);
    }
    return {};
}

}  // namespace

Result<json> consensus_set_rows(ChainSource& source, const AbiCatalog& catalog) {
    auto v = call_view(source, catalog, task_tree_address(), "consensusSet");
    if (!v) return fail(v.error());
    auto c = columns(*v, 3, "consensusSet");
    if (!c) return fail(c.error());
    json rows = json::array();
    for (size_t i = 0; i < (*c)[0]->size(); ++i)
        rows.push_back({{"landmark_id", as_uint((*(*c)[0])[i])},
                        {"x_um", as_int((*(*c)[1])[i])},
                        {"y_um", as_int((*(*c)[2])[i])}});
    return rows;
}

Result<json> proposals_rows(ChainSource& source, const AbiCatalog& catalog) {
    auto v = call_view(source, catalog, task_tree_address(), "proposals");
    if (!v) return fail(v.error());
    auto c = columns(*v, 4, "proposals");
    if (!c) return fail(c.error());
    json rows = json::array();
    for (size_t i = 0; i < (*c)[0]->size(); ++i)
        rows.push_back({{"report_id", as_uint((*(*c)[0])[i])},
                        {"x_um", as_int((*(*c)[1])[i])},
                        {"y_um", as_int((*(*c)[2])[i])},
                        {"deposit", as_uint((*(*c)[3])[i])}});
    return rows;
}

Result<json> balances_rows(ChainSource& source, const AbiCatalog& catalog, size_t top,
                           const std::vector<Address>& extra) {
    std::set<Address> holders(extra.begin(), extra.end());
    auto head = source.head_number();
    if (!head) return fail(head.error());
    if (auto g = source.block_by_number(0); g && *g)
        if (auto signers = clique::checkpoint_signers((*g)->header.extra_data))
            holders.insert(signers->begin(), signers->end());
    for (uint64_t n = 1; n <= *head; ++n) {
        auto b = source.block_by_number(n);
        if (!b) return fail(b.error());
        if (!*b) continue;
        for (const Transaction& tx : (*b)->transactions) {
            if (auto s = recover_sender(tx)) holders.insert(*s);
            if (tx.to) holders.insert(*tx.to);
        }
    }
    // Transfer(from, to, value) and Reward(reportId, robot, amount) carry addresses in their topics.
    auto logs = for_each_log(source, [&](const Block&, size_t, const Log& log) {
        for (size_t t = 1; t < log.topics.size(); ++t) {
            const Hash& topic = log.topics[t];
            if (std::all_of(topic.bytes.begin(), topic.bytes.begin() + 12, [](uint8_t x) { return x == 0; }))
                holders.insert(Address::from_view(bytes_view{topic.bytes.data() + 12, 20}));
        }
    });
    if (!logs) return fail(logs.error());
    holders.erase(Address{});
    std::vector<std::pair<uint256, Address>> ranked;
    for (const Address& a : holders) {
        const vm::AbiValue arg = vm::AbiValue::of_address(a);
        auto v = call_view(source, catalog, token_address(), "balanceOf", {&arg, 1});
        if (!v) return fail(v.error());
        const uint256* w = v->empty() ? nullptr : (*v)[0].word();
        if (w != nullptr && *w) ranked.emplace_back(*w, a);
    }
    std::sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) {
        return x.first != y.first ? y.first < x.first : x.second < y.second;
    });
    json rows = json::array();
    for (size_t i = 0; i < ranked.size() && (top == 0 || i < top); ++i)
        rows.push_back({{"rank", i + 1}, {"address", ranked[i].second.hex()}, {"balance", to_string(ranked[i].first)}});
    return rows;
}

Result<json> robot_reports_rows(ChainSource& source, const AbiCatalog& catalog, const Address& robot) {
    const vm::AbiValue arg = vm::AbiValue::of_address(robot);
    auto ids = call_view(source, catalog, task_tree_address(), "reportsOf", {&arg, 1});
    if (!ids) return fail(ids.error());
    const auto* l = list(*ids, 0);
    if (l == nullptr) return fail_msg("reportsOf: unexpected return data");
    json rows = json::array();
    for (const vm::AbiValue& id : *l) {
        auto r = call_view(source, catalog, task_tree_address(), "getReport", {&id, 1});
        if (!r) return fail(r.error());
        if (r->size() < 8) return fail_msg("getReport: unexpected return data");
        const auto& v = *r;
        rows.push_back({{"report_id", as_uint(id)},
                        {"x_um", as_int(v[1])},
                        {"y_um", as_int(v[2])},
                        {"task", as_uint(v[3])},
                        {"deposit", as_uint(v[4])},
                        {"reward", as_int(v[5])},
                        {"status", as_uint(v[6])},
                        {"block", as_uint(v[7])}});
    }
    return rows;
}

Result<json> robot_rewards_rows(ChainSource& source, const AbiCatalog& catalog, const Address& robot) {
    const vm::AbiEvent* reward = catalog.find_event("Reward", task_tree_address());
    if (reward == nullptr) return fail_msg("no Reward event in the task tree ABI");
    const Hash topic0 = reward->topic0();
    json rows = json::array();
    auto logs = for_each_log(source, [&](const Block& b, size_t tx_index, const Log& log) {
        if (log.address != task_tree_address() || log.topics.size() != 3 || log.topics[0] != topic0) return;
        if (Address::from_view(bytes_view{log.topics[2].bytes.data() + 12, 20}) != robot) return;
        auto d = catalog.decode(log);
        if (!d || d->args.size() < 3) return;
        rows.push_back({{"block", b.header.number},
                        {"tx_index", tx_index},
                        {"report_id", d->args[0].second},
                        {"amount", d->args[2].second}});
    });
    if (!logs) return fail(logs.error());
    return rows;
}

}  // namespace swarm::chain::ledger
