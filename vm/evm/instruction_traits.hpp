#pragma once
/// The Cancun instruction set: opcode values, mnemonics, static gas costs and stack requirements.
/// The interpreter charges `base_gas` and checks the stack from this table before running an instruction;
/// everything that depends on operands (memory, copies, cold access, ...) is charged by the instruction.

#include <array>
#include <cstdint>

namespace swarm::vm {

/// Opcode values (Yellow Paper appendix H, plus EIP-3855 PUSH0, EIP-1153 TLOAD/TSTORE, EIP-5656 MCOPY,
/// EIP-4844 BLOBHASH and EIP-7516 BLOBBASEFEE).
enum Opcode : uint8_t {
    OP_STOP = 0x00,
    OP_ADD = 0x01,
    OP_MUL = 0x02,
    OP_SUB = 0x03,
    OP_DIV = 0x04,
    OP_SDIV = 0x05,
    OP_MOD = 0x06,
    OP_SMOD = 0x07,
    OP_ADDMOD = 0x08,
    OP_MULMOD = 0x09,
    OP_EXP = 0x0a,
    OP_SIGNEXTEND = 0x0b,

    OP_LT = 0x10,
    OP_GT = 0x11,
    OP_SLT = 0x12,
    OP_SGT = 0x13,
    OP_EQ = 0x14,
    OP_ISZERO = 0x15,
    OP_AND = 0x16,
    OP_OR = 0x17,
    OP_XOR = 0x18,
    OP_NOT = 0x19,
    OP_BYTE = 0x1a,
    OP_SHL = 0x1b,
    OP_SHR = 0x1c,
    OP_SAR = 0x1d,

    OP_KECCAK256 = 0x20,

    OP_ADDRESS = 0x30,
    OP_BALANCE = 0x31,
    OP_ORIGIN = 0x32,
    OP_CALLER = 0x33,
    OP_CALLVALUE = 0x34,
    OP_CALLDATALOAD = 0x35,
    OP_CALLDATASIZE = 0x36,
    OP_CALLDATACOPY = 0x37,
    OP_CODESIZE = 0x38,
    OP_CODECOPY = 0x39,
    OP_GASPRICE = 0x3a,
    OP_EXTCODESIZE = 0x3b,
    OP_EXTCODECOPY = 0x3c,
    OP_RETURNDATASIZE = 0x3d,
    OP_RETURNDATACOPY = 0x3e,
    OP_EXTCODEHASH = 0x3f,

    OP_BLOCKHASH = 0x40,
    OP_COINBASE = 0x41,
    OP_TIMESTAMP = 0x42,
    OP_NUMBER = 0x43,
    OP_PREVRANDAO = 0x44,
    OP_GASLIMIT = 0x45,
    OP_CHAINID = 0x46,
    OP_SELFBALANCE = 0x47,
    OP_BASEFEE = 0x48,
    OP_BLOBHASH = 0x49,
    OP_BLOBBASEFEE = 0x4a,

