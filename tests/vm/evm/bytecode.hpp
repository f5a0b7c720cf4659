#pragma once
/// A tiny DSL for writing EVM bytecode in tests:
///   push(1) + push(2) + OP_ADD + ret_top()
///   sstore(0xee, 0xff) + sload(0xee) + ret(0, 1)
/// Helpers taking operands push them so that the first operand ends up on top of the stack.
/// Note: `OP_A + OP_B` is integer addition; start an expression with a Bytecode (e.g. `bc(OP_A) + OP_B`).

#include <initializer_list>
#include <string>
#include <string_view>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/evm/instruction_traits.hpp"

namespace swarm::vm::test {

struct Bytecode {
    bytes code;

    Bytecode() = default;
    Bytecode(Opcode op) : code(1, static_cast<uint8_t>(op)) {}  // NOLINT(google-explicit-constructor)
    explicit Bytecode(bytes b) : code(std::move(b)) {}

    Bytecode& operator+=(const Bytecode& other) {
        code += other.code;
        return *this;
    }
    friend Bytecode operator+(Bytecode a, const Bytecode& b) { return a += b; }
    friend Bytecode operator+(Bytecode a, Opcode op) { return a += Bytecode{op}; }
    friend Bytecode operator+(Opcode op, const Bytecode& b) { return Bytecode{op} += b; }

    /// The code repeated n times.
    friend Bytecode operator*(int n, const Bytecode& b) {
        Bytecode r;
        for (int i = 0; i < n; ++i) r += b;
        return r;
    }

    size_t size() const { return code.size(); }
    operator bytes_view() const { return code; }  // NOLINT(google-explicit-constructor)
};

inline Bytecode bc(Opcode op) {
    return Bytecode{op};
}

/// Raw bytes from hex (no 0x).
inline Bytecode raw(std::string_view hex) {
    auto b = from_hex(hex);
    return Bytecode{b ? *b : bytes{}};
}

/// PUSHn of exactly `data` (1..32 bytes).
inline Bytecode push_bytes(bytes_view data) {
    Bytecode r{static_cast<Opcode>(OP_PUSH1 + data.size() - 1)};
    r.code += data;
    return r;
}

/// The shortest PUSHn (PUSH1 for 0; use bc(OP_PUSH0) for PUSH0).
inline Bytecode push(const uint256& v) {
    const unsigned n = count_significant_bytes(v);
    uint8_t buf[32];
    store_be(buf, v);
    return push_bytes(n == 0 ? bytes_view{buf + 31, 1} : bytes_view{buf + 32 - n, n});
}
inline Bytecode push(uint64_t v) {
    return push(uint256{v});
}
inline Bytecode push(const Address& a) {
    return push_bytes(a.view());
}

/// An operand: a value to push, or code that leaves one value on the stack.
struct Operand {
    Bytecode code;
    Operand(uint64_t v) : code(push(v)) {}        // NOLINT(google-explicit-constructor)
    Operand(const uint256& v) : code(push(v)) {}  // NOLINT(google-explicit-constructor)
    Operand(const Address& a) : code(push(a)) {}  // NOLINT(google-explicit-constructor)
    Operand(const Bytecode& b) : code(b) {}       // NOLINT(google-explicit-constructor)
    Operand(Opcode op) : code(op) {}              // NOLINT(google-explicit-constructor)
};

/// `op` with operands pushed so that args[0] is on top.
inline Bytecode op(Opcode opcode, std::initializer_list<Operand> args = {}) {
    Bytecode r;
    for (auto it = std::rbegin(args); it != std::rend(args); ++it) r += it->code;
    return r + opcode;
}

inline Bytecode add(Operand a, Operand b) {
    return op(OP_ADD, {a, b});
}
inline Bytecode mstore(Operand offset, Operand value) {
    return op(OP_MSTORE, {offset, value});
}
inline Bytecode mstore(Operand offset) {
    return offset.code + OP_MSTORE;
}
inline Bytecode mstore8(Operand offset, Operand value) {
    return op(OP_MSTORE8, {offset, value});
}
inline Bytecode mload(Operand offset) {
    return op(OP_MLOAD, {offset});
}
inline Bytecode sstore(Operand key, Operand value) {
    return op(OP_SSTORE, {key, value});
}
inline Bytecode sload(Operand key) {
    return op(OP_SLOAD, {key});
}
inline Bytecode tstore(Operand key, Operand value) {
    return op(OP_TSTORE, {key, value});
}
inline Bytecode tload(Operand key) {
    return op(OP_TLOAD, {key});
}
inline Bytecode calldataload(Operand offset) {
    return op(OP_CALLDATALOAD, {offset});
}
inline Bytecode jump(Operand dest) {
    return op(OP_JUMP, {dest});
}
inline Bytecode jumpi(Operand dest, Operand cond) {
    return op(OP_JUMPI, {dest, cond});
}
inline Bytecode ret(Operand offset, Operand size) {
    return op(OP_RETURN, {offset, size});
}
inline Bytecode revert(Operand offset, Operand size) {
    return op(OP_REVERT, {offset, size});
}
/// Stores the stack top at memory 0 and returns that word.
inline Bytecode ret_top() {
    return mstore(0) + ret(0, 32);
}
inline Bytecode keccak256(Operand offset, Operand size) {
    return op(OP_KECCAK256, {offset, size});
}
inline Bytecode selfdestruct(Operand beneficiary) {
    return op(OP_SELFDESTRUCT, {beneficiary});
}

/// A call-family instruction with its seven (or six) operands.
struct CallBuilder {
    Opcode opcode;
    Operand gas_{0};
    Operand address_{0};
    Operand value_{0};
    Operand in_offset_{0};
    Operand in_size_{0};
    Operand out_offset_{0};
    Operand out_size_{0};

