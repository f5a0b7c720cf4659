#include "chain/ledger/cli.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "chain/consensus/clique.hpp"
#include "chain/ledger/abi_catalog.hpp"
#include "chain/ledger/audit.hpp"
#include "chain/ledger/source.hpp"
#include "chain/ledger/views.hpp"
#include "chain/rpc/encode.hpp"

namespace swarm::chain::ledger {

namespace {

using nlohmann::json;

enum class Format : uint8_t { kTable, kJson, kJsonl };

/// What every command gets: the global flags and the streams.
struct Context {
    std::string datadir;
    std::string rpc_url;
    std::string genesis_path;
    std::vector<std::string> abi_files;
    bool json = false;
    bool jsonl = false;
    bool progress = false;
    bool quiet = false;
    std::ostream* out = nullptr;
    std::ostream* err = nullptr;

    Format format() const { return jsonl ? Format::kJsonl : json ? Format::kJson : Format::kTable; }
};

/// A command failure: the exit code and the message for stderr.
struct Failure {
    int code;
    std::string message;
};
using Outcome = Result<void, Failure>;

tl::unexpected<Failure> failure(int code, std::string message) {
    return tl::unexpected<Failure>(Failure{code, std::move(message)});
}

struct Column {
    std::string key;
    std::string title;
};

std::string cell(const json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
    if (v.is_null()) return "-";
    return v.dump();
}

/// Shortens a 0x-hash for tables ("0x1234abcd…9f3e"); JSON output keeps it whole.
std::string short_hash(const Hash& h) {
    const std::string s = h.hex();
    return s.substr(0, 10) + ".." + s.substr(s.size() - 4);
}

std::string utc_time(uint64_t seconds) {
    const std::time_t t = static_cast<std::time_t>(seconds);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
    return buf;
}

void print_table(std::ostream& out, const std::vector<Column>& columns, const json& rows) {
    std::vector<size_t> width;
    for (const Column& c : columns) width.push_back(c.title.size());
    for (const json& r : rows)
        for (size_t i = 0; i < columns.size(); ++i)
            width[i] = std::max(width[i], cell(r.contains(columns[i].key) ? r[columns[i].key] : json()).size());
    auto line = [&](auto get) {
        std::string s;
        for (size_t i = 0; i < columns.size(); ++i) {
            std::string v = get(i);
            if (i + 1 < columns.size()) v.resize(width[i], ' ');
            s += v;
            if (i + 1 < columns.size()) s += "  ";
        }
        out << s << "\n";
    };
    line([&](size_t i) { return columns[i].title; });
    for (const json& r : rows)
        line([&](size_t i) { return cell(r.contains(columns[i].key) ? r[columns[i].key] : json()); });
}

void emit_rows(const Context& ctx, const std::vector<Column>& columns, const json& rows) {
    switch (ctx.format()) {
        case Format::kTable:
            print_table(*ctx.out, columns, rows);
            break;
        case Format::kJson:
            *ctx.out << rows.dump(2) << "\n";
            break;
        case Format::kJsonl:
            for (const json& r : rows) *ctx.out << r.dump() << "\n";
            break;
    }
}

void emit_object(const Context& ctx, const json& obj) {
    switch (ctx.format()) {
        case Format::kTable: {
            // The identifying fields first, then the rest alphabetically (JSON objects are unordered).
            static const char* const kFirst[] = {"command",         "ok",        "number", "hash",
                                                 "transactionHash", "address",   "sealer", "in_turn",
                                                 "blockNumber",     "blockHash", "from",   "to"};
            std::vector<std::string> keys;
            for (const char* k : kFirst)
                if (obj.contains(k)) keys.emplace_back(k);
            for (auto it = obj.begin(); it != obj.end(); ++it)
                if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) keys.push_back(it.key());
            size_t w = 0;
            for (const auto& k : keys) w = std::max(w, k.size());
            for (const auto& k : keys) {
                if (obj[k].is_array() || obj[k].is_object()) continue;
                *ctx.out << std::left << std::setw(static_cast<int>(w) + 2) << k << cell(obj[k]) << "\n";
            }
            break;
        }
        case Format::kJson:
            *ctx.out << obj.dump(2) << "\n";
            break;
        case Format::kJsonl:
            *ctx.out << obj.dump() << "\n";
            break;
    }
}

/// A progress bar on stderr for long audits: only on a terminal (or with --progress), at most 10 updates a
/// second.
class ProgressBar {
  public:
    ProgressBar(const Context& ctx, std::string label)
        : err_(*ctx.err),
          label_(std::move(label)),
          enabled_(!ctx.quiet && (ctx.progress || ::isatty(STDERR_FILENO) == 1)) {}
    ~ProgressBar() {
        if (enabled_ && drawn_) err_ << "\n";
    }
    void update(uint64_t done, uint64_t total) {
        if (!enabled_) return;
        const auto now = std::chrono::steady_clock::now();
        if (drawn_ && done < total && now - last_ < std::chrono::milliseconds(100)) return;
        last_ = now;
        drawn_ = true;
        const double elapsed = std::chrono::duration<double>(now - start_).count();
        const unsigned width = 30;
        const unsigned filled = total == 0 ? width : static_cast<unsigned>(width * done / total);
        err_ << "\r" << label_ << " [" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done
             << "/" << total << " blocks";
        if (elapsed > 0) err_ << "  " << static_cast<uint64_t>(done / elapsed) << " blocks/s";
        err_ << std::flush;
    }
    Progress callback() {
        return [this](uint64_t d, uint64_t t) { update(d, t); };
    }

