#pragma once
/// The transaction pool: signed transactions waiting for a block, grouped per sender and ordered by nonce.
///
/// A transaction is *pending* (executable) when it continues its sender's nonce sequence without a gap from the
/// sender's account nonce; the others are *queued* until the gap closes. pending() lists the executable set in an
/// order that depends only on the pool's contents, never on arrival order (sender address ascending, then nonce
/// ascending), so two nodes holding the same transactions build the same block and report the same digest().
///
/// Every public method is thread-safe (one internal mutex). The pool never calls back into its caller except
/// through the AccountSource passed to add()/reinject(), and only while that call runs.

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "chain/types/transaction.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::chain {

/// Why a transaction was not admitted.
enum class [[nodiscard]] MempoolError : uint8_t {
    kBadSignature,            ///< the signature is invalid or recovers no sender
    kWrongChainId,            ///< names another chain, or is an unprotected (pre-EIP-155) legacy transaction
    kInvalid,                 ///< fails a stateless check (intrinsic gas, fee order, EIP-3860, EIP-2681 ...)
    kNonceTooLow,             ///< nonce below the sender's account nonce (already used)
    kNonceGap,                ///< nonce too far ahead of the account nonce (>= max_nonce_gap)
    kGasAboveBlockLimit,      ///< gas limit above the block gas limit: it could never be included
    kOversized,               ///< canonical encoding larger than max_tx_bytes
    kReplacementUnderpriced,  ///< same sender and nonce, but fees not raised by replace_bump_percent on both fields
    kSenderLimit,             ///< the sender already has max_per_sender transactions in the pool
    kPoolFull,                ///< the pool holds max_total transactions (new transactions are rejected, see Mempool)
    kInsufficientFunds,       ///< balance below gas_limit * max_fee_per_gas + value (+ blob gas)
};

/// A short English description.
std::string_view to_string(MempoolError e) noexcept;

/// What add() did with an admissible transaction.
enum class AddOutcome : uint8_t {
    kAdded,         ///< a new (sender, nonce) entry
    kReplaced,      ///< replaced the entry with the same sender and nonce (fees raised enough)
    kAlreadyKnown,  ///< the exact transaction (same hash) is already in the pool; nothing changed
};

/// A short English description.
std::string_view to_string(AddOutcome o) noexcept;

/// The account fields the pool needs, as of the current head. Called with the pool's mutex held: an
/// implementation must not call back into the Mempool.
class AccountSource {
  public:
    virtual ~AccountSource() = default;
    /// The account nonce at the head (0 for a missing account).
    virtual uint64_t nonce(const Address& addr) const = 0;
    /// The balance at the head (0 for a missing account).
    virtual uint256 balance(const Address& addr) const = 0;
};

/// Limits and chain parameters; every field has a documented default.
struct MempoolConfig {
    /// Transactions must name this chain id (EIP-155 / typed transactions).
    uint64_t chain_id = 1;
    /// The block gas limit: a transaction asking for more could never be included.
    uint64_t block_gas_limit = 30'000'000;
    /// A nonce at or beyond account nonce + max_nonce_gap is rejected (bounds queued, non-executable entries).
    uint64_t max_nonce_gap = 64;
    /// Transactions per sender, pending and queued together.
    size_t max_per_sender = 64;
    /// Transactions in the whole pool: a few block periods of a 2,000 tx/s chain (about 5 MB when full).
    size_t max_total = 16384;
    /// Largest canonical encoding accepted (128 KiB, as geth's txMaxSize).
    size_t max_tx_bytes = 128 * 1024;
    /// A replacement must raise both max_fee_per_gas and max_priority_fee_per_gas by at least this percentage
    /// (and strictly, so a zero-priced transaction is replaced only by a priced one).
    uint64_t replace_bump_percent = 10;
};

/// See the file comment.
///
/// Pool-full policy (max_total held), deterministic in the pool's contents:
///   1. a transaction that would be queued (it leaves a nonce gap) is rejected with kPoolFull;
///   2. an executable newcomer evicts the queued transaction farthest ahead of its sender's account nonce
///      (ties: the highest sender address), which is the one least likely to be mined soon;
///   3. with nothing queued, it evicts the cheapest executable tail of another sender (its highest nonce, so
///      no gap opens) when the newcomer's priority fee is strictly higher (ties: the highest sender address);
///   4. otherwise kPoolFull. Replacements are always considered because they do not grow the pool.
/// Senders are recovered through SenderCache::global(), so block execution does not recover them again.
class Mempool {
  public:
    explicit Mempool(MempoolConfig config = {}) : config_(config) {}