    OP_POP = 0x50,
    OP_MLOAD = 0x51,
    OP_MSTORE = 0x52,
    OP_MSTORE8 = 0x53,
    OP_SLOAD = 0x54,
    OP_SSTORE = 0x55,
    OP_JUMP = 0x56,
    OP_JUMPI = 0x57,
    OP_PC = 0x58,
    OP_MSIZE = 0x59,
    OP_GAS = 0x5a,
    OP_JUMPDEST = 0x5b,
    OP_TLOAD = 0x5c,
    OP_TSTORE = 0x5d,
    OP_MCOPY = 0x5e,
    OP_PUSH0 = 0x5f,
    OP_PUSH1 = 0x60,
    OP_PUSH2 = 0x61,
    OP_PUSH3 = 0x62,
    OP_PUSH4 = 0x63,
    OP_PUSH5 = 0x64,
    OP_PUSH6 = 0x65,
    OP_PUSH7 = 0x66,
    OP_PUSH8 = 0x67,
    OP_PUSH9 = 0x68,
    OP_PUSH10 = 0x69,
    OP_PUSH11 = 0x6a,
    OP_PUSH12 = 0x6b,
    OP_PUSH13 = 0x6c,
    OP_PUSH14 = 0x6d,
    OP_PUSH15 = 0x6e,
    OP_PUSH16 = 0x6f,
    OP_PUSH17 = 0x70,
    OP_PUSH18 = 0x71,
    OP_PUSH19 = 0x72,
    OP_PUSH20 = 0x73,
    OP_PUSH21 = 0x74,
    OP_PUSH22 = 0x75,
    OP_PUSH23 = 0x76,
    OP_PUSH24 = 0x77,
    OP_PUSH25 = 0x78,
    OP_PUSH26 = 0x79,
    OP_PUSH27 = 0x7a,
    OP_PUSH28 = 0x7b,
    OP_PUSH29 = 0x7c,
    OP_PUSH30 = 0x7d,
    OP_PUSH31 = 0x7e,
    OP_PUSH32 = 0x7f,
    OP_DUP1 = 0x80,
    OP_DUP2 = 0x81,
    OP_DUP3 = 0x82,
    OP_DUP4 = 0x83,
    OP_DUP5 = 0x84,
    OP_DUP6 = 0x85,
    OP_DUP7 = 0x86,
    OP_DUP8 = 0x87,
    OP_DUP9 = 0x88,
    OP_DUP10 = 0x89,
    OP_DUP11 = 0x8a,
    OP_DUP12 = 0x8b,
    OP_DUP13 = 0x8c,
    OP_DUP14 = 0x8d,
    OP_DUP15 = 0x8e,
    OP_DUP16 = 0x8f,
    OP_SWAP1 = 0x90,
    OP_SWAP2 = 0x91,
    OP_SWAP3 = 0x92,
    OP_SWAP4 = 0x93,
    OP_SWAP5 = 0x94,
    OP_SWAP6 = 0x95,
    OP_SWAP7 = 0x96,
    OP_SWAP8 = 0x97,
    OP_SWAP9 = 0x98,
    OP_SWAP10 = 0x99,
    OP_SWAP11 = 0x9a,
    OP_SWAP12 = 0x9b,
    OP_SWAP13 = 0x9c,
    OP_SWAP14 = 0x9d,
    OP_SWAP15 = 0x9e,
    OP_SWAP16 = 0x9f,
    OP_LOG0 = 0xa0,
    OP_LOG1 = 0xa1,
    OP_LOG2 = 0xa2,
    OP_LOG3 = 0xa3,
    OP_LOG4 = 0xa4,