  private:
    std::ostream& err_;
    std::string label_;
    bool enabled_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point last_;
};

Result<std::unique_ptr<ChainSource>, Failure> open_context_source(const Context& ctx) {
    if (ctx.datadir.empty() == ctx.rpc_url.empty())
        return failure(kExitUsage, "give exactly one source: --datadir DIR or --rpc URL");
    auto s = open_source(ctx.datadir.empty() ? ctx.rpc_url : ctx.datadir, default_natives());
    if (!s) return failure(kExitSource, s.error().message);
    return std::move(*s);
}

Result<Genesis, Failure> context_genesis(const Context& ctx) {
    std::string path = ctx.genesis_path;
    if (path.empty() && !ctx.datadir.empty())
        if (auto p = default_genesis_path(ctx.datadir)) path = *p;
    if (path.empty())
        return failure(kExitSource,
                       "no genesis file: give --genesis FILE (looked for genesis.json in the datadir and beside it)");
    auto g = load_genesis(path);
    if (!g) return failure(kExitSource, g.error().message);
    return std::move(*g);
}

Result<AbiCatalog, Failure> context_catalog(const Context& ctx) {
    AbiCatalog catalog;
    catalog.load_default_task_tree_abi();
    for (const std::string& f : ctx.abi_files)
        if (auto r = catalog.load_argument(f); !r) return failure(kExitUsage, r.error().message);
    return catalog;
}

Result<Address, Failure> parse_address(const std::string& s) {
    auto a = Address::from_hex(s);
    if (!a) return failure(kExitUsage, "not an address: " + s);
    return *a;
}

Result<Hash, Failure> parse_hash(const std::string& s) {
    auto h = Hash::from_hex(s);
    if (!h) return failure(kExitUsage, "not a 32-byte hash: " + s);
    return *h;
}

/// One summary row of a block (the `blocks` table).
json block_row(const Block& b) {
    const Header& h = b.header;
    json r;
    r["number"] = h.number;
    r["hash"] = b.hash().hex();
    auto sealer = h.number > 0 ? clique::recover_sealer(h) : Result<Address, clique::ConsensusError>(Address{});
    r["sealer"] = h.number == 0 ? json(nullptr) : sealer ? json(sealer->hex()) : json("(bad seal)");
    r["in_turn"] = h.number == 0 ? json(nullptr) : json(h.difficulty == uint256{clique::kDiffInTurn});
    r["transactions"] = b.transactions.size();
    r["gas_used"] = h.gas_used;
    r["timestamp"] = h.timestamp;
    r["time"] = utc_time(h.timestamp);
    return r;
}

Result<uint64_t, Failure> head_of(ChainSource& s) {
    auto h = s.head_number();
    if (!h) return failure(kExitSource, h.error().message);
    return *h;
}

// ---- commands -----------------------------------------------------------------------------------------

Outcome cmd_head(const Context& ctx) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto head = head_of(**src);
    if (!head) return fail(head.error());
    auto b = (*src)->block_by_number(*head);
    if (!b) return failure(kExitSource, b.error().message);
    if (!*b) return failure(kExitSource, "head block missing");
    json row = block_row(**b);
    row["state_root"] = (*b)->header.state_root.hex();
    row["source"] = (*src)->describe();
    emit_object(ctx, row);
    return {};
}

