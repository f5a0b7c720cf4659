#pragma once
/// The shared fixture of the interpreter tests: one contract account, a TestHost and helpers to run code
/// and inspect the result.

#include <gtest/gtest.h>

#include <ostream>

#include "tests/vm/evm/bytecode.hpp"
#include "tests/vm/evm/test_host.hpp"
#include "vm/evm/instructions.hpp"
#include "vm/evm/vm.hpp"

namespace swarm::vm {

inline void PrintTo(StatusCode s, std::ostream* os) {
    *os << to_string(s);
}

}  // namespace swarm::vm

namespace swarm::vm::test {

/// An address whose low 8 bytes are `v`.
inline Address make_address(uint64_t v) {
    Address a;
    for (int i = 0; i < 8; ++i) a.bytes[19 - i] = static_cast<uint8_t>(v >> (8 * i));
    return a;
}

inline uint256 word(std::string_view hex) {
    return *parse_uint256(hex);
}

/// Sum of the base gas of every instruction of straight-line code (PUSH data skipped).
inline int64_t static_gas(bytes_view code) {
    int64_t g = 0;
    for (size_t i = 0; i < code.size(); ++i) {
        g += kInstructionTraits[code[i]].base_gas;
        i += kInstructionTraits[code[i]].immediate_size;
    }
    return g;
}

class EvmTest : public ::testing::Test {
  protected:
    static constexpr int64_t kDefaultGas = 1'000'000;
    const Address kContract = make_address(0xc0de);
    const Address kSender = make_address(0x5e4d);
    const Address kOrigin = make_address(0x0419);

    TestHost host;
    Message msg;
    ExecResult result;
    int64_t gas_limit = 0;
    bytes input_;

    EvmTest() {
        msg.recipient = kContract;
        msg.code_address = kContract;
        msg.sender = kSender;
        host.accounts[kContract].nonce = 1;
        host.tx.origin = kOrigin;
    }

    void execute(int64_t gas, bytes_view code, bytes_view input = {}) {
        input_ = copy_bytes(input);
        msg.input = input_;
        msg.gas = gas;
        gas_limit = gas;
        host.accounts[kContract].code = copy_bytes(code);
        result = vm::execute(host, msg, code);
    }
    void execute(bytes_view code, bytes_view input = {}) { execute(kDefaultGas, code, input); }
    void execute(int64_t gas, const Bytecode& code, bytes_view input = {}) { execute(gas, code.code, input); }
    void execute(const Bytecode& code, bytes_view input = {}) { execute(kDefaultGas, code.code, input); }

    int64_t gas_used() const { return gas_limit - result.gas_left; }

    /// The output as a word (the output must be exactly 32 bytes).
    uint256 output_word() const {
        EXPECT_EQ(result.output.size(), 32u);
        return result.output.size() == 32 ? load_be32(result.output.data()) : uint256{};
    }
};

}  // namespace swarm::vm::test
