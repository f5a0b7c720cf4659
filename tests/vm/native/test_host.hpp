#pragma once
/// An in-memory Host for native-contract tests: accounts in ordered maps, EIP-2929 warm sets, EIP-2200
/// original values, transient storage, logs, and call() that snapshots the world, transfers value and runs
/// the callee — a native contract through the registry, bytecode through `evm` when a test sets it.
/// A failed frame restores the snapshot (state, logs, warm sets), as a real host does.

#include <functional>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "vm/crypto/keccak.hpp"
#include "vm/evm/host.hpp"
#include "vm/native/execute.hpp"
#include "vm/native/registry.hpp"

namespace swarm::vm::native::testing {

struct TestAccount {
    uint256 balance;
    uint64_t nonce = 0;
    bytes code;
    std::map<uint256, uint256> storage;
};

struct TestLog {
    Address address;
    bytes data;
    std::vector<Hash> topics;
    friend bool operator==(const TestLog&, const TestLog&) = default;
};

/// Runs bytecode for the host (vm::execute in tests that link the interpreter).
using EvmRunner = std::function<ExecResult(Host&, const Message&, bytes_view)>;

class TestHost final : public Host {
  public:
    explicit TestHost(const NativeRegistry& registry) : registry_(registry) {}

    // ---- world set-up ---------------------------------------------------------------------------------
    std::map<Address, TestAccount> accounts;
    TxContext tx;
    EvmRunner evm;

    TestAccount& account(const Address& a) { return accounts[a]; }
    void set_code(const Address& a, bytes code) { accounts[a].code = std::move(code); }
    void set_storage_raw(const Address& a, const uint256& k, const uint256& v) {
        if (v)
            accounts[a].storage[k] = v;
        else
            accounts[a].storage.erase(k);
    }
    uint256 storage_raw(const Address& a, const uint256& k) const {
        const auto it = accounts.find(a);
        if (it == accounts.end()) return {};
        const auto s = it->second.storage.find(k);
        return s == it->second.storage.end() ? uint256{} : s->second;
    }
    const std::vector<TestLog>& logs() const { return world_.logs; }
    void clear_logs() { world_.logs.clear(); }

    /// Starts a transaction: warm sets and transient storage reset, original values captured,
    /// sender and recipient warm (EIP-2929).
    void begin_transaction(const Address& from, const Address& to) {
        world_.warm_accounts.clear();
        world_.warm_slots.clear();
        world_.transient.clear();
        original_.clear();
        for (const auto& [addr, acc] : accounts)
            for (const auto& [k, v] : acc.storage) original_[{addr, k}] = v;
        world_.warm_accounts.insert(from);
        world_.warm_accounts.insert(to);
        tx.origin = from;
    }

    /// A transaction-like top-level call (depth 0) with fresh warm sets.
    ExecResult transact(const Address& from, const Address& to, bytes_view input, const uint256& value = {},
                        int64_t gas = 1'000'000, bool is_static = false) {
        begin_transaction(from, to);
        Message m;
        m.kind = CallKind::call;
        m.is_static = is_static;
        m.depth = 0;
        m.gas = gas;
        m.recipient = to;
        m.code_address = to;
        m.sender = from;
        m.input = input;
        m.value = value;
        return call(m);
    }

    // ---- Host ---------------------------------------------------------------------------------------------
    bool account_exists(const Address& addr) const noexcept override { return accounts.contains(addr); }
    uint256 get_storage(const Address& addr, const uint256& key) const noexcept override {
        return storage_raw(addr, key);
    }
    StorageStatus set_storage(const Address& addr, const uint256& key, const uint256& value) noexcept override {
        const uint256 current = storage_raw(addr, key);
        const auto it = original_.find({addr, key});
        const uint256 original = it == original_.end() ? uint256{} : it->second;
        set_storage_raw(addr, key, value);
        // EIP-2200 classification.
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
        return value ? StorageStatus::assigned : StorageStatus::added_deleted;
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
        const auto it = accounts.find(addr);
        return it == accounts.end() ? Hash{} : keccak256(it->second.code);
    }
    size_t copy_code(const Address& addr, size_t offset, std::span<uint8_t> out) const noexcept override {
        const auto it = accounts.find(addr);
        if (it == accounts.end() || offset >= it->second.code.size()) return 0;
        const size_t n = std::min(out.size(), it->second.code.size() - offset);
        std::copy_n(it->second.code.begin() + static_cast<std::ptrdiff_t>(offset), n, out.begin());
        return n;
    }
    bool selfdestruct(const Address&, const Address&) noexcept override { return false; }

    ExecResult call(const Message& msg) noexcept override {
        ++calls_;
        if (msg.kind == CallKind::create || msg.kind == CallKind::create2) {
            ExecResult r;
            r.status = StatusCode::internal_error;
            return r;
        }
        const auto saved_accounts = accounts;
        const World saved_world = world_;
        world_.warm_accounts.insert(msg.recipient);
        if (msg.kind == CallKind::call && msg.value) {
            auto& from = accounts[msg.sender];
            if (from.balance < msg.value) {
                ExecResult r;
                r.status = StatusCode::insufficient_balance;
                r.gas_left = msg.gas;
                return r;
            }
            from.balance -= msg.value;
            accounts[msg.recipient].balance += msg.value;
        }
        const auto it = accounts.find(msg.code_address);
        const bytes code = it == accounts.end() ? bytes{} : it->second.code;
        ExecResult r;
        if (const NativeContract* n = registry_.find_by_code(code)) {
            r = execute_native(*n, *this, msg);
        } else if (!code.empty() && evm) {
            r = evm(*this, msg, code);
        } else {
            r.status = StatusCode::success;
            r.gas_left = msg.gas;
        }
        if (r.status != StatusCode::success) {
            accounts = saved_accounts;
            world_ = saved_world;
        }
        return r;
    }
    const TxContext& get_tx_context() const noexcept override { return tx; }
    Hash get_block_hash(int64_t) const noexcept override { return {}; }
    void emit_log(const Address& addr, bytes_view data, std::span<const Hash> topics) noexcept override {
        world_.logs.push_back({addr, bytes(data), std::vector<Hash>(topics.begin(), topics.end())});
    }
    AccessStatus access_account(const Address& addr) noexcept override {
        return world_.warm_accounts.insert(addr).second ? AccessStatus::cold : AccessStatus::warm;
    }
    AccessStatus access_storage(const Address& addr, const uint256& key) noexcept override {
        return world_.warm_slots.insert({addr, key}).second ? AccessStatus::cold : AccessStatus::warm;
    }
    uint256 get_transient_storage(const Address& addr, const uint256& key) const noexcept override {
        const auto it = world_.transient.find({addr, key});
        return it == world_.transient.end() ? uint256{} : it->second;
    }
    void set_transient_storage(const Address& addr, const uint256& key, const uint256& value) noexcept override {
        world_.transient[{addr, key}] = value;
    }

    /// Number of call() invocations so far.
    int calls() const { return calls_; }

  private:
    struct World {
        std::set<Address> warm_accounts;
        std::set<std::pair<Address, uint256>> warm_slots;
        std::map<std::pair<Address, uint256>, uint256> transient;
        std::vector<TestLog> logs;
    };
    const NativeRegistry& registry_;
    World world_;
    std::map<std::pair<Address, uint256>, uint256> original_;
    int calls_ = 0;
};

/// An address with `n` in its last bytes.
inline Address addr(uint64_t n) {
    Address a;
    for (int i = 0; i < 8; ++i) a.bytes[19 - i] = static_cast<uint8_t>(n >> (8 * i));
    return a;
}

}  // namespace swarm::vm::native::testing