Outcome cmd_blocks(const Context& ctx, std::optional<uint64_t> from, std::optional<uint64_t> to) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto head = head_of(**src);
    if (!head) return fail(head.error());
    const uint64_t last = std::min(to.value_or(*head), *head);
    const uint64_t first = from.value_or(last >= 19 ? last - 19 : 0);
    json rows = json::array();
    for (uint64_t n = first; n <= last; ++n) {
        auto b = (*src)->block_by_number(n);
        if (!b) return failure(kExitSource, b.error().message);
        if (!*b) break;
        json r = block_row(**b);
        if (ctx.format() == Format::kTable) r["hash"] = short_hash((*b)->hash());
        rows.push_back(std::move(r));
    }
    emit_rows(ctx,
              {{"number", "NUMBER"},
               {"hash", "HASH"},
               {"sealer", "SEALER"},
               {"in_turn", "IN-TURN"},
               {"transactions", "TXS"},
               {"gas_used", "GAS"},
               {"time", "TIME (UTC)"}},
              rows);
    return {};
}

Outcome cmd_block(const Context& ctx, const std::string& id, bool full) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    Result<std::optional<Block>> b = std::optional<Block>{};
    if (id.rfind("0x", 0) == 0 && id.size() == 66) {
        auto h = parse_hash(id);
        if (!h) return fail(h.error());
        b = (*src)->block_by_hash(*h);
    } else {
        const auto n = parse_uint256(id);  // decimal or 0x-hex, no sign
        if (!n || *n > uint256{UINT64_MAX}) return failure(kExitUsage, "not a block number or hash: " + id);
        b = (*src)->block_by_number(n->w[0]);
    }
    if (!b) return failure(kExitSource, b.error().message);
    if (!*b) return failure(kExitNotFound, "no block " + id);
    json j = rpc::block_json(**b, uint256{}, full);
    j.erase("totalDifficulty");
    const json summary = block_row(**b);
    j["sealer"] = summary["sealer"];
    j["in_turn"] = summary["in_turn"];
    if (ctx.format() != Format::kTable) {
        emit_object(ctx, j);
        return {};
    }
    emit_object(ctx, j);
    *ctx.out << "transactions  " << (*b)->transactions.size() << "\n";
    for (size_t i = 0; i < (*b)->transactions.size(); ++i) {
        const Transaction& tx = (*b)->transactions[i];
        auto from = recover_sender(tx);
        *ctx.out << "  " << i << "  " << transaction_hash(tx).hex();
        if (full)
            *ctx.out << "  from " << (from ? from->hex() : "?") << "  to "
                     << (tx.to ? tx.to->hex() : std::string("(create)")) << "  nonce " << tx.nonce;
        *ctx.out << "\n";
    }
    return {};
}

struct TxContext {
    Block block;
    size_t index = 0;
};

Result<TxContext, Failure> find_tx(ChainSource& src, const std::string& hash_text) {
    auto h = parse_hash(hash_text);
    if (!h) return fail(h.error());
    auto loc = src.tx_location(*h);
    if (!loc) return failure(kExitSource, loc.error().message);
    if (!*loc) return failure(kExitNotFound, "no canonical transaction " + hash_text);
    auto b = src.block_by_number((*loc)->block_number);
    if (!b) return failure(kExitSource, b.error().message);
    if (!*b || (*loc)->index >= (*b)->transactions.size())
        return failure(kExitSource, "the lookup entry of " + hash_text + " points at a missing block or index");
    return TxContext{std::move(**b), static_cast<size_t>((*loc)->index)};
}

Outcome cmd_tx(const Context& ctx, const std::string& hash) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto t = find_tx(**src, hash);
    if (!t) return fail(t.error());
    const Block& b = t->block;
    json j = rpc::transaction_json(b.transactions[t->index],
                                   rpc::TxPosition{b.hash(), b.header.number, t->index, b.header.base_fee_per_gas});
    emit_object(ctx, j);
    return {};
}

json decoded_log_json(const AbiCatalog& catalog, const Log& log) {
    json j;
    if (auto d = catalog.decode(log)) {
        j["contract"] = d->contract;
        j["event"] = d->event;
        json args = json::object();
        for (const auto& [k, v] : d->args) args[k] = v;
        j["args"] = std::move(args);
    }
    return j;
}

std::string args_text(const json& args) {
    std::string s;
    for (auto it = args.begin(); it != args.end(); ++it) {
        if (!s.empty()) s += " ";
        s += it.key() + "=" + cell(*it);
    }
    return s;
}

