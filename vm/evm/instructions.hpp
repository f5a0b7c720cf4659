#pragma once
/// Helpers shared by the dispatch loop and the out-of-line instructions (internal to vm/evm).
///
/// Out-of-line instructions take the frame state, a pointer to the current stack top (top[0] is the
/// top item, top[-1] the one below) and the gas left after the base cost was charged. They write their
/// results into the stack slots the dispatch loop keeps (the loop moves the top by the opcode's
/// stack_change afterwards) and return the status and the gas left.

#include <bit>
#include <cstdint>
#include <cstring>

#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/evm/execution_state.hpp"
#include "vm/evm/instruction_traits.hpp"

namespace swarm::vm {

static_assert(std::endian::native == std::endian::little, "the word loads below assume a little-endian host");

inline uint64_t load64_be(const uint8_t* p) noexcept {
    uint64_t v;
    std::memcpy(&v, p, 8);
    return __builtin_bswap64(v);
}

inline void store64_be(uint8_t* p, uint64_t v) noexcept {
    v = __builtin_bswap64(v);
    std::memcpy(p, &v, 8);
}

/// 32 big-endian bytes to a word.
inline uint256 load_word(const uint8_t* p) noexcept {
    return {load64_be(p + 24), load64_be(p + 16), load64_be(p + 8), load64_be(p)};
}

/// A word to 32 big-endian bytes.
inline void store_word(uint8_t* p, const uint256& v) noexcept {
    store64_be(p, v.w[3]);
    store64_be(p + 8, v.w[2]);
    store64_be(p + 16, v.w[1]);
    store64_be(p + 24, v.w[0]);
}

/// The low 160 bits of a word as an address.
inline Address to_address(const uint256& v) noexcept {
    uint8_t buf[32];
    store_word(buf, v);
    Address a;
    std::memcpy(a.bytes.data(), buf + 12, 20);
    return a;
}

inline uint256 to_word(const Address& a) noexcept {
    uint8_t buf[32]{};
    std::memcpy(buf + 12, a.bytes.data(), 20);
    return load_word(buf);
}

inline uint256 to_word(const Hash& h) noexcept {
    return load_word(h.bytes.data());
}

inline Hash to_hash(const uint256& v) noexcept {
    Hash h;
    store_word(h.bytes.data(), v);
    return h;
}

/// Yellow Paper eq. (326): C_mem(a) = 3a + a^2 / 512 for a words. Exact in int64 for a <= 2^28 words.
constexpr int64_t memory_cost(uint64_t words) noexcept {
    return static_cast<int64_t>(gas::kMemoryWordCost * words + words * words / gas::kQuadCoeffDiv);
}

constexpr uint64_t num_words(uint64_t size) noexcept {
    return (size + 31) / 32;
}

/// Charges the expansion from the current memory size to `new_size` bytes (rounded up to words) and
/// grows memory. Returns the gas left, negative when there is not enough (memory is then unchanged).
int64_t grow_memory(ExecutionState& st, int64_t gas_left, uint64_t new_size) noexcept;

/// Makes [offset, offset + size) addressable, charging expansion gas. A zero size touches nothing (the
/// offset may then be anything). Returns false on out of gas, including regions past Memory::kMaxSize.
inline bool check_memory(ExecutionState& st, int64_t& gas_left, const uint256& offset, const uint256& size) noexcept {
    if (!size) return true;
    if (!offset.fits64() || !size.fits64() || (offset.w[0] | size.w[0]) >= Memory::kMaxSize) [[unlikely]]
        return false;
    const uint64_t end = offset.w[0] + size.w[0];
    if (end > st.memory.size()) {
        gas_left = grow_memory(st, gas_left, end);
        return gas_left >= 0;
    }
    return true;
}

/// check_memory() for a 32-byte or 1-byte access at `offset` (MLOAD, MSTORE, MSTORE8).
inline bool check_memory_fixed(ExecutionState& st, int64_t& gas_left, const uint256& offset, uint64_t size) noexcept {
    if (!offset.fits64() || offset.w[0] >= Memory::kMaxSize) [[unlikely]]
        return false;
    const uint64_t end = offset.w[0] + size;
    if (end > st.memory.size()) [[unlikely]] {
        gas_left = grow_memory(st, gas_left, end);
        return gas_left >= 0;
    }
    return true;
}

/// Copies src[offset, offset + size) into dst, zero-filling past the end of src (CALLDATACOPY, CODECOPY).
inline void copy_padded(uint8_t* dst, size_t size, bytes_view src, const uint256& offset) noexcept {
    const size_t off = offset.fits64() && offset.w[0] < src.size() ? static_cast<size_t>(offset.w[0]) : src.size();
    const size_t n = size < src.size() - off ? size : src.size() - off;
    if (n != 0) std::memcpy(dst, src.data() + off, n);
    if (size > n) std::memset(dst + n, 0, size - n);
}

// Out-of-line instructions (instructions_*.cpp). Each has the stack effect of its kInstructionTraits entry.
OpResult op_keccak256(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_balance(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_calldatacopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_codecopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_extcodesize(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_extcodecopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_returndatacopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_extcodehash(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_blockhash(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_blobhash(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_mcopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_log(ExecutionState& st, uint256* top, int64_t gas_left, int num_topics) noexcept;
OpResult op_selfdestruct(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;

OpResult op_sload(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_sstore(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_tload(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_tstore(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;

OpResult op_call(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_callcode(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_delegatecall(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_staticcall(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_create(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;
OpResult op_create2(ExecutionState& st, uint256* top, int64_t gas_left) noexcept;

}  // namespace swarm::vm
