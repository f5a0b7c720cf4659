#include "chain/ledger/abi_catalog.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "contracts/token/token.hpp"
#include "vm/abi/event.hpp"
#include "vm/abi/json/abi_json.hpp"

namespace swarm::chain::ledger {

namespace fs = std::filesystem;
using nlohmann::json;

Address token_address() {
    return *Address::from_hex("0x0000000000000000000000000000000000005001");
}

Address task_tree_address() {
    return *Address::from_hex("0x0000000000000000000000000000000000005002");
}

namespace {

bool negative(const vm::AbiType& type, const uint256& w) {
    return type.kind() == vm::AbiKind::signed_int && (w.w[3] >> 63) != 0;
}

std::string signed_text(const vm::AbiType& type, const uint256& w) {
    if (!negative(type, w)) return to_string(w);
    std::string out(1, '-');
    out += to_string(~w + uint256{1});
    return out;
}

}  // namespace

std::string format_value(const vm::AbiType& type, const vm::AbiValue& value) {
    if (const uint256* w = value.word()) return signed_text(type, *w);
    if (const bool* b = value.boolean()) return *b ? "true" : "false";
    if (const Address* a = value.address()) return a->hex();
    if (const bytes* b = value.bytes()) return to_hex_0x(*b);
    if (const std::string* s = value.string()) return json(*s).dump();
    if (const vm::AbiValue::List* l = value.list()) {
        std::string out = "[";
        for (size_t i = 0; i < l->size(); ++i) {
            const vm::AbiType& t = type.kind() == vm::AbiKind::tuple ? type.components().at(i).type : type.element();
            if (i) out += ", ";
            out += format_value(t, (*l)[i]);
        }
        return out + "]";
    }
    return "?";
}

json value_json(const vm::AbiType& type, const vm::AbiValue& value) {
    if (const uint256* w = value.word()) return signed_text(type, *w);
    if (const bool* b = value.boolean()) return *b;
    if (const Address* a = value.address()) return a->hex();
    if (const bytes* b = value.bytes()) return to_hex_0x(*b);
    if (const std::string* s = value.string()) return *s;
    if (const vm::AbiValue::List* l = value.list()) {
        json out = json::array();
        for (size_t i = 0; i < l->size(); ++i) {
            const vm::AbiType& t = type.kind() == vm::AbiKind::tuple ? type.components().at(i).type : type.element();
            out.push_back(value_json(t, (*l)[i]));
        }
        return out;
    }
    return nullptr;
}

vm::ContractAbi task_tree_fallback_abi() {
    // The cross-team task-tree interface (positions in micrometres; task 1 = landmark localization,
    // 2 = free-space exploration).
    static const char* const kFunctions[] = {
        "function submitReport(int256 x, int256 y, uint8 task) returns (uint256 reportId)",
        "function balanceOf(address account) view returns (uint256)",
        "function totalSupply() view returns (uint256)",
        "function reportCount() view returns (uint256)",
        "function getReport(uint256 id) view returns (address robot, int256 x, int256 y, uint8 task, uint256 "
        "deposit, int256 reward, uint8 status, uint64 blockNumber)",
        "function reportsOf(address robot) view returns (uint256[] ids)",
        "function proposals() view returns (uint256[] ids, int256[] xs, int256[] ys, uint256[] deposits)",
        "function consensusSet() view returns (uint256[] landmarkIds, int256[] xs, int256[] ys)",
    };
    static const char* const kEvents[] = {
        "event Reward(uint256 indexed reportId, address indexed robot, int256 amount)",
        "event LandmarkConfirmed(uint256 indexed landmarkId, int256 x, int256 y)",
        "event LandmarkRemoved(uint256 indexed landmarkId)",
    };
    vm::ContractAbi abi;
    for (const char* f : kFunctions)
        if (auto p = vm::parse_function_signature(f)) abi.functions.push_back(std::move(*p));
    for (const char* e : kEvents)
        if (auto p = vm::parse_event_signature(e)) abi.events.push_back(std::move(*p));
    return abi;
}

AbiCatalog::AbiCatalog() {
    bound_[token_address()] = KnownContract{"token", contracts::token::make_token()->abi()};
    bound_[task_tree_address()] = KnownContract{"task_tree", task_tree_fallback_abi()};
}

Result<void> AbiCatalog::load_file(const std::string& path, std::optional<Address> address, const std::string& name) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail_msg("cannot read ABI file " + path);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    // Accept a bare ABI array or a solc/hardhat artifact with an "abi" member.
    json j = json::parse(text, nullptr, false);
    if (!j.is_discarded() && j.is_object() && j.contains("abi")) text = j["abi"].dump();
    auto abi = vm::parse_abi_json(text);
    if (!abi) return fail_msg("ABI file " + path + ": " + abi.error().message);
    if (address) {
        KnownContract& k = bound_[*address];
        if (k.name.empty()) k.name = name;
        // The file's entries replace the built-in ones of the same contract; built-in extras stay.
        vm::ContractAbi merged = *abi;
        for (const auto& f : k.abi.functions)
            if (merged.find_function(f.selector()) == nullptr) merged.functions.push_back(f);
        for (const auto& e : k.abi.events)
            if (merged.find_event(e.topic0()) == nullptr) merged.events.push_back(e);
        k.abi = std::move(merged);
    } else {
        unbound_.push_back(KnownContract{name, std::move(*abi)});
    }
    return {};
}