Outcome cmd_receipt(const Context& ctx, const std::string& hash) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto catalog = context_catalog(ctx);
    if (!catalog) return fail(catalog.error());
    auto t = find_tx(**src, hash);
    if (!t) return fail(t.error());
    auto rs = (*src)->receipts(t->block);
    if (!rs) return failure(kExitSource, rs.error().message);
    if (!*rs || t->index >= (*rs)->size()) return failure(kExitNotFound, "no receipt for " + hash);
    json j = rpc::receipt_json(t->block, **rs, t->index);
    for (size_t i = 0; i < j["logs"].size(); ++i) {
        json d = decoded_log_json(*catalog, (**rs)[t->index].logs[i]);
        if (!d.empty()) j["logs"][i]["decoded"] = d;
    }
    emit_object(ctx, j);
    if (ctx.format() == Format::kTable)
        for (const json& l : j["logs"])
            *ctx.out << "log " << cell(l["logIndex"]) << "  " << cell(l["address"]) << "  "
                     << (l.contains("decoded") ? cell(l["decoded"]["event"]) + " " + args_text(l["decoded"]["args"])
                                               : std::to_string(l["topics"].size()) + " topics")
                     << "\n";
    return {};
}

Outcome cmd_logs(const Context& ctx, std::optional<uint64_t> from, std::optional<uint64_t> to,
                 const std::string& address_text, const std::string& event_name) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto catalog = context_catalog(ctx);
    if (!catalog) return fail(catalog.error());
    std::optional<Address> address;
    if (!address_text.empty()) {
        auto a = parse_address(address_text);
        if (!a) return fail(a.error());
        address = *a;
    }
    std::optional<Hash> topic0;
    if (!event_name.empty()) {
        const vm::AbiEvent* e = catalog->find_event(event_name, address);
        if (e == nullptr) return failure(kExitUsage, "no known ABI has an event " + event_name);
        topic0 = e->topic0();
    }
    auto head = head_of(**src);
    if (!head) return fail(head.error());
    const uint64_t last = std::min(to.value_or(*head), *head);
    json rows = json::array();
    for (uint64_t n = from.value_or(1); n <= last; ++n) {
        auto b = (*src)->block_by_number(n);
        if (!b) return failure(kExitSource, b.error().message);
        if (!*b) break;
        if ((*b)->transactions.empty()) continue;
        auto rs = (*src)->receipts(**b);
        if (!rs) return failure(kExitSource, rs.error().message);
        if (!*rs) continue;
        uint64_t log_index = 0;
        for (size_t i = 0; i < (*rs)->size(); ++i) {
            for (const Log& log : (**rs)[i].logs) {
                const uint64_t li = log_index++;
                if (address && log.address != *address) continue;
                if (topic0 && (log.topics.empty() || log.topics[0] != *topic0)) continue;
                json r = {{"block", n},
                          {"tx_index", i},
                          {"log_index", li},
                          {"tx_hash", transaction_hash((*b)->transactions[i]).hex()},
                          {"address", log.address.hex()}};
                json d = decoded_log_json(*catalog, log);
                r["event"] = d.empty() ? json(nullptr) : d["event"];
                if (ctx.format() == Format::kTable) {
                    r["args"] = d.empty() ? json(std::to_string(log.topics.size()) + " topics, " +
                                                 std::to_string(log.data.size()) + " data bytes")
                                          : json(args_text(d["args"]));
                } else {
                    r["args"] = d.empty() ? json(nullptr) : d["args"];
                    json topics = json::array();
                    for (const Hash& t : log.topics) topics.push_back(t.hex());
                    r["topics"] = std::move(topics);
                    r["data"] = to_hex_0x(log.data);
                }
                rows.push_back(std::move(r));
            }
        }
    }
    emit_rows(ctx,
              {{"block", "BLOCK"},
               {"tx_index", "TX"},
               {"log_index", "LOG"},
               {"address", "ADDRESS"},
               {"event", "EVENT"},
               {"args", "ARGS"}},
              rows);
    return {};
}

Outcome cmd_account(const Context& ctx, const std::string& address_text) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto a = parse_address(address_text);
    if (!a) return fail(a.error());
    auto acc = (*src)->account(*a);
    if (!acc) return failure(kExitSource, acc.error().message);
    json j = {{"address", a->hex()},
              {"nonce", acc->nonce},
              {"balance", to_string(acc->balance)},
              {"code_size", acc->code.size()}};
    if (auto kind = vm::native::native_kind(acc->code)) j["native"] = std::string(*kind);
    if (ctx.format() != Format::kTable) j["code"] = to_hex_0x(acc->code);
    emit_object(ctx, j);
    return {};
}

Outcome cmd_storage(const Context& ctx, const std::string& address_text, const std::string& slot_text) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto a = parse_address(address_text);
    if (!a) return fail(a.error());
    auto slot = parse_uint256(slot_text);
    if (!slot) return failure(kExitUsage, "not a slot (decimal or 0x-hex): " + slot_text);
    auto v = (*src)->storage(*a, *slot);
    if (!v) return failure(kExitSource, v.error().message);
    emit_object(ctx, {{"address", a->hex()},
                      {"slot", to_hex_0x(to_be_bytes(*slot))},
                      {"value", to_hex_0x(to_be_bytes(*v))},
                      {"decimal", to_string(*v)}});
    return {};
}

