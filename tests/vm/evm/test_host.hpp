#pragma once
/// A minimal in-memory Host for the interpreter's tests, benchmark and fuzzer. Nested calls and creates
/// run the interpreter recursively with whole-state snapshots (simple, not fast); precompiles are not
/// modelled (calls to accounts without code succeed with empty output).

#include <map>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "vm/crypto/keccak.hpp"
#include "vm/evm/host.hpp"
#include "vm/evm/vm.hpp"

namespace swarm::vm::test {

/// Hashers for the test host's lookups (test code: iteration order never matters here).
struct WordHasher {
    size_t operator()(const uint256& v) const noexcept {
        const uint64_t h = (v.w[0] ^ (v.w[1] * 0x9e3779b97f4a7c15ull) ^ (v.w[2] * 0xc2b2ae3d27d4eb4full) ^
                            (v.w[3] * 0x165667b19e3779f9ull)) *
                           0xff51afd7ed558ccdull;
        return static_cast<size_t>(h ^ (h >> 32));
    }
};

struct SlotKeyHasher {
    size_t operator()(const std::pair<Address, uint256>& k) const noexcept {
        return FixedBytesHasher{}(k.first) ^ WordHasher {}(k.second);
    }
};

using SlotKey = std::pair<Address, uint256>;

/// An owning copy of `v` (safe for empty views with a null data pointer, which bytes{v} is not).
inline bytes copy_bytes(bytes_view v) {
    return v.empty() ? bytes{} : bytes(v.data(), v.size());
}

struct StorageSlot {
    uint256 current;
    uint256 original;   ///< value at the start of the transaction (EIP-2200)
    bool warm = false;  ///< accessed in this transaction (EIP-2929)
};

struct TestAccount {
    uint256 balance;
    uint64_t nonce = 0;
    bytes code;
    std::unordered_map<uint256, StorageSlot, WordHasher> storage;
};

struct TestLog {
    Address address;
    bytes data;
    std::vector<Hash> topics;
};

/// A recorded host.call() request (the input is copied: the view points into the caller's memory).
struct RecordedCall {
    Message msg;
    bytes input;
};

class TestHost : public Host {
  public:
    std::unordered_map<Address, TestAccount, FixedBytesHasher> accounts;
    std::unordered_set<Address, FixedBytesHasher> warm_accounts;
    std::unordered_map<SlotKey, uint256, SlotKeyHasher> transient;
    std::map<int64_t, Hash> block_hashes;
    std::vector<TestLog> logs;
    std::vector<RecordedCall> calls;
    std::vector<std::pair<Address, Address>> selfdestructs;
    TxContext tx;

    /// When set, call() returns this instead of executing anything.
    bool use_canned_result = false;
    ExecResult canned_result;

    /// Starts a new "transaction": original storage values become the current ones and access lists
    /// and transient storage are cleared.
    void begin_transaction() {
        for (auto& [addr, acc] : accounts)
            for (auto& [key, slot] : acc.storage) {
                slot.original = slot.current;
                slot.warm = false;
            }
        warm_accounts.clear();
        transient.clear();
    }

    /// Marks a slot warm as an access list would (EIP-2930).
    void warm_slot(const Address& addr, const uint256& key) { accounts[addr].storage[key].warm = true; }

    void clear_warm_slots() {
        for (auto& [addr, acc] : accounts)
            for (auto& [key, slot] : acc.storage) slot.warm = false;
    }

    /// Rolls storage back to the original values and forgets access lists, transient storage and logs,
    /// so the same transaction can run again (the benchmark's reset between iterations).
    void reset_to_original() {
        for (auto& [addr, acc] : accounts)
            for (auto& [key, slot] : acc.storage) {
                slot.current = slot.original;
                slot.warm = false;
            }
        warm_accounts.clear();
        transient.clear();
        logs.clear();
        calls.clear();
    }