    CallBuilder& gas(Operand g) {
        gas_ = std::move(g);
        return *this;
    }
    CallBuilder& address(Operand a) {
        address_ = std::move(a);
        return *this;
    }
    CallBuilder& value(Operand v) {
        value_ = std::move(v);
        return *this;
    }
    CallBuilder& input(Operand offset, Operand size) {
        in_offset_ = std::move(offset);
        in_size_ = std::move(size);
        return *this;
    }
    CallBuilder& output(Operand offset, Operand size) {
        out_offset_ = std::move(offset);
        out_size_ = std::move(size);
        return *this;
    }
    operator Bytecode() const {  // NOLINT(google-explicit-constructor)
        const bool has_value = opcode == OP_CALL || opcode == OP_CALLCODE;
        Bytecode r = out_size_.code + out_offset_.code + in_size_.code + in_offset_.code;
        if (has_value) r += value_.code;
        return r + address_.code + gas_.code + opcode;
    }
    friend Bytecode operator+(const CallBuilder& a, const Bytecode& b) { return Bytecode(a) + b; }
    friend Bytecode operator+(const Bytecode& a, const CallBuilder& b) { return a + Bytecode(b); }
    friend Bytecode operator+(const CallBuilder& a, Opcode b) { return Bytecode(a) + b; }
};

inline CallBuilder call(Opcode opcode) {
    return CallBuilder{opcode};
}

/// CREATE/CREATE2 of memory[offset, offset + size) with `value` (and `salt` for CREATE2).
inline Bytecode create(Operand value, Operand offset, Operand size) {
    return op(OP_CREATE, {value, offset, size});
}
inline Bytecode create2(Operand value, Operand offset, Operand size, Operand salt) {
    return op(OP_CREATE2, {value, offset, size, salt});
}

/// Code that writes `data` to memory at `offset` with MSTORE8s (for initcode and call inputs).
inline Bytecode mstore_bytes(uint64_t offset, bytes_view data) {
    Bytecode r;
    for (size_t i = 0; i < data.size(); ++i) r += mstore8(offset + i, data[i]);
    return r;
}

/// Initcode that deploys `runtime` (copied from the end of the initcode with CODECOPY).
inline Bytecode deploy(const Bytecode& runtime) {
    // PUSH2 size, DUP1, PUSH2 offset, PUSH1 0, CODECOPY, PUSH1 0, RETURN: 13 bytes of prefix.
    const uint64_t size = runtime.size();
    auto push2 = [](uint64_t v) { return push_bytes(bytes{static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)}); };
    Bytecode prefix = push2(size) + OP_DUP1 + push2(13) + push(0) + OP_CODECOPY + push(0) + OP_RETURN;
    return prefix + runtime;
}

}  // namespace swarm::vm::test