Outcome cmd_view(const Context& ctx, const std::string& which, const std::string& robot_text, size_t top) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto catalog = context_catalog(ctx);
    if (!catalog) return fail(catalog.error());
    if (which == "consensus-set") {
        auto rows = consensus_set_rows(**src, *catalog);
        if (!rows) return failure(kExitSource, rows.error().message);
        emit_rows(ctx, {{"landmark_id", "LANDMARK"}, {"x_um", "X (um)"}, {"y_um", "Y (um)"}}, *rows);
    } else if (which == "proposals") {
        auto rows = proposals_rows(**src, *catalog);
        if (!rows) return failure(kExitSource, rows.error().message);
        emit_rows(ctx, {{"report_id", "REPORT"}, {"x_um", "X (um)"}, {"y_um", "Y (um)"}, {"deposit", "DEPOSIT"}},
                  *rows);
    } else if (which == "balances") {
        // The genesis file, when at hand, names the initial holders (alloc accounts, token balances).
        std::vector<Address> extra;
        if (auto g = context_genesis(ctx)) {
            for (const auto& [a, acc] : g->alloc) extra.push_back(a);
            for (const NativeSpec& n : g->native) {
                json params = json::parse(n.params_json, nullptr, false);
                if (params.is_object() && params.contains("balances") && params["balances"].is_object())
                    for (auto it = params["balances"].begin(); it != params["balances"].end(); ++it)
                        if (auto a = Address::from_hex(it.key())) extra.push_back(*a);
            }
        }
        auto rows = balances_rows(**src, *catalog, top, extra);
        if (!rows) return failure(kExitSource, rows.error().message);
        emit_rows(ctx, {{"rank", "RANK"}, {"address", "ADDRESS"}, {"balance", "BALANCE"}}, *rows);
    } else {
        auto robot = parse_address(robot_text);
        if (!robot) return fail(robot.error());
        auto reports = robot_reports_rows(**src, *catalog, *robot);
        if (!reports) return failure(kExitSource, reports.error().message);
        auto rewards = robot_rewards_rows(**src, *catalog, *robot);
        if (!rewards) return failure(kExitSource, rewards.error().message);
        if (ctx.format() == Format::kJson) {
            *ctx.out << json{{"robot", robot->hex()}, {"reports", *reports}, {"rewards", *rewards}}.dump(2) << "\n";
        } else if (ctx.format() == Format::kJsonl) {
            for (json r : *reports) {
                r["kind"] = "report";
                *ctx.out << r.dump() << "\n";
            }
            for (json r : *rewards) {
                r["kind"] = "reward";
                *ctx.out << r.dump() << "\n";
            }
        } else {
            *ctx.out << "reports of " << robot->hex() << "\n";
            emit_rows(ctx,
                      {{"report_id", "REPORT"},
                       {"x_um", "X (um)"},
                       {"y_um", "Y (um)"},
                       {"task", "TASK"},
                       {"deposit", "DEPOSIT"},
                       {"reward", "REWARD"},
                       {"status", "STATUS"},
                       {"block", "BLOCK"}},
                      *reports);
            *ctx.out << "\nrewards\n";
            emit_rows(ctx, {{"block", "BLOCK"}, {"tx_index", "TX"}, {"report_id", "REPORT"}, {"amount", "AMOUNT"}},
                      *rewards);
        }
    }
    return {};
}

