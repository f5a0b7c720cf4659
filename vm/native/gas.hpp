#pragma once
/// The gas schedule of native contracts. Everything a native call does to the world costs exactly what the
/// same action costs an EVM contract (Cancun: EIP-2929 access lists, EIP-2200/3529 SSTORE, LOGn, CALL); the
/// C++ compute in between is charged by the fixed per-call and per-word costs below plus the explicit
/// charges a contract makes with CallContext::charge() for heavy maths. The schedule is part of consensus:
/// changing any number here is a hard fork.

#include <cstdint>

#include "vm/evm/host.hpp"

namespace swarm::vm::native::gas {

// ---- compute (our schedule) ---------------------------------------------------------------------------------

/// Charged on entry to every native frame: selector dispatch and frame set-up. solc's dispatcher spends
/// ~100-300 gas in comparisons and jumps before a function body starts; 200 keeps native calls on par.
inline constexpr int64_t kCallBase = 200;
/// Per 32-byte word the ABI decoder touches (CALLDATALOAD costs 3).
inline constexpr int64_t kDecodeWord = 3;
/// Per 32-byte word of return or revert data (MSTORE costs 3; memory expansion is not charged).
inline constexpr int64_t kEncodeWord = 3;

/// Explicit charges for the fixed-point library (vm/fixed), one per operation a contract performs. Rule:
/// native compute costs what the EVM charges for the same CPU time, never less than the matching opcode.
/// tests/vm/native/native_bench measures the EVM at ~1.2 gas per ns of CPU on arithmetic (a 20-term exp
/// loop: 1591 gas in ~1.3 us) and the C++ operations at: mul ~1.2 ns, div ~8.5 ns, sqrt ~81 ns, exp ~102 ns.
inline constexpr int64_t kFixedAdd = 3;  ///< ADD
inline constexpr int64_t kFixedMul = 5;  ///< MUL (the C++ mul is faster; the opcode price is the floor)
inline constexpr int64_t kFixedDiv = 10;
inline constexpr int64_t kFixedSqrt = 100;
inline constexpr int64_t kFixedExp = 130;

// ---- world access (EVM prices) ------------------------------------------------------------------------------

/// EIP-2929: first access to a slot in a transaction.
inline constexpr int64_t kColdSload = 2100;
/// EIP-2929: a warm slot or account read.
inline constexpr int64_t kWarmAccess = 100;
/// EIP-2929: first access to an account (CALL, BALANCE, EXTCODESIZE).
inline constexpr int64_t kColdAccountAccess = 2600;
/// EIP-2200: SSTORE fails when no more than the call stipend is left.
inline constexpr int64_t kSstoreSentry = 2300;
/// KECCAK256: 30 + 6 per word. A mapping slot hashes two words (42 gas), an array's data slot one (36).
inline constexpr int64_t kKeccakBase = 30;
inline constexpr int64_t kKeccakWord = 6;
/// LOGn: 375 + 375 per topic + 8 per data byte.
inline constexpr int64_t kLogBase = 375;
inline constexpr int64_t kLogTopic = 375;
inline constexpr int64_t kLogDataByte = 8;
/// CALL with value: 9000, of which the callee gets a 2300 stipend; 25000 more for a value call to an
/// account that does not exist (EIP-161).
inline constexpr int64_t kCallValue = 9000;
inline constexpr int64_t kCallStipend = 2300;
inline constexpr int64_t kNewAccount = 25000;
/// EIP-150: a call may forward all but 1/64 of the gas left.
inline constexpr int64_t kCallGasRetainDivisor = 64;
/// The deepest call frame (depth 1024 is the last one allowed).
inline constexpr int32_t kMaxCallDepth = 1024;

/// Gas and refund of one SSTORE, before the EIP-2929 cold surcharge.
struct SstoreCost {
    int64_t gas;
    int64_t refund;
};

/// EIP-2200 net metering with EIP-2929 costs and EIP-3529 refunds (London onwards), by the status the host
/// reports for the write. Add kColdSload when the slot was cold.
constexpr SstoreCost sstore_cost(StorageStatus s) noexcept {
    constexpr int64_t kSet = 20000;          // SSTORE_SET
    constexpr int64_t kReset = 5000 - 2100;  // SSTORE_RESET minus the cold read now charged separately
    constexpr int64_t kClears = 4800;        // EIP-3529 SSTORE_CLEARS_SCHEDULE
    switch (s) {
        case StorageStatus::assigned:
            return {kWarmAccess, 0};
        case StorageStatus::added:
            return {kSet, 0};
        case StorageStatus::deleted:
            return {kReset, kClears};
        case StorageStatus::modified:
            return {kReset, 0};
        case StorageStatus::deleted_added:
            return {kWarmAccess, -kClears};
        case StorageStatus::modified_deleted:
            return {kWarmAccess, kClears};
        case StorageStatus::deleted_restored:
            return {kWarmAccess, kReset - kWarmAccess - kClears};
        case StorageStatus::added_deleted:
            return {kWarmAccess, kSet - kWarmAccess};
        case StorageStatus::modified_restored:
            return {kWarmAccess, kReset - kWarmAccess};
    }
    return {kWarmAccess, 0};
}

/// KECCAK256's price for `size` bytes.
constexpr int64_t keccak_cost(uint64_t size) noexcept {
    return kKeccakBase + kKeccakWord * static_cast<int64_t>((size + 31) / 32);
}

}  // namespace swarm::vm::native::gas
