#include "vm/abi/json/abi_json.hpp"

#include <algorithm>
#include <charconv>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

namespace swarm::vm {

namespace {

using nlohmann::json;

// ---------------------------------------------------------------------------------------------------------
// Writing.

/// The JSON "type" of t: its canonical form with every tuple written as "tuple" (components go in
/// "components").
std::string json_type(const AbiType& t) {
    switch (t.kind()) {
        case AbiKind::tuple:
            return "tuple";
        case AbiKind::fixed_array:
            return json_type(t.element()) + "[" + std::to_string(t.length()) + "]";
        case AbiKind::dynamic_array:
            return json_type(t.element()) + "[]";
        default:
            return t.canonical();
    }
}

/// The innermost non-array type of t (whose components a "tuple[...]" entry lists).
const AbiType& base_of(const AbiType& t) {
    const AbiType* b = &t;
    while (b->kind() == AbiKind::fixed_array || b->kind() == AbiKind::dynamic_array) b = &b->element();
    return *b;
}

json param_json(const AbiParam& p, bool event_input) {
    json j = json::object();
    const std::string type = json_type(p.type);
    const AbiType& base = base_of(p.type);
    if (base.kind() == AbiKind::tuple) {
        json components = json::array();
        for (const auto& c : base.components()) components.push_back(param_json(c, false));
        j["components"] = std::move(components);
    }
    if (event_input) j["indexed"] = p.indexed;
    // solc always writes internalType; for an elementary type it is the type itself.
    if (!p.internal_type.empty()) {
        j["internalType"] = p.internal_type;
    } else if (base.kind() != AbiKind::tuple) {
        j["internalType"] = type;
    }
    j["name"] = p.name;
    j["type"] = type;
    return j;
}

json params_json(const std::vector<AbiParam>& params, bool event_inputs) {
    json a = json::array();
    for (const auto& p : params) a.push_back(param_json(p, event_inputs));
    return a;
}

// ---------------------------------------------------------------------------------------------------------
// Reading.

struct ParseError {
    std::string message;
};

[[noreturn]] void fail_parse(std::string message) { throw ParseError{std::move(message)}; }

const json* field(const json& obj, const char* key) {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
}

std::string string_field(const json& obj, const char* key, bool required) {
    const json* f = field(obj, key);
    if (!f) {
        if (required) fail_parse(std::string("missing \"") + key + "\"");
        return {};
    }
    if (!f->is_string()) fail_parse(std::string("\"") + key + "\" is not a string");
    return f->get<std::string>();
}

bool bool_field(const json& obj, const char* key) {
    const json* f = field(obj, key);
    if (!f) return false;
    if (!f->is_boolean()) fail_parse(std::string("\"") + key + "\" is not a boolean");
    return f->get<bool>();
}

AbiParam parse_param(const json& j, unsigned depth);

/// Applies array suffixes "[2][]..." to base.
AbiType apply_suffixes(AbiType t, std::string_view suffix, unsigned depth) {
    size_t i = 0;
    while (i < suffix.size()) {
        if (suffix[i] != '[') fail_parse("bad type suffix \"" + std::string(suffix) + "\"");
        const size_t close = suffix.find(']', i);
        if (close == std::string_view::npos) fail_parse("bad type suffix \"" + std::string(suffix) + "\"");
        const std::string_view digits = suffix.substr(i + 1, close - i - 1);
        if (++depth > kAbiMaxTypeDepth) fail_parse("type nested too deeply");
        if (digits.empty()) {
            t = AbiType::dynamic_array(std::move(t));
        } else {
            uint64_t n = 0;
            const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
            if (ec != std::errc{} || p != digits.data() + digits.size() || n == 0 || n > kAbiMaxStaticSize ||
                (digits.size() > 1 && digits[0] == '0'))
                fail_parse("bad array length \"" + std::string(digits) + "\"");
            t = AbiType::array(std::move(t), n);
            if (t.head_size() > kAbiMaxStaticSize) fail_parse("type too large");
        }
        i = close + 1;
    }
    return t;
}

AbiType parse_param_type(const json& j, const std::string& type, unsigned depth) {
    if (depth > kAbiMaxTypeDepth) fail_parse("type nested too deeply");
    if (type.rfind("tuple", 0) == 0) {
        const json* comps = field(j, "components");
        if (!comps || !comps->is_array()) fail_parse("\"" + type + "\" without \"components\"");
        if (comps->empty()) fail_parse("empty tuple");
        std::vector<AbiParam> components;
        for (const auto& c : *comps) components.push_back(parse_param(c, depth + 1));
        AbiType base = AbiType::tuple(std::move(components));
        if (base.head_size() > kAbiMaxStaticSize) fail_parse("type too large");
        return apply_suffixes(std::move(base), std::string_view(type).substr(5), depth + 1);
    }
    auto t = parse_abi_type(type);
    if (!t) fail_parse("bad type \"" + type + "\": " + std::string(to_string(t.error())));
    if (t->depth() + depth > kAbiMaxTypeDepth) fail_parse("type nested too deeply");
    return std::move(*t);
}

AbiParam parse_param(const json& j, unsigned depth) {
    if (!j.is_object()) fail_parse("a parameter is not an object");
    AbiParam p;
    p.name = string_field(j, "name", false);
    p.internal_type = string_field(j, "internalType", false);
    p.indexed = bool_field(j, "indexed");
    p.type = parse_param_type(j, string_field(j, "type", true), depth);
    return p;
}

std::vector<AbiParam> parse_params(const json& entry, const char* key) {
    std::vector<AbiParam> out;
    const json* a = field(entry, key);
    if (!a) return out;
    if (!a->is_array()) fail_parse(std::string("\"") + key + "\" is not an array");
    for (const auto& p : *a) out.push_back(parse_param(p, 0));
    return out;
}

/// stateMutability, or the legacy "constant"/"payable" flags of pre-0.4.16 ABIs.
StateMutability parse_mutability(const json& entry) {
    if (field(entry, "stateMutability")) {
        const auto m = parse_state_mutability(string_field(entry, "stateMutability", true));
        if (!m) fail_parse("bad \"stateMutability\"");
        return *m;
    }
    if (bool_field(entry, "payable")) return StateMutability::payable;
    if (bool_field(entry, "constant")) return StateMutability::view;
    return StateMutability::nonpayable;
}

ContractAbi parse_entries(const json& root) {
    const json* entries = &root;
    if (root.is_object()) {  // a build artifact: {"abi": [...], ...}
        entries = field(root, "abi");
        if (!entries) fail_parse("no ABI array");
    }
    if (!entries->is_array()) fail_parse("the ABI is not an array");
    ContractAbi abi;
    size_t index = 0;
    for (const auto& e : *entries) {
        try {
            if (!e.is_object()) fail_parse("not an object");
            const std::string type = field(e, "type") ? string_field(e, "type", true) : "function";
            if (type == "function") {
                AbiFunction f;
                f.name = string_field(e, "name", true);
                f.inputs = parse_params(e, "inputs");
                f.outputs = parse_params(e, "outputs");
                f.state_mutability = parse_mutability(e);
                abi.functions.push_back(std::move(f));
            } else if (type == "event") {
                AbiEvent ev;
                ev.name = string_field(e, "name", true);
                ev.inputs = parse_params(e, "inputs");
                ev.anonymous = bool_field(e, "anonymous");
                size_t indexed = 0;
                for (const auto& p : ev.inputs) indexed += p.indexed ? 1 : 0;
                if (indexed > (ev.anonymous ? 4u : 3u)) fail_parse("too many indexed parameters");
                abi.events.push_back(std::move(ev));
            } else if (type == "error") {
                AbiCustomError er;
                er.name = string_field(e, "name", true);
                er.inputs = parse_params(e, "inputs");
                abi.errors.push_back(std::move(er));
            } else if (type == "constructor") {
                if (abi.constructor) fail_parse("a second constructor");
                abi.constructor = AbiConstructor{parse_params(e, "inputs"), parse_mutability(e)};
            } else if (type == "fallback") {
                abi.fallback = parse_mutability(e);
            } else if (type == "receive") {
                abi.receive = true;
            } else {
                fail_parse("unknown entry type \"" + type + "\"");
            }
        } catch (const ParseError& pe) {
            fail_parse("entry " + std::to_string(index) + ": " + pe.message);
        }
        ++index;
    }
    return abi;
}

}  // namespace

std::string to_json(const ContractAbi& abi) {
    std::vector<json> entries;
    if (abi.constructor) {
        json j = json::object();
        j["inputs"] = params_json(abi.constructor->inputs, false);
        j["stateMutability"] = std::string(to_string(abi.constructor->state_mutability));
        j["type"] = "constructor";
        entries.push_back(std::move(j));
    }
    for (const auto& e : abi.errors) {
        json j = json::object();
        j["inputs"] = params_json(e.inputs, false);
        j["name"] = e.name;
        j["type"] = "error";
        entries.push_back(std::move(j));
    }
    for (const auto& e : abi.events) {
        json j = json::object();
        j["anonymous"] = e.anonymous;
        j["inputs"] = params_json(e.inputs, true);
        j["name"] = e.name;
        j["type"] = "event";
        entries.push_back(std::move(j));
    }
    if (abi.fallback) {
        json j = json::object();
        j["stateMutability"] = std::string(to_string(*abi.fallback));
        j["type"] = "fallback";
        entries.push_back(std::move(j));
    }
    for (const auto& f : abi.functions) {
        json j = json::object();
        j["inputs"] = params_json(f.inputs, false);
        j["name"] = f.name;
        j["outputs"] = params_json(f.outputs, false);
        j["stateMutability"] = std::string(to_string(f.state_mutability));
        j["type"] = "function";
        entries.push_back(std::move(j));
    }
    if (abi.receive) {
        json j = json::object();
        j["stateMutability"] = "payable";
        j["type"] = "receive";
        entries.push_back(std::move(j));
    }
    // solc sorts the entries by (type, name); a stable sort keeps overloads in declaration order.
    auto key = [](const json& j) {
        return std::make_tuple(j["type"].get<std::string>(), j.contains("name") ? j["name"].get<std::string>() : std::string());
    };
    std::stable_sort(entries.begin(), entries.end(), [&](const json& a, const json& b) { return key(a) < key(b); });
    json out = json::array();
    for (auto& e : entries) out.push_back(std::move(e));
    return out.dump();
}

Result<ContractAbi> parse_abi_json(std::string_view text) {
    const json root = json::parse(text.begin(), text.end(), nullptr, false);
    if (root.is_discarded()) return fail_msg("ABI JSON: malformed JSON");
    try {
        return parse_entries(root);
    } catch (const ParseError& e) {
        return fail_msg("ABI JSON: " + e.message);
    } catch (const std::exception& e) {
        return fail_msg(std::string("ABI JSON: ") + e.what());
    }
}

}  // namespace swarm::vm