Outcome cmd_stats(const Context& ctx, std::optional<uint64_t> from, std::optional<uint64_t> to) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto st = chain_stats(**src, from.value_or(1), to.value_or(UINT64_MAX));
    if (!st) return failure(kExitSource, st.error().message);
    json sealers = json::array();
    for (const auto& [a, s] : st->sealers)
        sealers.push_back(
            {{"sealer", a.hex()},
             {"blocks", s.blocks},
             {"in_turn", s.in_turn},
             {"share", st->blocks ? static_cast<double>(s.blocks) / static_cast<double>(st->blocks) : 0.0}});
    json hist = json::object();
    for (const auto& [dt, c] : st->interval_histogram) hist[std::to_string(dt)] = c;
    const double mean_interval =
        st->intervals ? static_cast<double>(st->interval_sum) / static_cast<double>(st->intervals) : 0.0;
    json j = {
        {"from", st->from},
        {"to", st->to},
        {"blocks", st->blocks},
        {"in_turn", st->in_turn},
        {"in_turn_share", st->blocks ? static_cast<double>(st->in_turn) / static_cast<double>(st->blocks) : 0.0},
        {"transactions", st->transactions},
        {"tx_per_block", st->blocks ? static_cast<double>(st->transactions) / static_cast<double>(st->blocks) : 0.0},
        {"max_tx_per_block", st->max_transactions},
        {"gas_used", st->gas_used},
        {"interval_min_s", st->interval_min},
        {"interval_mean_s", mean_interval},
        {"interval_max_s", st->interval_max},
        {"side_blocks", st->side_blocks ? json(*st->side_blocks) : json(nullptr)},
        {"sealers", sealers},
        {"interval_histogram", hist}};
    if (ctx.format() != Format::kTable) {
        emit_object(ctx, j);
        return {};
    }
    std::ostream& o = *ctx.out;
    o << std::fixed << std::setprecision(2);
    o << "blocks " << st->from << ".." << st->to << ": " << st->blocks << "\n";
    o << "in turn: " << st->in_turn << " (" << 100.0 * j["in_turn_share"].get<double>() << "%)\n";
    o << "transactions: " << st->transactions << " (" << j["tx_per_block"].get<double>() << " per block, max "
      << st->max_transactions << ")\n";
    o << "block interval: min " << st->interval_min << " s, mean " << mean_interval << " s, max " << st->interval_max
      << " s\n";
    o << "reorgs seen (side blocks stored): " << (st->side_blocks ? std::to_string(*st->side_blocks) : "unknown (rpc)")
      << "\n\n";
    for (json& s : sealers) {
        std::ostringstream share;
        share << std::fixed << std::setprecision(1) << 100.0 * s["share"].get<double>() << "%";
        s["share"] = share.str();
    }
    print_table(o, {{"sealer", "SEALER"}, {"blocks", "BLOCKS"}, {"in_turn", "IN-TURN"}, {"share", "SHARE"}}, sealers);
    o << "\ninterval (s)  blocks\n";
    for (const auto& [dt, c] : st->interval_histogram) o << std::setw(12) << dt << "  " << c << "\n";
    return {};
}

json report_json(const std::string& command, const AuditReport& r) {
    json j = {{"command", command},
              {"ok", r.ok()},
              {"blocks", r.blocks},
              {"transactions", r.transactions},
              {"seconds", r.seconds},
              {"blocks_per_s", r.seconds > 0 ? static_cast<double>(r.blocks) / r.seconds : 0.0},
              {"tx_per_s", r.seconds > 0 ? static_cast<double>(r.transactions) / r.seconds : 0.0}};
    if (r.finding) {
        const Finding& f = *r.finding;
        j["finding"] = {{"block", f.block_number},
                        {"block_hash", f.block_hash.hex()},
                        {"tx_index", f.tx_index ? json(*f.tx_index) : json(nullptr)},
                        {"tx_hash", f.tx_hash ? json(f.tx_hash->hex()) : json(nullptr)},
                        {"check", f.check},
                        {"message", f.message},
                        {"expected", f.expected},
                        {"actual", f.actual}};
    }
    return j;
}

Outcome print_report(const Context& ctx, const std::string& command, const AuditReport& r) {
    if (ctx.format() != Format::kTable) {
        emit_object(ctx, report_json(command, r));
    } else if (r.ok()) {
        std::ostringstream rate;
        rate << std::fixed << std::setprecision(0);
        if (r.seconds > 0)
            rate << ", " << static_cast<double>(r.blocks) / r.seconds << " blocks/s, "
                 << static_cast<double>(r.transactions) / r.seconds << " tx/s";
        *ctx.out << command << ": OK: " << r.blocks << " blocks, " << r.transactions << " transactions in "
                 << std::setprecision(3) << std::fixed << r.seconds << " s" << rate.str() << "\n";
    } else {
        *ctx.out << command << ": FAILED at " << to_string(*r.finding) << "\n";
    }
    if (!r.ok()) return failure(kExitAuditFailed, "");
    return {};
}

Outcome cmd_verify(const Context& ctx) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto genesis = context_genesis(ctx);
    if (!genesis) return fail(genesis.error());
    ProgressBar bar(ctx, "verify");
    auto r = verify_chain(**src, *genesis, bar.callback());
    if (!r) return failure(kExitSource, r.error().message);
    return print_report(ctx, "verify", *r);
}

Outcome cmd_replay(const Context& ctx, uint64_t from) {
    auto src = open_context_source(ctx);
    if (!src) return fail(src.error());
    auto genesis = context_genesis(ctx);
    if (!genesis) return fail(genesis.error());
    ReplayOptions options;
    options.from = std::max<uint64_t>(from, 1);
    std::optional<AuditReport> report;
    {
        ProgressBar bar(ctx, "replay");
        auto r = replay_chain(**src, *genesis, options, bar.callback());
        if (!r) return failure(kExitSource, r.error().message);
        report = std::move(*r);
    }
    return print_report(ctx, "replay", *report);
}

