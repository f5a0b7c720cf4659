#pragma once
// Helpers shared by the precompile tests: hex, addresses, and the JSON vector files beside the tests.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/precompiles/precompiles.hpp"

namespace swarm::vm {
/// Readable status codes in test failure messages (found by GoogleTest through argument-dependent lookup).
inline void PrintTo(StatusCode s, std::ostream* os) {
    static constexpr const char* kNames[] = {"success",
                                             "revert",
                                             "out_of_gas",
                                             "invalid_instruction",
                                             "undefined_instruction",
                                             "stack_overflow",
                                             "stack_underflow",
                                             "bad_jump_destination",
                                             "invalid_memory_access",
                                             "call_depth_exceeded",
                                             "static_mode_violation",
                                             "precompile_failure",
                                             "contract_validation_failure",
                                             "argument_out_of_range",
                                             "insufficient_balance",
                                             "nonce_overflow",
                                             "address_collision",
                                             "internal_error"};
    const auto i = static_cast<size_t>(s);
    *os << (i < std::size(kNames) ? kNames[i] : "unknown status");
}
}  // namespace swarm::vm

namespace swarm::vm::test {

inline bytes hex(std::string_view h) {
    auto b = from_hex(h);
    EXPECT_TRUE(b.has_value()) << "bad hex in test: " << h;
    return b.value_or(bytes{});
}

inline Address precompile_address(uint8_t id) {
    Address a;
    a.bytes[19] = id;
    return a;
}

inline ExecResult run(uint8_t id, bytes_view input, int64_t gas) {
    return run_precompile(precompile_address(id), input, gas);
}

struct Vector {
    std::string name;
    bytes input;
    std::string expected;  // lower-case hex
    int64_t gas = 0;
};

/// Reads tests/vm/precompiles/vectors/<file>: {"source": ..., "vectors": [{name, input, expected, gas}]}.
inline std::vector<Vector> load_vectors(const std::string& file) {
    const std::string path = std::string(SWARM_SOURCE_DIR) + "/tests/vm/precompiles/vectors/" + file;
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << "cannot open " << path;
    std::vector<Vector> out;
    if (!in.good()) return out;
    const auto j = nlohmann::json::parse(in);
    for (const auto& v : j.at("vectors"))
        out.push_back({v.at("name").get<std::string>(), hex(v.at("input").get<std::string>()),
                       v.at("expected").get<std::string>(), v.at("gas").get<int64_t>()});
    EXPECT_FALSE(out.empty()) << path;
    return out;
}

/// Runs every vector at precompile `id` with exactly its gas (expecting gas_left 0 and the output), then with
/// one gas less (expecting out_of_gas).
inline void check_vectors(uint8_t id, const std::string& file) {
    for (const auto& v : load_vectors(file)) {
        SCOPED_TRACE(file + ": " + v.name);
        const ExecResult ok = run(id, v.input, v.gas);
        EXPECT_EQ(ok.status, StatusCode::success);
        EXPECT_EQ(ok.gas_left, 0);
        EXPECT_EQ(to_hex(ok.output), v.expected);
        EXPECT_EQ(precompile_gas_cost(precompile_address(id), v.input), v.gas);
        const ExecResult oog = run(id, v.input, v.gas - 1);
        EXPECT_EQ(oog.status, StatusCode::out_of_gas);
        EXPECT_EQ(oog.gas_left, 0);
        EXPECT_TRUE(oog.output.empty());
    }
}

}  // namespace swarm::vm::test