    Mempool(const Mempool&) = delete;
    Mempool& operator=(const Mempool&) = delete;

    /// Recovers the sender and admits `tx`. Returns the outcome, or the first failed check in this order:
    /// oversized, wrong chain id, stateless validity, bad signature, gas above block limit, already known
    /// (an outcome, not an error), nonce too low, nonce gap, insufficient funds, replacement underpriced,
    /// sender limit, pool full. `accounts` is read under the pool's lock.
    Result<AddOutcome, MempoolError> add(const Transaction& tx, const AccountSource& accounts);

    /// As add(tx, accounts) with a sender the caller already recovered with recover_sender(tx) (the caller
    /// vouches for it: the signature is not checked again).
    Result<AddOutcome, MempoolError> add(const Transaction& tx, const Address& sender, const AccountSource& accounts);

    /// Up to `limit` executable transactions: senders in ascending address order, each sender's nonces
    /// ascending starting at its account nonce, stopping at the first gap. Independent of arrival order.
    std::vector<Transaction> pending(size_t limit = SIZE_MAX) const;

    /// Number of executable transactions (the size of pending() without a limit).
    size_t pending_count() const;

    /// The nonce after the sender's executable run (what eth_getTransactionCount "pending" answers), or nullopt
    /// when the pool holds no executable transaction of the sender. No signature recovery: O(run length).
    std::optional<uint64_t> pending_nonce(const Address& sender) const;

    /// Number of transactions held, pending and queued.
    size_t size() const;

    /// Number of transactions evicted to make room (policy steps 2 and 3) since construction.
    size_t evicted() const;

    /// keccak256 of the concatenated hashes of the executable transactions, sorted ascending: equal on two
    /// nodes exactly when their pending sets are equal (the lockstep clock compares it across nodes).
    Hash digest() const;

    /// True when a transaction with this hash is held.
    bool contains(const Hash& tx_hash) const;

    /// The held transaction with this hash, if any.
    std::optional<Transaction> get(const Hash& tx_hash) const;

    /// A block with these transactions became canonical: drops them and every held transaction of the same
    /// senders whose nonce is now used (lower than the included nonce + 1). Senders of transactions not held
    /// are recovered from their signatures; unrecoverable ones are skipped. Returns the number dropped.
    size_t remove_included(std::span<const Transaction> included);

    /// After a reorg: re-admits the transactions of blocks that left the canonical chain, checked against the
    /// new head's accounts like add(). Transactions that no longer fit (e.g. their nonce was used on the new
    /// branch) are silently skipped. Returns the number newly added.
    size_t reinject(std::span<const Transaction> txs, const AccountSource& accounts);

  private:
    struct Entry {
        Transaction tx;
        Hash hash;
    };
    struct SenderTxs {
        /// The account nonce seen at the last add or inclusion; entries below it are dropped.
        uint64_t account_nonce = 0;
        std::map<uint64_t, Entry> by_nonce;
    };
    struct HashRef {
        Address sender;
        uint64_t nonce = 0;
    };

    Result<AddOutcome, MempoolError> add_locked(const Transaction& tx, const Address& sender, const Hash& hash,
                                                const AccountSource& accounts);
    /// Drops entries of `sender` with a nonce below `nonce`; returns how many.
    size_t drop_below_locked(const Address& sender, uint64_t nonce);
    /// Makes room for an executable transaction paying `tip` (policy steps 2 and 3); false when nothing may go.
    bool evict_for_locked(const Address& sender, const uint256& tip);
    /// Removes the entry (sender, nonce), which must exist.
    void erase_locked(std::map<Address, SenderTxs>::iterator sit, uint64_t nonce);
    /// One past the last nonce of the sender's executable run.
    static uint64_t pending_end(const SenderTxs& s) noexcept;
    Result<void, MempoolError> check_stateless(const Transaction& tx, size_t encoded_size) const;
    template <class F>
    void for_each_pending_locked(F&& f) const;

    const MempoolConfig config_;
    mutable std::mutex mutex_;
    /// Ordered by address so pending() never depends on hash-table iteration order.
    std::map<Address, SenderTxs> senders_;
    std::unordered_map<Hash, HashRef, FixedBytesHasher> by_hash_;
    size_t total_ = 0;
    size_t evicted_ = 0;
};

}  // namespace swarm::chain