Outcome cmd_diff(const Context& ctx, const std::string& a, const std::string& b) {
    auto sa = open_source(a, default_natives());
    if (!sa) return failure(kExitSource, sa.error().message);
    auto sb = open_source(b, default_natives());
    if (!sb) return failure(kExitSource, sb.error().message);
    auto d = diff_chains(**sa, **sb);
    if (!d) return failure(kExitSource, d.error().message);
    json j = {{"a", a},
              {"b", b},
              {"head_a", d->head_a},
              {"head_b", d->head_b},
              {"common", d->common ? json(*d->common) : json(nullptr)},
              {"same_chain", d->same_chain()},
              {"identical", d->identical()}};
    if (d->first_a)
        j["first_a"] = {{"hash", d->first_a->hex()},
                        {"sealer", d->sealer_a ? json(d->sealer_a->hex()) : json(nullptr)}};
    if (d->first_b)
        j["first_b"] = {{"hash", d->first_b->hex()},
                        {"sealer", d->sealer_b ? json(d->sealer_b->hex()) : json(nullptr)}};
    if (ctx.format() != Format::kTable) {
        emit_object(ctx, j);
    } else if (!d->common) {
        *ctx.out << "different chains: the genesis blocks differ\n";
    } else if (d->identical()) {
        *ctx.out << "identical: both chains end at block " << d->head_a << "\n";
    } else if (d->same_chain()) {
        *ctx.out << "same chain up to block " << *d->common << "; " << (d->head_a > d->head_b ? a : b) << " is "
                 << (std::max(d->head_a, d->head_b) - *d->common) << " block(s) ahead\n";
    } else {
        *ctx.out << "the chains part after block " << *d->common << ": block " << *d->common + 1 << " is "
                 << (d->first_a ? d->first_a->hex() : "?") << " (sealer " << (d->sealer_a ? d->sealer_a->hex() : "?")
                 << ") in " << a << " and " << (d->first_b ? d->first_b->hex() : "?") << " (sealer "
                 << (d->sealer_b ? d->sealer_b->hex() : "?") << ") in " << b << "\n";
    }
    if (!d->same_chain()) return failure(kExitAuditFailed, "");
    return {};
}

}  // namespace

