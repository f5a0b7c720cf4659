// Memory growth and the instructions that read the environment, copy data, hash, log or self-destruct.
#include <algorithm>
#include <span>

#include "vm/crypto/keccak.hpp"
#include "vm/evm/instructions.hpp"

namespace swarm::vm {

int64_t grow_memory(ExecutionState& st, int64_t gas_left, uint64_t new_size) noexcept {
    const uint64_t new_words = num_words(new_size);
    const uint64_t old_words = st.memory.size() / 32;
    gas_left -= memory_cost(new_words) - memory_cost(old_words);
    if (gas_left < 0) return gas_left;
    if (!st.memory.grow(new_words * 32)) return -1;
    return gas_left;
}

namespace {

/// Charges the per-word copy cost (Yellow Paper G_copy = 3) of `size` bytes; size is below 2^32.
inline bool charge_copy(int64_t& gas_left, uint64_t size, int64_t word_cost = gas::kCopyWordCost) noexcept {
    gas_left -= static_cast<int64_t>(num_words(size)) * word_cost;
    return gas_left >= 0;
}

/// EIP-2929: accessing a cold account adds 2500 to the warm cost charged as base gas.
inline bool charge_account_access(ExecutionState& st, int64_t& gas_left, const Address& addr) noexcept {
    if (st.host.access_account(addr) == AccessStatus::cold) {
        gas_left -= gas::kAdditionalColdAccountAccessCost;
        return gas_left >= 0;
    }
    return true;
}

constexpr OpResult oog(int64_t gas_left) noexcept {
    return {StatusCode::out_of_gas, gas_left};
}
constexpr OpResult ok(int64_t gas_left) noexcept {
    return {StatusCode::success, gas_left};
}

}  // namespace

OpResult op_keccak256(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const uint256 offset = top[0];
    const uint256 size = top[-1];
    if (!check_memory(st, gas_left, offset, size)) return oog(gas_left);
    if (!charge_copy(gas_left, size.w[0], gas::kKeccakWordCost)) return oog(gas_left);
    const bytes_view data =
        size ? bytes_view{st.memory.data() + offset.w[0], static_cast<size_t>(size.w[0])} : bytes_view{};
    top[-1] = to_word(keccak256(data));
    return ok(gas_left);
}

OpResult op_balance(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const Address addr = to_address(top[0]);
    if (!charge_account_access(st, gas_left, addr)) return oog(gas_left);
    top[0] = st.host.get_balance(addr);
    return ok(gas_left);
}

OpResult op_calldatacopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const uint256 mem_offset = top[0];
    const uint256 data_offset = top[-1];
    const uint256 size = top[-2];
    if (!check_memory(st, gas_left, mem_offset, size)) return oog(gas_left);
    if (!charge_copy(gas_left, size.w[0])) return oog(gas_left);
    if (size)
        copy_padded(st.memory.data() + mem_offset.w[0], static_cast<size_t>(size.w[0]), st.msg.input, data_offset);
    return ok(gas_left);
}

OpResult op_codecopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const uint256 mem_offset = top[0];
    const uint256 code_offset = top[-1];
    const uint256 size = top[-2];
    if (!check_memory(st, gas_left, mem_offset, size)) return oog(gas_left);
    if (!charge_copy(gas_left, size.w[0])) return oog(gas_left);
    if (size)
        copy_padded(st.memory.data() + mem_offset.w[0], static_cast<size_t>(size.w[0]), st.code.code(), code_offset);
    return ok(gas_left);
}

OpResult op_extcodesize(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const Address addr = to_address(top[0]);
    if (!charge_account_access(st, gas_left, addr)) return oog(gas_left);
    top[0] = uint256{static_cast<uint64_t>(st.host.get_code_size(addr))};
    return ok(gas_left);
}

OpResult op_extcodecopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const Address addr = to_address(top[0]);
    const uint256 mem_offset = top[-1];
    const uint256 code_offset = top[-2];
    const uint256 size = top[-3];
    if (!check_memory(st, gas_left, mem_offset, size)) return oog(gas_left);
    if (!charge_copy(gas_left, size.w[0])) return oog(gas_left);
    if (!charge_account_access(st, gas_left, addr)) return oog(gas_left);
    if (size) {
        uint8_t* dst = st.memory.data() + mem_offset.w[0];
        const size_t n = static_cast<size_t>(size.w[0]);
        const size_t src = code_offset.fits64() ? static_cast<size_t>(code_offset.w[0]) : SIZE_MAX;
        size_t copied = st.host.copy_code(addr, src, std::span<uint8_t>{dst, n});
        if (copied > n) copied = n;
        std::memset(dst + copied, 0, n - copied);
    }
    return ok(gas_left);
}