    OP_CREATE = 0xf0,
    OP_CALL = 0xf1,
    OP_CALLCODE = 0xf2,
    OP_RETURN = 0xf3,
    OP_DELEGATECALL = 0xf4,
    OP_CREATE2 = 0xf5,
    OP_STATICCALL = 0xfa,
    OP_REVERT = 0xfd,
    OP_INVALID = 0xfe,
    OP_SELFDESTRUCT = 0xff,
};

/// Static properties of one opcode in Cancun.
struct InstructionTraits {
    const char* name = nullptr;  ///< mnemonic; nullptr for opcodes undefined in Cancun
    int16_t base_gas = 0;        ///< charged before the instruction runs (the warm cost for EIP-2929 accesses)
    int8_t stack_req = 0;        ///< items that must be on the stack
    int8_t stack_change = 0;     ///< net change of the stack height (at most +1)
    uint8_t immediate_size = 0;  ///< bytes of immediate data (PUSHn: n)
};

/// EVM stack limit (Yellow Paper 9.1).
inline constexpr int kStackLimit = 1024;
/// Nested call/create depth limit (EIP-150 keeps the 1024 limit; the 63/64 rule makes it hard to reach).
inline constexpr int kCallDepthLimit = 1024;

namespace gas {
inline constexpr int64_t kWarmStorageReadCost = 100;     ///< EIP-2929 WARM_STORAGE_READ_COST
inline constexpr int64_t kColdSloadCost = 2100;          ///< EIP-2929 COLD_SLOAD_COST
inline constexpr int64_t kColdAccountAccessCost = 2600;  ///< EIP-2929 COLD_ACCOUNT_ACCESS_COST
/// What a cold account access costs on top of the warm cost already charged as base gas.
inline constexpr int64_t kAdditionalColdAccountAccessCost = kColdAccountAccessCost - kWarmStorageReadCost;
/// What a cold SLOAD costs on top of the warm cost already charged as base gas.
inline constexpr int64_t kAdditionalColdSloadCost = kColdSloadCost - kWarmStorageReadCost;
inline constexpr int64_t kSstoreSetCost = 20000;                    ///< EIP-2200 SSTORE_SET_GAS
inline constexpr int64_t kSstoreResetCost = 5000 - kColdSloadCost;  ///< EIP-2929: 2900
inline constexpr int64_t kSstoreClearsRefund = 4800;                ///< EIP-3529 SSTORE_CLEARS_SCHEDULE
inline constexpr int64_t kSstoreSentry = 2300;                      ///< EIP-2200: SSTORE needs gas_left > 2300
inline constexpr int64_t kCallValueCost = 9000;
inline constexpr int64_t kCallStipend = 2300;
inline constexpr int64_t kNewAccountCost = 25000;
inline constexpr int64_t kCopyWordCost = 3;
inline constexpr int64_t kKeccakWordCost = 6;
inline constexpr int64_t kLogDataCost = 8;
inline constexpr int64_t kExpByteCost = 50;         ///< EIP-160
inline constexpr int64_t kInitcodeWordCost = 2;     ///< EIP-3860
inline constexpr int64_t kMaxInitcodeSize = 49152;  ///< EIP-3860: 2 * 24576
inline constexpr int64_t kMemoryWordCost = 3;
inline constexpr int64_t kQuadCoeffDiv = 512;
}  // namespace gas

namespace detail {

constexpr std::array<InstructionTraits, 256> make_instruction_traits() noexcept {
    std::array<InstructionTraits, 256> t{};
    auto set = [&t](uint8_t op, const char* name, int16_t gas_cost, int8_t req, int8_t change) {
        t[op] = InstructionTraits{name, gas_cost, req, change, 0};
    };
    set(OP_STOP, "STOP", 0, 0, 0);
    set(OP_ADD, "ADD", 3, 2, -1);
    set(OP_MUL, "MUL", 5, 2, -1);
    set(OP_SUB, "SUB", 3, 2, -1);
    set(OP_DIV, "DIV", 5, 2, -1);
    set(OP_SDIV, "SDIV", 5, 2, -1);
    set(OP_MOD, "MOD", 5, 2, -1);
    set(OP_SMOD, "SMOD", 5, 2, -1);
    set(OP_ADDMOD, "ADDMOD", 8, 3, -2);
    set(OP_MULMOD, "MULMOD", 8, 3, -2);
    set(OP_EXP, "EXP", 10, 2, -1);
    set(OP_SIGNEXTEND, "SIGNEXTEND", 5, 2, -1);

    set(OP_LT, "LT", 3, 2, -1);
    set(OP_GT, "GT", 3, 2, -1);
    set(OP_SLT, "SLT", 3, 2, -1);
    set(OP_SGT, "SGT", 3, 2, -1);
    set(OP_EQ, "EQ", 3, 2, -1);
    set(OP_ISZERO, "ISZERO", 3, 1, 0);
    set(OP_AND, "AND", 3, 2, -1);
    set(OP_OR, "OR", 3, 2, -1);
    set(OP_XOR, "XOR", 3, 2, -1);
    set(OP_NOT, "NOT", 3, 1, 0);
    set(OP_BYTE, "BYTE", 3, 2, -1);
    set(OP_SHL, "SHL", 3, 2, -1);
    set(OP_SHR, "SHR", 3, 2, -1);
    set(OP_SAR, "SAR", 3, 2, -1);

    set(OP_KECCAK256, "KECCAK256", 30, 2, -1);

    set(OP_ADDRESS, "ADDRESS", 2, 0, 1);
    set(OP_BALANCE, "BALANCE", 100, 1, 0);
    set(OP_ORIGIN, "ORIGIN", 2, 0, 1);
    set(OP_CALLER, "CALLER", 2, 0, 1);
    set(OP_CALLVALUE, "CALLVALUE", 2, 0, 1);
    set(OP_CALLDATALOAD, "CALLDATALOAD", 3, 1, 0);
    set(OP_CALLDATASIZE, "CALLDATASIZE", 2, 0, 1);
    set(OP_CALLDATACOPY, "CALLDATACOPY", 3, 3, -3);
    set(OP_CODESIZE, "CODESIZE", 2, 0, 1);
    set(OP_CODECOPY, "CODECOPY", 3, 3, -3);
    set(OP_GASPRICE, "GASPRICE", 2, 0, 1);
    set(OP_EXTCODESIZE, "EXTCODESIZE", 100, 1, 0);
    set(OP_EXTCODECOPY, "EXTCODECOPY", 100, 4, -4);
    set(OP_RETURNDATASIZE, "RETURNDATASIZE", 2, 0, 1);
    set(OP_RETURNDATACOPY, "RETURNDATACOPY", 3, 3, -3);
    set(OP_EXTCODEHASH, "EXTCODEHASH", 100, 1, 0);

    set(OP_BLOCKHASH, "BLOCKHASH", 20, 1, 0);
    set(OP_COINBASE, "COINBASE", 2, 0, 1);
    set(OP_TIMESTAMP, "TIMESTAMP", 2, 0, 1);
    set(OP_NUMBER, "NUMBER", 2, 0, 1);
    set(OP_PREVRANDAO, "PREVRANDAO", 2, 0, 1);
    set(OP_GASLIMIT, "GASLIMIT", 2, 0, 1);
    set(OP_CHAINID, "CHAINID", 2, 0, 1);
    set(OP_SELFBALANCE, "SELFBALANCE", 5, 0, 1);
    set(OP_BASEFEE, "BASEFEE", 2, 0, 1);
    set(OP_BLOBHASH, "BLOBHASH", 3, 1, 0);
    set(OP_BLOBBASEFEE, "BLOBBASEFEE", 2, 0, 1);

    set(OP_POP, "POP", 2, 1, -1);
    set(OP_MLOAD, "MLOAD", 3, 1, 0);
    set(OP_MSTORE, "MSTORE", 3, 2, -2);
    set(OP_MSTORE8, "MSTORE8", 3, 2, -2);
    set(OP_SLOAD, "SLOAD", 100, 1, 0);
    set(OP_SSTORE, "SSTORE", 0, 2, -2);
    set(OP_JUMP, "JUMP", 8, 1, -1);
    set(OP_JUMPI, "JUMPI", 10, 2, -2);
    set(OP_PC, "PC", 2, 0, 1);
    set(OP_MSIZE, "MSIZE", 2, 0, 1);
    set(OP_GAS, "GAS", 2, 0, 1);
    set(OP_JUMPDEST, "JUMPDEST", 1, 0, 0);
    set(OP_TLOAD, "TLOAD", 100, 1, 0);
    set(OP_TSTORE, "TSTORE", 100, 2, -2);
    set(OP_MCOPY, "MCOPY", 3, 3, -3);
    set(OP_PUSH0, "PUSH0", 2, 0, 1);

    constexpr const char* kPushNames[32] = {
        "PUSH1",  "PUSH2",  "PUSH3",  "PUSH4",  "PUSH5",  "PUSH6",  "PUSH7",  "PUSH8",  "PUSH9",  "PUSH10", "PUSH11",
        "PUSH12", "PUSH13", "PUSH14", "PUSH15", "PUSH16", "PUSH17", "PUSH18", "PUSH19", "PUSH20", "PUSH21", "PUSH22",
        "PUSH23", "PUSH24", "PUSH25", "PUSH26", "PUSH27", "PUSH28", "PUSH29", "PUSH30", "PUSH31", "PUSH32"};
    constexpr const char* kDupNames[16] = {"DUP1", "DUP2",  "DUP3",  "DUP4",  "DUP5",  "DUP6",  "DUP7",  "DUP8",
                                           "DUP9", "DUP10", "DUP11", "DUP12", "DUP13", "DUP14", "DUP15", "DUP16"};
    constexpr const char* kSwapNames[16] = {"SWAP1",  "SWAP2",  "SWAP3",  "SWAP4",  "SWAP5",  "SWAP6",
                                            "SWAP7",  "SWAP8",  "SWAP9",  "SWAP10", "SWAP11", "SWAP12",
                                            "SWAP13", "SWAP14", "SWAP15", "SWAP16"};
    for (int i = 0; i < 32; ++i) {
        t[OP_PUSH1 + i] = InstructionTraits{kPushNames[i], 3, 0, 1, static_cast<uint8_t>(i + 1)};
    }
    for (int i = 0; i < 16; ++i) {
        set(static_cast<uint8_t>(OP_DUP1 + i), kDupNames[i], 3, static_cast<int8_t>(i + 1), 1);
        set(static_cast<uint8_t>(OP_SWAP1 + i), kSwapNames[i], 3, static_cast<int8_t>(i + 2), 0);
    }
    constexpr const char* kLogNames[5] = {"LOG0", "LOG1", "LOG2", "LOG3", "LOG4"};
    for (int i = 0; i <= 4; ++i) {
        set(static_cast<uint8_t>(OP_LOG0 + i), kLogNames[i], static_cast<int16_t>(375 * (i + 1)),
            static_cast<int8_t>(i + 2), static_cast<int8_t>(-(i + 2)));
    }

    set(OP_CREATE, "CREATE", 32000, 3, -2);
    set(OP_CALL, "CALL", 100, 7, -6);
    set(OP_CALLCODE, "CALLCODE", 100, 7, -6);
    set(OP_RETURN, "RETURN", 0, 2, -2);
    set(OP_DELEGATECALL, "DELEGATECALL", 100, 6, -5);
    set(OP_CREATE2, "CREATE2", 32000, 4, -3);
    set(OP_STATICCALL, "STATICCALL", 100, 6, -5);
    set(OP_REVERT, "REVERT", 0, 2, -2);
    set(OP_INVALID, "INVALID", 0, 0, 0);
    set(OP_SELFDESTRUCT, "SELFDESTRUCT", 5000, 1, -1);
    return t;
}

}  // namespace detail

/// Traits of every opcode, indexed by opcode value. Undefined opcodes have name == nullptr.
inline constexpr std::array<InstructionTraits, 256> kInstructionTraits = detail::make_instruction_traits();

/// True when `op` is an instruction of Cancun (INVALID 0xfe counts as defined).
constexpr bool is_defined(uint8_t op) noexcept {
    return kInstructionTraits[op].name != nullptr;
}

}  // namespace swarm::vm