int run_ledger(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
    Context ctx;
    ctx.out = &out;
    ctx.err = &err;
    CLI::App app{
        "ledger: inspect and audit a swarm chain (a node's datadir, read-only, or its JSON-RPC).\n"
        "Exit codes: 0 ok, 1 audit failed / chains differ, 2 usage, 3 not found, 4 source unreadable."};
    app.name("ledger");
    app.fallthrough();
    app.require_subcommand(1);
    app.add_option("--datadir", ctx.datadir, "a node's data directory (opened read-only; the node may be running)");
    app.add_option("--rpc", ctx.rpc_url, "a node's JSON-RPC URL, e.g. http://127.0.0.1:8545");
    app.add_option("--genesis", ctx.genesis_path,
                   "genesis file for verify/replay (default: genesis.json in DIR, DIR/.. or DIR/../..)");
    app.add_option("--abi", ctx.abi_files, "a JSON ABI for decoding: FILE (any address) or 0xADDRESS=FILE; repeatable")
        ->allow_extra_args(false);
    app.add_flag("--json", ctx.json, "print one JSON document");
    app.add_flag("--jsonl", ctx.jsonl, "print one JSON object per line");
    app.add_flag("--progress", ctx.progress, "always draw the progress bar (default: only on a terminal)");
    app.add_flag("--quiet", ctx.quiet, "no progress bar");

    std::optional<uint64_t> from, to;
    std::string arg1, arg2, address, event;
    bool full = false;
    size_t top = 0;
    uint64_t replay_from = 1;
    Outcome outcome;

    auto* head = app.add_subcommand("head", "the head block");
    auto* blocks = app.add_subcommand("blocks", "block table: number, hash, sealer, in-turn, txs, gas, time");
    blocks->add_option("--from", from, "first block (default: the last 20)");
    blocks->add_option("--to", to, "last block (default: the head)");
    auto* block = app.add_subcommand("block", "one block by number or hash");
    block->add_option("id", arg1, "block number or 0x-hash")->required();
    block->add_flag("--full", full, "list the transactions' senders, recipients and nonces");
    auto* tx = app.add_subcommand("tx", "a transaction by hash");
    tx->add_option("hash", arg1, "transaction hash")->required();
    auto* receipt = app.add_subcommand("receipt", "a receipt by transaction hash, logs decoded");
    receipt->add_option("hash", arg1, "transaction hash")->required();
    auto* logs = app.add_subcommand("logs", "logs decoded by the known ABIs");
    logs->add_option("--from", from, "first block (default 1)");
    logs->add_option("--to", to, "last block (default: the head)");
    logs->add_option("--address", address, "only logs of this contract");
    logs->add_option("--event", event, "only this event (by name, e.g. Reward)");
    auto* account = app.add_subcommand("account", "an account at the head");
    account->add_option("address", arg1, "0x-address")->required();
    auto* storage = app.add_subcommand("storage", "a storage slot at the head");
    storage->add_option("address", arg1, "0x-address")->required();
    storage->add_option("slot", arg2, "slot, decimal or 0x-hex")->required();
    auto* consensus = app.add_subcommand("consensus-set", "the task tree's confirmed landmarks");
    auto* proposals = app.add_subcommand("proposals", "the task tree's open root clusters");
    auto* balances = app.add_subcommand("balances", "token balances, highest first");
    balances->add_option("--top", top, "at most this many rows (default: all)");
    auto* robot = app.add_subcommand("robot", "a robot's reports and rewards");
    robot->add_option("address", arg1, "the robot's 0x-address")->required();
    auto* stats = app.add_subcommand("stats", "blocks per sealer, in-turn share, intervals, txs per block, reorgs");
    stats->add_option("--from", from, "first block (default 1)");
    stats->add_option("--to", to, "last block (default: the head)");
    auto* verify = app.add_subcommand("verify",
                                      "check header links, Clique seals and signer rules, difficulty, "
                                      "timestamps and the stored data against the headers");
    auto* replay = app.add_subcommand("replay", "re-execute every block from genesis and compare with what is stored");
    replay->add_option("--from", replay_from, "compare from this block on (earlier blocks are trusted)");
    auto* diff = app.add_subcommand("diff", "where two nodes' chains part (datadirs or RPC URLs)");
    diff->add_option("a", arg1, "first datadir or URL")->required();
    diff->add_option("b", arg2, "second datadir or URL")->required();

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        out << app.help();
        return kExitOk;
    } catch (const CLI::CallForAllHelp& e) {
        out << app.help("", CLI::AppFormatMode::All);
        return kExitOk;
    } catch (const CLI::ParseError& e) {
        // Subcommand help: CLI11 raises CallForHelp from the subcommand; anything else is a usage error.
        if (e.get_exit_code() == 0) {
            out << app.help();
            return kExitOk;
        }
        err << "error: " << e.what() << "\n"
            << "run 'ledger --help' for usage\n";
        return kExitUsage;
    }
    if (ctx.json && ctx.jsonl) {
        err << "error: --json and --jsonl are exclusive\n";
        return kExitUsage;
    }
    try {
        if (head->parsed())
            outcome = cmd_head(ctx);
        else if (blocks->parsed())
            outcome = cmd_blocks(ctx, from, to);
        else if (block->parsed())
            outcome = cmd_block(ctx, arg1, full);
        else if (tx->parsed())
            outcome = cmd_tx(ctx, arg1);
        else if (receipt->parsed())
            outcome = cmd_receipt(ctx, arg1);
        else if (logs->parsed())
            outcome = cmd_logs(ctx, from, to, address, event);
        else if (account->parsed())
            outcome = cmd_account(ctx, arg1);
        else if (storage->parsed())
            outcome = cmd_storage(ctx, arg1, arg2);
        else if (consensus->parsed())
            outcome = cmd_view(ctx, "consensus-set", "", 0);
        else if (proposals->parsed())
            outcome = cmd_view(ctx, "proposals", "", 0);
        else if (balances->parsed())
            outcome = cmd_view(ctx, "balances", "", top);
        else if (robot->parsed())
            outcome = cmd_view(ctx, "robot", arg1, 0);
        else if (stats->parsed())
            outcome = cmd_stats(ctx, from, to);
        else if (verify->parsed())
            outcome = cmd_verify(ctx);
        else if (replay->parsed())
            outcome = cmd_replay(ctx, replay_from);
        else if (diff->parsed())
            outcome = cmd_diff(ctx, arg1, arg2);
    } catch (const std::exception& e) {
        err << "error: " << e.what() << "\n";
        return kExitSource;
    }
    out.flush();
    if (!outcome) {
        if (!outcome.error().message.empty()) err << "error: " << outcome.error().message << "\n";
        return outcome.error().code;
    }
    return kExitOk;
}

}  // namespace swarm::chain::ledger