Result<void> AbiCatalog::load_argument(const std::string& argument) {
    const size_t eq = argument.find('=');
    if (eq != std::string::npos && argument.rfind("0x", 0) == 0) {
        auto a = Address::from_hex(argument.substr(0, eq));
        if (!a) return fail_msg("--abi " + argument + ": bad address");
        return load_file(argument.substr(eq + 1), *a, fs::path(argument.substr(eq + 1)).stem().string());
    }
    const std::string stem = fs::path(argument).filename().string();
    if (stem == "TaskTree.abi.json") return load_file(argument, task_tree_address(), "task_tree");
    return load_file(argument, std::nullopt, fs::path(argument).stem().string());
}

std::vector<std::string> default_task_tree_abi_paths() {
    std::vector<std::string> out;
    if (const char* env = std::getenv("SWARM_TASK_TREE_ABI")) out.emplace_back(env);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path dir = exe.parent_path();
        out.push_back((dir / "../../contracts/task_tree/TaskTree.abi.json").lexically_normal().string());
        out.push_back((dir / "../contracts/task_tree/TaskTree.abi.json").lexically_normal().string());
    }
#ifdef SWARM_LEDGER_SOURCE_DIR
    out.push_back(std::string(SWARM_LEDGER_SOURCE_DIR) + "/contracts/task_tree/TaskTree.abi.json");
#endif
    return out;
}

std::optional<std::string> AbiCatalog::load_default_task_tree_abi() {
    std::error_code ec;
    for (const std::string& p : default_task_tree_abi_paths())
        if (fs::is_regular_file(p, ec) && load_file(p, task_tree_address(), "task_tree")) return p;
    return std::nullopt;
}

const KnownContract* AbiCatalog::at(const Address& address) const {
    auto it = bound_.find(address);
    return it == bound_.end() ? nullptr : &it->second;
}

const vm::AbiEvent* AbiCatalog::find_event(const std::string& name, const std::optional<Address>& address) const {
    auto in = [&](const vm::ContractAbi& abi) -> const vm::AbiEvent* {
        for (const auto& e : abi.events)
            if (e.name == name) return &e;
        return nullptr;
    };
    if (address)
        if (const KnownContract* k = at(*address))
            if (const vm::AbiEvent* e = in(k->abi)) return e;
    for (const auto& [a, k] : bound_)
        if (const vm::AbiEvent* e = in(k.abi)) return e;
    for (const auto& k : unbound_)
        if (const vm::AbiEvent* e = in(k.abi)) return e;
    return nullptr;
}

std::optional<DecodedLog> AbiCatalog::decode(const Log& log) const {
    if (log.topics.empty()) return std::nullopt;
    auto try_abi = [&](const KnownContract& k) -> std::optional<DecodedLog> {
        const vm::AbiEvent* e = k.abi.find_event(log.topics[0]);
        if (e == nullptr) return std::nullopt;
        auto values = vm::decode_event(*e, log.topics, log.data);
        if (!values) return std::nullopt;
        DecodedLog d{k.name, e->name, {}};
        for (size_t i = 0; i < e->inputs.size() && i < values->size(); ++i)
            d.args.emplace_back(e->inputs[i].name.empty() ? "arg" + std::to_string(i) : e->inputs[i].name,
                                format_value(e->inputs[i].type, (*values)[i]));
        return d;
    };
    if (const KnownContract* k = at(log.address))
        if (auto d = try_abi(*k)) return d;
    for (const auto& k : unbound_)
        if (auto d = try_abi(k)) return d;
    return std::nullopt;
}

}  // namespace swarm::chain::ledger
