#pragma once
// Shared helpers of the ABI tests: golden-vector files and the type-directed conversion of their JSON values
// into AbiValue (integers as numbers or decimal strings, bytes as 0x-hex or as ASCII text, arrays and tuples
// as JSON arrays).

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "vm/abi/abi_type.hpp"
#include "vm/abi/abi_value.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::vm::test {

inline std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A golden-vector file beside this test.
inline nlohmann::json vectors(const std::string& name) {
    return nlohmann::json::parse(read_file(std::string(SWARM_SOURCE_DIR) + "/tests/vm/abi/" + name));
}

inline bytes hex(std::string_view h) {
    auto b = from_hex(h);
    if (!b) throw std::runtime_error("bad hex " + std::string(h));
    return *b;
}

inline uint256 integer(const nlohmann::json& j) {
    std::string s = j.is_number() ? j.dump() : j.get<std::string>();
    const bool negative = !s.empty() && s[0] == '-';
    if (negative) s.erase(0, 1);
    const auto v = parse_uint256(s);
    if (!v) throw std::runtime_error("bad integer " + j.dump());
    return negative ? -*v : *v;
}

inline AbiValue value_from_json(const AbiType& t, const nlohmann::json& j) {
    switch (t.kind()) {
        case AbiKind::unsigned_int:
        case AbiKind::signed_int:
            return AbiValue::of_uint(integer(j));
        case AbiKind::address: {
            const auto a = Address::from_hex(j.get<std::string>());
            if (!a) throw std::runtime_error("bad address " + j.dump());
            return AbiValue::of_address(*a);
        }
        case AbiKind::boolean:
            return AbiValue::of_bool(j.get<bool>());
        case AbiKind::fixed_bytes:
        case AbiKind::bytes: {
            const std::string s = j.get<std::string>();
            if (s.rfind("0x", 0) == 0) return AbiValue::of_bytes(hex(s));
            return AbiValue::of_bytes(as_bytes(s));
        }
        case AbiKind::string:
            return AbiValue::of_string(j.get<std::string>());
        case AbiKind::fixed_array:
        case AbiKind::dynamic_array: {
            AbiValue::List items;
            for (const auto& e : j) items.push_back(value_from_json(t.element(), e));
            return AbiValue::of_list(std::move(items));
        }
        case AbiKind::tuple: {
            AbiValue::List items;
            for (size_t i = 0; i < t.components().size(); ++i)
                items.push_back(value_from_json(t.components()[i].type, j.at(i)));
            return AbiValue::of_list(std::move(items));
        }
    }
    throw std::runtime_error("unreachable");
}

inline AbiType type(std::string_view s) {
    auto t = parse_abi_type(s);
    if (!t) throw std::runtime_error("bad type " + std::string(s) + ": " + std::string(to_string(t.error())));
    return *t;
}

}  // namespace swarm::vm::test
