#pragma once
/// A memo of recovered transaction senders, keyed by transaction hash.
///
/// Recovering a sender (secp256k1 public-key recovery) is the most expensive stateless step of admitting and
/// executing a transaction, and a node does it for the same transaction at least twice: when the mempool admits
/// it and when the block that includes it is executed. The transaction hash covers the signature, so
/// hash -> sender is a pure function and memoizing it cannot change any result: on a miss the sender is
/// recovered as before. Bounded memory: two generations of at most `capacity` entries each; when the current
/// generation is full the older one is dropped (recently recovered senders survive one more generation).
///
/// Thread-safe (one internal mutex held only for map operations, never during recovery).

#include <cstddef>
#include <mutex>
#include <optional>
#include <unordered_map>

#include "chain/types/transaction.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"

namespace swarm::chain {

class SenderCache {
  public:
    /// `capacity` entries per generation (default 65,536: about 30 seconds of a 2,000 tx/s chain).
    explicit SenderCache(size_t capacity = 65536) noexcept : capacity_(capacity == 0 ? 1 : capacity) {}

    SenderCache(const SenderCache&) = delete;
    SenderCache& operator=(const SenderCache&) = delete;

    /// The sender of `tx`, whose hash is `tx_hash` (= transaction_hash(tx), the caller vouches for it):
    /// from the memo, or recovered with recover_sender() and remembered. Failed recoveries are not remembered.
    Result<Address, TxError> recover(const Transaction& tx, const Hash& tx_hash);

    /// Remembers a sender the caller already recovered for the transaction with this hash.
    void remember(const Hash& tx_hash, const Address& sender);

    /// The remembered sender, if any.
    std::optional<Address> find(const Hash& tx_hash) const;

    /// Entries held (both generations).
    size_t size() const;

    /// The process-wide memo shared by the mempool and block execution.
    static SenderCache& global();

  private:
    void remember_locked(const Hash& tx_hash, const Address& sender);

    const size_t capacity_;
    mutable std::mutex mutex_;
    std::unordered_map<Hash, Address, FixedBytesHasher> current_;
    std::unordered_map<Hash, Address, FixedBytesHasher> previous_;
};

}  // namespace swarm::chain