OpResult op_returndatacopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const uint256 mem_offset = top[0];
    const uint256 data_offset = top[-1];
    const uint256 size = top[-2];
    if (!check_memory(st, gas_left, mem_offset, size)) return oog(gas_left);
    // EIP-211: reading past the end of the return data is an exceptional halt, even for size 0.
    const uint64_t available = st.return_data.size();
    if (!data_offset.fits64() || data_offset.w[0] > available || size.w[0] > available - data_offset.w[0])
        return {StatusCode::invalid_memory_access, gas_left};
    if (!charge_copy(gas_left, size.w[0])) return oog(gas_left);
    if (size) std::memcpy(st.memory.data() + mem_offset.w[0], st.return_data.data() + data_offset.w[0], size.w[0]);
    return ok(gas_left);
}

OpResult op_extcodehash(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const Address addr = to_address(top[0]);
    if (!charge_account_access(st, gas_left, addr)) return oog(gas_left);
    top[0] = to_word(st.host.get_code_hash(addr));
    return ok(gas_left);
}

OpResult op_blockhash(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const int64_t current = st.host.get_tx_context().block_number;
    const uint256 number = top[0];
    // Only the 256 most recent complete blocks are available.
    const int64_t lower = current > 256 ? current - 256 : 0;
    const bool in_window =
        number.fits64() && number.w[0] < static_cast<uint64_t>(current) && number.w[0] >= static_cast<uint64_t>(lower);
    top[0] = in_window ? to_word(st.host.get_block_hash(static_cast<int64_t>(number.w[0]))) : uint256{};
    return ok(gas_left);
}

OpResult op_blobhash(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const auto& hashes = st.host.get_tx_context().blob_hashes;
    const uint256 index = top[0];
    // EIP-4844: an index past the transaction's blob hashes gives zero.
    top[0] =
        index.fits64() && index.w[0] < hashes.size() ? to_word(hashes[static_cast<size_t>(index.w[0])]) : uint256{};
    return ok(gas_left);
}

OpResult op_mcopy(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    const uint256 dst = top[0];
    const uint256 src = top[-1];
    const uint256 size = top[-2];
    // EIP-5656: memory expands to cover both the source and the destination.
    if (!check_memory(st, gas_left, std::max(dst, src), size)) return oog(gas_left);
    if (!charge_copy(gas_left, size.w[0])) return oog(gas_left);
    if (size) std::memmove(st.memory.data() + dst.w[0], st.memory.data() + src.w[0], size.w[0]);
    return ok(gas_left);
}

OpResult op_log(ExecutionState& st, uint256* top, int64_t gas_left, int num_topics) noexcept {
    if (st.msg.is_static) return {StatusCode::static_mode_violation, gas_left};
    const uint256 offset = top[0];
    const uint256 size = top[-1];
    if (!check_memory(st, gas_left, offset, size)) return oog(gas_left);
    if ((gas_left -= static_cast<int64_t>(size.w[0]) * gas::kLogDataCost) < 0) return oog(gas_left);
    Hash topics[4];
    for (int i = 0; i < num_topics; ++i) topics[i] = to_hash(top[-2 - i]);
    const bytes_view data =
        size ? bytes_view{st.memory.data() + offset.w[0], static_cast<size_t>(size.w[0])} : bytes_view{};
    st.host.emit_log(st.msg.recipient, data, std::span<const Hash>{topics, static_cast<size_t>(num_topics)});
    return ok(gas_left);
}

OpResult op_selfdestruct(ExecutionState& st, uint256* top, int64_t gas_left) noexcept {
    if (st.msg.is_static) return {StatusCode::static_mode_violation, gas_left};
    const Address beneficiary = to_address(top[0]);
    // EIP-2929: SELFDESTRUCT's base 5000 has no warm part, so a cold beneficiary adds the full 2600.
    if (st.host.access_account(beneficiary) == AccessStatus::cold) {
        if ((gas_left -= gas::kColdAccountAccessCost) < 0) return oog(gas_left);
    }
    // EIP-161: creating the beneficiary costs 25000 only when value is actually sent.
    if (st.host.get_balance(st.msg.recipient) && !st.host.account_exists(beneficiary)) {
        if ((gas_left -= gas::kNewAccountCost) < 0) return oog(gas_left);
    }
    // EIP-3529 removed the refund; EIP-6780 leaves it to the host what is deleted.
    (void)st.host.selfdestruct(st.msg.recipient, beneficiary);
    return ok(gas_left);
}

}  // namespace swarm::vm
