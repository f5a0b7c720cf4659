#pragma once
/// The world state during block execution: accounts with a journal, so that any call frame can be rolled
/// back (snapshot/revert), plus the transaction-scoped sets of Cancun: EIP-2929 warm accounts and slots,
/// EIP-1153 transient storage, EIP-161 touched accounts and EIP-6780 created/destructed accounts.
///
/// State is an in-memory cache over an optional StateReader (the committed state, e.g. a database). With no
/// reader everything lives in memory, which is what genesis construction and the state tests use.
/// Not thread-safe: one State per executing thread.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "chain/state/account.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/evm/host.hpp"

namespace swarm::chain {

/// Read-only access to committed state. Implementations must be deterministic and must not fail silently:
/// a storage layer that cannot read should stop the node before execution rather than return defaults.
class StateReader {
  public:
    /// Committed account fields.
    struct AccountData {
        uint64_t nonce = 0;
        uint256 balance;
        Hash code_hash = kEmptyCodeHash;
        /// True when the committed storage root is not the empty trie (EIP-7610 collision check).
        bool has_storage = false;
    };

    virtual ~StateReader() = default;
    /// The committed account, or nullopt when it does not exist.
    virtual std::optional<AccountData> read_account(const Address& addr) const noexcept = 0;
    /// The committed value of a slot, zero when unset.
    virtual uint256 read_storage(const Address& addr, const uint256& key) const noexcept = 0;
    /// The code with this hash; empty for kEmptyCodeHash. Never null.
    virtual std::shared_ptr<const bytes> read_code(const Hash& code_hash) const noexcept = 0;
};

/// A storage slot address: (account, key). Hashable for the warm set and transient storage.
struct SlotKey {
    Address addr;
    uint256 key;
    friend bool operator==(const SlotKey&, const SlotKey&) = default;
};

struct SlotKeyHasher {
    size_t operator()(const SlotKey& k) const noexcept {
        return FixedBytesHasher{}(k.addr) ^ static_cast<size_t>(k.key.w[0] * 0x9e3779b97f4a7c15ULL) ^
               static_cast<size_t>(k.key.w[3]);
    }
};

class State {
  public:
    /// `backing` may be null (purely in-memory state); when given it must outlive this State.
    explicit State(const StateReader* backing = nullptr) noexcept : backing_(backing) {}

    State(const State&) = default;
    State& operator=(const State&) = default;
    State(State&&) noexcept = default;
    State& operator=(State&&) noexcept = default;

    // --- Set-up, not journaled (genesis, test pre-state). ---------------------------------------------

    /// Inserts or replaces an account with the given fields and committed storage (zero values are
    /// dropped). Must not be called while a transaction is executing.
    void put_account(const Address& addr, uint64_t nonce, const uint256& balance, bytes code,
                     const std::map<uint256, uint256>& storage);

    // --- Queries. -------------------------------------------------------------------------------------

    /// The account, or null when it does not exist. The pointer stays valid until the account is
    /// deleted (revert of its creation or the end of a transaction).
    const Account* find(const Address& addr) const noexcept;
    /// The current value of a slot; zero for unset slots and for missing accounts.
    uint256 get_storage(const Address& addr, const uint256& key) const noexcept;
    /// True when the account has any non-zero storage (EIP-7610).
    bool has_storage(const Address& addr) const noexcept;
    /// EIP-1153 transient storage; zero when unset.
    uint256 get_transient(const Address& addr, const uint256& key) const noexcept;
    /// All accounts currently held in memory. With a backing store this is only the cached subset.
    const std::unordered_map<Address, Account, FixedBytesHasher>& accounts() const noexcept { return accounts_; }

    // --- Journaled mutations. Each is undone by revert() to an earlier checkpoint. ----------------------

    /// The account, created empty (and journaled) when missing. Marks it touched (EIP-161).
    Account& touch(const Address& addr);
    /// Adds to the balance (wrapping is impossible in practice: total supply fits in 256 bits). Touches.
    void add_balance(const Address& addr, const uint256& amount);
    /// Subtracts from the balance. Returns false and changes nothing when the balance is too low.
    [[nodiscard]] bool sub_balance(const Address& addr, const uint256& amount);
    /// Sets the nonce. Touches.
    void set_nonce(const Address& addr, uint64_t nonce);
    /// Sets the code of an account that has none (contract creation). Touches.
    void set_code(const Address& addr, bytes code);
    /// Writes a slot and classifies the write for SSTORE gas (EIP-2200/EIP-3529 via vm::StorageStatus).
    /// The account must exist.
    vm::StorageStatus set_storage(const Address& addr, const uint256& key, const uint256& value);
    /// EIP-1153 TSTORE.
    void set_transient(const Address& addr, const uint256& key, const uint256& value);
    /// Marks the account as created in this transaction (EIP-6780). The account must exist.
    void mark_created(const Address& addr);
    /// Marks a same-transaction-created account for deletion at the end of the transaction. Returns true
    /// the first time. The account must exist.
    bool mark_destructed(const Address& addr);
    /// EIP-2929: marks the account warm; returns its status before the call.
    vm::AccessStatus access_account(const Address& addr);
    /// EIP-2929: marks the slot warm; returns its status before the call.
    vm::AccessStatus access_storage(const Address& addr, const uint256& key);

    // --- Checkpoints. ---------------------------------------------------------------------------------

    /// An opaque checkpoint for revert().
    size_t checkpoint() const noexcept { return journal_.size(); }
    /// Undoes every journaled change made after `checkpoint`.
    void revert(size_t checkpoint) noexcept;

    /// Ends the transaction: deletes destructed accounts and touched empty accounts (EIP-161, EIP-6780),
    /// makes current storage values the new originals, clears warm sets and transient storage, and forgets
    /// the journal (so no earlier checkpoint stays valid).
    void finalize_transaction();

  private:
    enum class Change : uint8_t {
        kCreated,  ///< the account did not exist
        kTouched,
        kBalance,
        kNonce,
        kCode,
        kStorage,
        kTransient,
        kCreatedFlag,
        kDestructed,
        kWarmAccount,
        kWarmSlot,
    };
    struct JournalEntry {
        Change change;
        Address addr;
        uint256 key;
        uint256 prev;  ///< balance, slot value or transient value before the change
        uint64_t prev_nonce = 0;
    };

    Account* find_mut(const Address& addr) const noexcept;
    StorageSlot& load_slot(Account& acc, const Address& addr, const uint256& key) const noexcept;
    Account& must_get(const Address& addr) noexcept;

    const StateReader* backing_ = nullptr;
    /// Mutable: lookups fill the cache from the backing store.
    mutable std::unordered_map<Address, Account, FixedBytesHasher> accounts_;
    /// Addresses known not to exist (deleted here, or missing in the backing store); never re-read.
    mutable std::unordered_set<Address, FixedBytesHasher> absent_;
    std::unordered_set<Address, FixedBytesHasher> warm_accounts_;
    std::unordered_set<SlotKey, SlotKeyHasher> warm_slots_;
    std::unordered_map<SlotKey, uint256, SlotKeyHasher> transient_;
    std::vector<JournalEntry> journal_;
};

}  // namespace swarm::chain
