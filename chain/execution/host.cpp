#include "chain/execution/host.hpp"

#include <algorithm>
#include <cstring>

#include "vm/crypto/keccak.hpp"
#include "vm/evm/vm.hpp"
#include "vm/native/execute.hpp"
#include "vm/precompiles/precompiles.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

using vm::CallKind;
using vm::ExecResult;
using vm::Message;
using vm::StatusCode;

Address create_address(const Address& sender, uint64_t nonce) {
    rlp::Encoder enc;
    enc.begin_list().add_string(sender.view()).add_uint(nonce).end_list();
    const Hash h = keccak256(std::move(enc).finish());
    return Address::from_view(bytes_view{h.data() + 12, 20});
}

Address create2_address(const Address& sender, const Hash& salt, bytes_view initcode) {
    const Hash code_hash = keccak256(initcode);
    uint8_t buf[1 + 20 + 32 + 32];
    buf[0] = 0xff;
    std::memcpy(buf + 1, sender.data(), 20);
    std::memcpy(buf + 21, salt.data(), 32);
    std::memcpy(buf + 53, code_hash.data(), 32);
    const Hash h = keccak256(bytes_view{buf, sizeof(buf)});
    return Address::from_view(bytes_view{h.data() + 12, 20});
}

bool ExecutionHost::account_exists(const Address& addr) const noexcept {
    // EIP-161: an empty account counts as non-existent ("dead") for gas purposes.
    const Account* acc = state_.find(addr);
    return acc != nullptr && !acc->is_empty();
}

uint256 ExecutionHost::get_storage(const Address& addr, const uint256& key) const noexcept {
    return state_.get_storage(addr, key);
}

vm::StorageStatus ExecutionHost::set_storage(const Address& addr, const uint256& key, const uint256& value) noexcept {
    return state_.set_storage(addr, key, value);
}

uint256 ExecutionHost::get_balance(const Address& addr) const noexcept {
    const Account* acc = state_.find(addr);
    return acc == nullptr ? uint256{} : acc->balance;
}

size_t ExecutionHost::get_code_size(const Address& addr) const noexcept {
    const Account* acc = state_.find(addr);
    return acc == nullptr ? 0 : acc->code->size();
}

Hash ExecutionHost::get_code_hash(const Address& addr) const noexcept {
    // EIP-1052 with EIP-161: zero for non-existent and empty accounts.
    const Account* acc = state_.find(addr);
    if (acc == nullptr || acc->is_empty()) return {};
    return acc->code_hash;
}

size_t ExecutionHost::copy_code(const Address& addr, size_t offset, std::span<uint8_t> out) const noexcept {
    const Account* acc = state_.find(addr);
    if (acc == nullptr) return 0;
    const bytes& code = *acc->code;
    if (offset >= code.size()) return 0;
    const size_t n = std::min(out.size(), code.size() - offset);
    std::memcpy(out.data(), code.data() + offset, n);
    return n;
}

bool ExecutionHost::selfdestruct(const Address& addr, const Address& beneficiary) noexcept {
    const Account* acc = state_.find(addr);
    if (acc == nullptr) return false;
    const uint256 balance = acc->balance;
    const bool created = acc->created;
    // EIP-6780: the balance always moves to the beneficiary; only an account created in this same
    // transaction is deleted, and then a self-beneficiary burns its balance.
    if (!state_.sub_balance(addr, balance)) return false;
    state_.add_balance(beneficiary, balance);
    if (!created) return false;
    if (beneficiary == addr) {
        // The transfer to itself put the balance back; deletion burns it.
        if (!state_.sub_balance(addr, balance)) return false;
    }
    return state_.mark_destructed(addr);
}

Hash ExecutionHost::get_block_hash(int64_t number) const noexcept {
    if (block_hashes_ == nullptr) return {};
    // BLOCKHASH covers the 256 most recent complete blocks only.
    if (number < 0 || number >= tx_context_.block_number || number < tx_context_.block_number - 256) return {};
    return block_hashes_->block_hash(number);
}

void ExecutionHost::emit_log(const Address& addr, bytes_view data, std::span<const Hash> topics) noexcept {
    logs_.push_back(Log{addr, std::vector<Hash>(topics.begin(), topics.end()), bytes(data)});
}

vm::AccessStatus ExecutionHost::access_account(const Address& addr) noexcept {
    return state_.access_account(addr);
}

vm::AccessStatus ExecutionHost::access_storage(const Address& addr, const uint256& key) noexcept {
    return state_.access_storage(addr, key);
}

uint256 ExecutionHost::get_transient_storage(const Address& addr, const uint256& key) const noexcept {
    return state_.get_transient(addr, key);
}

void ExecutionHost::set_transient_storage(const Address& addr, const uint256& key, const uint256& value) noexcept {
    state_.set_transient(addr, key, value);
}

ExecResult ExecutionHost::call(const Message& msg) noexcept {
    if (msg.kind == CallKind::create || msg.kind == CallKind::create2) return create_frame(msg);
    return call_frame(msg);
}