    bool account_exists(const Address& addr) const noexcept override {
        const auto it = accounts.find(addr);
        if (it == accounts.end()) return false;
        const TestAccount& a = it->second;
        return a.balance || a.nonce != 0 || !a.code.empty();
    }

    uint256 get_storage(const Address& addr, const uint256& key) const noexcept override {
        const auto it = accounts.find(addr);
        if (it == accounts.end()) return {};
        const auto s = it->second.storage.find(key);
        return s == it->second.storage.end() ? uint256{} : s->second.current;
    }

    StorageStatus set_storage(const Address& addr, const uint256& key, const uint256& value) noexcept override {
        StorageSlot& slot = accounts[addr].storage[key];
        const uint256 original = slot.original;
        const uint256 current = slot.current;
        slot.current = value;
        // EIP-2200 case analysis, in the terms of host.hpp.
        if (current == value) return StorageStatus::assigned;
        if (original == current) {
            if (!original) return StorageStatus::added;
            return value ? StorageStatus::modified : StorageStatus::deleted;
        }
        if (original) {
            if (!current) return value == original ? StorageStatus::deleted_restored : StorageStatus::deleted_added;
            if (!value) return StorageStatus::modified_deleted;
            if (value == original) return StorageStatus::modified_restored;
            return StorageStatus::assigned;
        }
        if (!value) return StorageStatus::added_deleted;
        return StorageStatus::assigned;
    }

    uint256 get_balance(const Address& addr) const noexcept override {
        const auto it = accounts.find(addr);
        return it == accounts.end() ? uint256{} : it->second.balance;
    }

    size_t get_code_size(const Address& addr) const noexcept override {
        const auto it = accounts.find(addr);
        return it == accounts.end() ? 0 : it->second.code.size();
    }

    Hash get_code_hash(const Address& addr) const noexcept override {
        if (!account_exists(addr)) return {};
        return swarm::keccak256(accounts.at(addr).code);
    }

    size_t copy_code(const Address& addr, size_t offset, std::span<uint8_t> out) const noexcept override {
        const auto it = accounts.find(addr);
        if (it == accounts.end()) return 0;
        const bytes& code = it->second.code;
        if (offset >= code.size()) return 0;
        const size_t n = std::min(out.size(), code.size() - offset);
        std::copy_n(code.data() + offset, n, out.data());
        return n;
    }

    bool selfdestruct(const Address& addr, const Address& beneficiary) noexcept override {
        selfdestructs.emplace_back(addr, beneficiary);
        const uint256 balance = accounts[addr].balance;
        accounts[addr].balance = 0;
        accounts[beneficiary].balance += balance;
        size_t n = 0;
        for (const auto& s : selfdestructs) n += s.first == addr ? 1 : 0;
        return n == 1;
    }

    ExecResult call(const Message& msg) noexcept override {
        calls.push_back(RecordedCall{msg, copy_bytes(msg.input)});
        calls.back().msg.input = calls.back().input;
        if (use_canned_result) return canned_result;
        return msg.kind == CallKind::create || msg.kind == CallKind::create2 ? run_create(msg) : run_call(msg);
    }

    const TxContext& get_tx_context() const noexcept override { return tx; }

    Hash get_block_hash(int64_t number) const noexcept override {
        const auto it = block_hashes.find(number);
        return it == block_hashes.end() ? Hash{} : it->second;
    }

    void emit_log(const Address& addr, bytes_view data, std::span<const Hash> topics) noexcept override {
        logs.push_back(TestLog{addr, copy_bytes(data), std::vector<Hash>(topics.begin(), topics.end())});
    }

    AccessStatus access_account(const Address& addr) noexcept override {
        return warm_accounts.insert(addr).second ? AccessStatus::cold : AccessStatus::warm;
    }

