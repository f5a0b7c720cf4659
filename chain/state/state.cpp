#include "chain/state/state.hpp"

#include <cassert>
#include <utility>

#include "vm/crypto/keccak.hpp"

namespace swarm::chain {

void State::put_account(const Address& addr, uint64_t nonce, const uint256& balance, bytes code,
                        const std::map<uint256, uint256>& storage) {
    Account acc;
    acc.nonce = nonce;
    acc.balance = balance;
    acc.code_hash = code.empty() ? kEmptyCodeHash : keccak256(code);
    acc.code = std::make_shared<const bytes>(std::move(code));
    for (const auto& [key, value] : storage)
        if (value) acc.storage.emplace(key, StorageSlot{value, value});
    absent_.erase(addr);
    accounts_.insert_or_assign(addr, std::move(acc));
}

Account* State::find_mut(const Address& addr) const noexcept {
    if (auto it = accounts_.find(addr); it != accounts_.end()) return &it->second;
    if (backing_ == nullptr || absent_.contains(addr)) return nullptr;
    const auto data = backing_->read_account(addr);
    if (!data) {
        absent_.insert(addr);
        return nullptr;
    }
    Account acc;
    acc.nonce = data->nonce;
    acc.balance = data->balance;
    acc.code_hash = data->code_hash;
    acc.code = backing_->read_code(data->code_hash);
    acc.storage_in_backing = data->has_storage;
    return &accounts_.emplace(addr, std::move(acc)).first->second;
}

const Account* State::find(const Address& addr) const noexcept {
    return find_mut(addr);
}

StorageSlot& State::load_slot(Account& acc, const Address& addr, const uint256& key) const noexcept {
    uint256 committed;
    // Only a backed account looks the slot up first; an in-memory one goes straight to emplace's one search.
    if (acc.storage_in_backing && backing_ != nullptr && acc.storage.get(key) == nullptr)
        committed = backing_->read_storage(addr, key);
    return acc.storage.emplace(key, StorageSlot{committed, committed});
}

uint256 State::get_storage(const Address& addr, const uint256& key) const noexcept {
    Account* acc = find_mut(addr);
    if (acc == nullptr) return {};
    if (!acc->storage_in_backing) {
        // In-memory accounts: do not grow the cache with zero slots on reads.
        const auto it = acc->storage.find(key);
        return it == acc->storage.end() ? uint256{} : it->second.current;
    }
    return load_slot(*acc, addr, key).current;
}

bool State::has_storage(const Address& addr) const noexcept {
    const Account* acc = find_mut(addr);
    if (acc == nullptr) return false;
    if (acc->storage_in_backing) return true;
    for (const auto& [key, slot] : acc->storage)
        if (slot.current) return true;
    return false;
}

uint256 State::get_transient(const Address& addr, const uint256& key) const noexcept {
    const auto it = transient_.find(SlotKey{addr, key});
    return it == transient_.end() ? uint256{} : it->second;
}

Account& State::must_get(const Address& addr) noexcept {
    Account* acc = find_mut(addr);
    assert(acc != nullptr && "the account must exist");
    return *acc;
}

Account& State::touch(const Address& addr) {
    Account* acc = find_mut(addr);
    if (acc == nullptr) {
        acc = &accounts_.emplace(addr, Account{}).first->second;
        journal_.push_back({Change::kCreated, addr, {}, {}, 0});
    }
    if (!acc->touched) {
        acc->touched = true;
        journal_.push_back({Change::kTouched, addr, {}, {}, 0});
    }
    return *acc;
}

void State::add_balance(const Address& addr, const uint256& amount) {
    Account& acc = touch(addr);
    if (!amount) return;
    journal_.push_back({Change::kBalance, addr, {}, acc.balance, 0});
    acc.balance += amount;
}

bool State::sub_balance(const Address& addr, const uint256& amount) {
    Account* acc = find_mut(addr);
    if (acc == nullptr) return !amount;
    if (acc->balance < amount) return false;
    touch(addr);
    if (!amount) return true;
    journal_.push_back({Change::kBalance, addr, {}, acc->balance, 0});
    acc->balance -= amount;
    return true;
}

void State::set_nonce(const Address& addr, uint64_t nonce) {
    Account& acc = touch(addr);
    journal_.push_back({Change::kNonce, addr, {}, {}, acc.nonce});
    acc.nonce = nonce;
}

void State::set_code(const Address& addr, bytes code) {
    Account& acc = touch(addr);
    assert(acc.code->empty() && "code is only set on creation");
    journal_.push_back({Change::kCode, addr, {}, {}, 0});
    acc.code_hash = code.empty() ? kEmptyCodeHash : keccak256(code);
    acc.code = std::make_shared<const bytes>(std::move(code));
}

vm::StorageStatus State::set_storage(const Address& addr, const uint256& key, const uint256& value) {
    using vm::StorageStatus;
    Account& acc = must_get(addr);
    StorageSlot& slot = load_slot(acc, addr, key);
    const uint256 original = slot.original;
    const uint256 current = slot.current;
    if (current != value) {
        journal_.push_back({Change::kStorage, addr, key, current, 0});
        slot.current = value;
        if (acc.storage_memo) acc.storage_dirty.push_back(key);
        if (!acc.touched) touch(addr);
    }

    // EIP-2200 classification (see vm::StorageStatus).
    if (current == value) return StorageStatus::assigned;
    if (original == current) {
        if (!original) return StorageStatus::added;
        if (!value) return StorageStatus::deleted;
        return StorageStatus::modified;
    }
    if (original) {
        if (!current) return value == original ? StorageStatus::deleted_restored : StorageStatus::deleted_added;
        if (!value) return StorageStatus::modified_deleted;
        if (value == original) return StorageStatus::modified_restored;
        return StorageStatus::assigned;
    }
    return value ? StorageStatus::assigned : StorageStatus::added_deleted;
}

void State::set_transient(const Address& addr, const uint256& key, const uint256& value) {
    auto& v = transient_[SlotKey{addr, key}];
    journal_.push_back({Change::kTransient, addr, key, v, 0});
    v = value;
}

void State::mark_created(const Address& addr) {
    Account& acc = must_get(addr);
    if (acc.created) return;
    journal_.push_back({Change::kCreatedFlag, addr, {}, {}, 0});
    acc.created = true;
}

bool State::mark_destructed(const Address& addr) {
    Account& acc = must_get(addr);
    if (acc.destructed) return false;
    journal_.push_back({Change::kDestructed, addr, {}, {}, 0});
    acc.destructed = true;
    return true;
}

vm::AccessStatus State::access_account(const Address& addr) {
    if (!warm_accounts_.insert(addr).second) return vm::AccessStatus::warm;
    journal_.push_back({Change::kWarmAccount, addr, {}, {}, 0});
    return vm::AccessStatus::cold;
}

vm::AccessStatus State::access_storage(const Address& addr, const uint256& key) {
    if (!warm_slots_.insert(SlotKey{addr, key}).second) return vm::AccessStatus::warm;
    journal_.push_back({Change::kWarmSlot, addr, key, {}, 0});
    return vm::AccessStatus::cold;
}

void State::revert(size_t checkpoint) noexcept {
    while (journal_.size() > checkpoint) {
        const JournalEntry& e = journal_.back();
        switch (e.change) {
            case Change::kCreated:
                accounts_.erase(e.addr);
                break;
            case Change::kTouched:
                must_get(e.addr).touched = false;
                break;
            case Change::kBalance:
                must_get(e.addr).balance = e.prev;
                break;
            case Change::kNonce:
                must_get(e.addr).nonce = e.prev_nonce;
                break;
            case Change::kCode: {
                Account& acc = must_get(e.addr);
                acc.code = std::make_shared<const bytes>();
                acc.code_hash = kEmptyCodeHash;
                break;
            }
            case Change::kStorage: {
                Account& acc = must_get(e.addr);
                acc.storage[e.key].current = e.prev;
                if (acc.storage_memo) acc.storage_dirty.push_back(e.key);
                break;
            }
            case Change::kTransient:
                transient_[SlotKey{e.addr, e.key}] = e.prev;
                break;
            case Change::kCreatedFlag:
                must_get(e.addr).created = false;
                break;
            case Change::kDestructed:
                must_get(e.addr).destructed = false;
                break;
            case Change::kWarmAccount:
                warm_accounts_.erase(e.addr);
                break;
            case Change::kWarmSlot:
                warm_slots_.erase(SlotKey{e.addr, e.key});
                break;
        }
        journal_.pop_back();
    }
}

void State::finalize_transaction() {
    // Every account whose per-transaction flags or storage changed has a surviving journal entry.
    std::vector<Address> to_delete;
    for (const JournalEntry& e : journal_) {
        auto it = accounts_.find(e.addr);
        if (it == accounts_.end()) continue;
        Account& acc = it->second;
        switch (e.change) {
            case Change::kStorage: {
                StorageSlot& slot = acc.storage[e.key];
                slot.original = slot.current;
                break;
            }
            case Change::kTouched:
            case Change::kCreatedFlag:
            case Change::kDestructed:
                if (acc.destructed || (acc.touched && acc.is_empty())) to_delete.push_back(e.addr);
                break;
            default:
                break;
        }
    }
    for (const JournalEntry& e : journal_) {
        auto it = accounts_.find(e.addr);
        if (it == accounts_.end()) continue;
        it->second.created = false;
        it->second.destructed = false;
        it->second.touched = false;
    }
    for (const Address& addr : to_delete) {
        accounts_.erase(addr);
        if (backing_ != nullptr) absent_.insert(addr);
    }
    journal_.clear();
    warm_accounts_.clear();
    warm_slots_.clear();
    transient_.clear();
}

}  // namespace swarm::chain