ExecResult ExecutionHost::run_code(const Message& msg, bytes_view input) {
    if (vm::is_precompile(msg.code_address)) return vm::run_precompile(msg.code_address, input, msg.gas);
    const Account* acc = state_.find(msg.code_address);
    if (acc == nullptr || acc->code->empty()) return ExecResult{StatusCode::success, msg.gas, 0, {}, {}};
    // Keep the code alive for the whole frame, whatever happens to the account meanwhile.
    const std::shared_ptr<const bytes> code = acc->code;
    // Native contracts live in state as 0xEF00 marker code (undeployable since EIP-3541), so which native
    // contract sits where is covered by the state root and by replay.
    if (natives_ != nullptr) {
        if (const vm::native::NativeContract* native = natives_->find_by_code(*code)) {
            vm::Message native_msg = msg;
            native_msg.input = input;
            return vm::native::execute_native(*native, *this, native_msg);
        }
    }
    return vm::execute(*this, msg, *code);
}

ExecResult ExecutionHost::call_frame(const Message& msg) {
    const size_t checkpoint = state_.checkpoint();
    const size_t log_count = logs_.size();

    if (msg.kind == CallKind::call) {
        // EIP-161: a zero-value call to a non-existent account creates nothing and runs nothing.
        if (state_.find(msg.recipient) == nullptr && !msg.value && !vm::is_precompile(msg.code_address))
            return ExecResult{StatusCode::success, msg.gas, 0, {}, {}};
        if (!state_.sub_balance(msg.sender, msg.value))
            return ExecResult{StatusCode::insufficient_balance, msg.gas, 0, {}, {}};
        state_.add_balance(msg.recipient, msg.value);
    }

    ExecResult result = run_code(msg, msg.input);
    if (result.status != StatusCode::success) {
        state_.revert(checkpoint);
        logs_.resize(log_count);
        result.gas_refund = 0;
        if (result.status != StatusCode::revert) result.gas_left = 0;
    }
    return result;
}

ExecResult ExecutionHost::create_frame(const Message& msg) {
    // EIP-3860: the interpreter fails CREATE/CREATE2 with oversized initcode before calling the host; this
    // guard keeps a host caller from deploying one anyway, and changes nothing.
    if (msg.input.size() > kMaxInitcodeSize) return ExecResult{StatusCode::out_of_gas, 0, 0, {}, {}};
    const Account* sender = state_.find(msg.sender);
    if (sender == nullptr) return ExecResult{StatusCode::internal_error, 0, 0, {}, {}};
    uint64_t nonce = sender->nonce;
    if (msg.depth == 0) {
        // The transaction's own creation: the transition already bumped the sender's nonce.
        nonce -= 1;
    } else {
        // EIP-2681: the nonce never wraps; the failed CREATE keeps its gas.
        if (nonce == UINT64_MAX) return ExecResult{StatusCode::nonce_overflow, msg.gas, 0, {}, {}};
        state_.set_nonce(msg.sender, nonce + 1);
    }

    const Address addr = msg.kind == CallKind::create ? create_address(msg.sender, nonce)
                                                      : create2_address(msg.sender, msg.create2_salt, msg.input);
    // EIP-2929: the new address is warm even when the creation fails; this is outside the frame's checkpoint.
    (void)state_.access_account(addr);

    // EIP-684 and EIP-7610: creating over an account with a nonce, code or storage fails and burns the gas.
    if (const Account* existing = state_.find(addr);
        existing != nullptr && (existing->nonce != 0 || !existing->code->empty() || state_.has_storage(addr)))
        return ExecResult{StatusCode::address_collision, 0, 0, {}, {}};

    const size_t checkpoint = state_.checkpoint();
    const size_t log_count = logs_.size();
    state_.touch(addr);
    state_.mark_created(addr);
    // EIP-161: new contracts start at nonce 1.
    state_.set_nonce(addr, 1);
    if (!state_.sub_balance(msg.sender, msg.value)) {
        state_.revert(checkpoint);
        return ExecResult{StatusCode::insufficient_balance, msg.gas, 0, {}, {}};
    }
    state_.add_balance(addr, msg.value);

    Message frame = msg;
    frame.recipient = addr;
    frame.code_address = addr;
    frame.input = {};
    ExecResult result = vm::execute(*this, frame, msg.input);

    if (result.status == StatusCode::success) {
        const bytes& code = result.output;
        const int64_t deposit = static_cast<int64_t>(code.size()) * kCodeDepositGasPerByte;
        if (code.size() > kMaxCodeSize) {
            result.status = StatusCode::contract_validation_failure;  // EIP-170
        } else if (!code.empty() && code[0] == 0xef) {
            result.status = StatusCode::contract_validation_failure;  // EIP-3541
        } else if (result.gas_left < deposit) {
            result.status = StatusCode::out_of_gas;  // Homestead: failing the deposit fails the creation
        } else {
            result.gas_left -= deposit;
            state_.set_code(addr, bytes(code));
            result.output.clear();
            result.create_address = addr;
            return result;
        }
    }
    state_.revert(checkpoint);
    logs_.resize(log_count);
    result.gas_refund = 0;
    if (result.status != StatusCode::revert) {
        result.gas_left = 0;
        result.output.clear();
    }
    return result;
}

}  // namespace swarm::chain