    AccessStatus access_storage(const Address& addr, const uint256& key) noexcept override {
        StorageSlot& slot = accounts[addr].storage[key];
        const bool was_warm = slot.warm;
        slot.warm = true;
        return was_warm ? AccessStatus::warm : AccessStatus::cold;
    }

    uint256 get_transient_storage(const Address& addr, const uint256& key) const noexcept override {
        const auto it = transient.find({addr, key});
        return it == transient.end() ? uint256{} : it->second;
    }

    void set_transient_storage(const Address& addr, const uint256& key, const uint256& value) noexcept override {
        transient[{addr, key}] = value;
    }

  private:
    struct Snapshot {
        std::unordered_map<Address, TestAccount, FixedBytesHasher> accounts;
        std::unordered_set<Address, FixedBytesHasher> warm_accounts;
        std::unordered_map<SlotKey, uint256, SlotKeyHasher> transient;
        size_t logs;
        size_t selfdestructs;
    };

    Snapshot snapshot() const {
        return Snapshot{accounts, warm_accounts, transient, logs.size(), selfdestructs.size()};
    }

    void restore(Snapshot&& s) {
        accounts = std::move(s.accounts);
        warm_accounts = std::move(s.warm_accounts);
        transient = std::move(s.transient);
        logs.resize(s.logs);
        selfdestructs.resize(s.selfdestructs);
    }

    ExecResult run_call(const Message& msg) {
        Snapshot snap = snapshot();
        if (msg.kind == CallKind::call && msg.value) {
            accounts[msg.sender].balance -= msg.value;
            accounts[msg.recipient].balance += msg.value;
        }
        const auto it = accounts.find(msg.code_address);
        const bytes code = it == accounts.end() ? bytes{} : it->second.code;
        ExecResult r = execute(*this, msg, code);
        if (r.status != StatusCode::success) restore(std::move(snap));
        return r;
    }

    /// Test-only address derivation: keccak256(sender ++ nonce or salt ++ kind), last 20 bytes.
    ExecResult run_create(const Message& msg) {
        TestAccount& creator = accounts[msg.sender];
        bytes preimage{msg.sender.view()};
        if (msg.kind == CallKind::create2) {
            preimage += msg.create2_salt.view();
            preimage += swarm::keccak256(msg.input).view();
        } else {
            for (int i = 0; i < 8; ++i) preimage.push_back(static_cast<uint8_t>(creator.nonce >> (56 - 8 * i)));
        }
        const Hash h = swarm::keccak256(preimage);
        const Address addr = Address::from_view(h.view());
        ++creator.nonce;
        warm_accounts.insert(addr);

        ExecResult fail;
        fail.status = StatusCode::address_collision;
        const auto existing = accounts.find(addr);
        if (existing != accounts.end() && (existing->second.nonce != 0 || !existing->second.code.empty())) return fail;

        Snapshot snap = snapshot();
        TestAccount& acc = accounts[addr];
        acc.nonce = 1;
        accounts[msg.sender].balance -= msg.value;
        accounts[addr].balance += msg.value;
        Message m = msg;
        m.recipient = addr;
        m.code_address = addr;
        m.input = {};  // initcode runs as code; its calldata is empty
        const bytes initcode = copy_bytes(msg.input);
        ExecResult r = execute(*this, m, initcode);
        if (r.status == StatusCode::success) {
            const int64_t deposit = static_cast<int64_t>(r.output.size()) * 200;
            if (r.output.size() > 24576 || (!r.output.empty() && r.output[0] == 0xef)) {
                r = ExecResult{};
                r.status = StatusCode::contract_validation_failure;
            } else if (r.gas_left < deposit) {
                r = ExecResult{};
                r.status = StatusCode::out_of_gas;
            } else {
                r.gas_left -= deposit;
                accounts[addr].code = r.output;
                r.output.clear();
                r.create_address = addr;
            }
        }
        if (r.status != StatusCode::success) restore(std::move(snap));
        return r;
    }
};

}  // namespace swarm::vm::test
