#pragma once
/// The chain as one node holds it: every imported block is checked against its parent with Clique
/// (EIP-225), executed on a copy of its parent's post-state, compared with its header's roots, stored in one
/// atomic batch, and the head follows the EIP-3436 fork choice, reorganizing when a side branch wins.
///
/// Memory: without a store every imported block stays in memory; with one, only the kMemoryWindow blocks below
/// the head do (older ones are read from the store). Post-states are kept for the head and the state_window()
/// blocks below it, so a side branch can be executed when it forks at most that deep. On open() with a store, the head,
/// its state and the 256 canonical blocks below it are loaded back (no re-execution). Signer votes are not supported
/// (see clique.hpp).
///
/// Thread safety: every public method may be called from any thread; one internal mutex guards the chain, and
/// import_block/build_block hold it only around their bookkeeping, not while executing transactions (published
/// states are immutable), so readers are not stalled by a large block. A block built by build_block() is not
/// executed again when it is imported. on_new_head callbacks run on the importing thread after the mutex is
/// released (they may call back in).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "chain/block/block.hpp"
#include "chain/block/execute.hpp"
#include "chain/block/genesis.hpp"
#include "chain/consensus/clique.hpp"
#include "chain/consensus/fork_choice.hpp"
#include "chain/state/state.hpp"
#include "chain/storage/chain_store.hpp"
#include "vm/base/result.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::chain {

/// Why a block was not imported.
enum class [[nodiscard]] ImportError : uint8_t{
    kUnknownParent,     ///< the parent is not known (sync it first)
    kBadNumber,         ///< number != parent + 1
    kBadSeal,           ///< missing or unrecoverable seal
    kNotASigner,        ///< sealed by an address outside the signer set
    kSignedRecently,    ///< the sealer sealed one of the last floor(N/2) blocks of its branch
    kBadDifficulty,     ///< difficulty not 1/2 or not matching the sealer's turn
    kBadTimestamp,      ///< before parent + period
    kBadExtraData,      ///< vanity/seal/checkpoint layout
    kBadHeader,         ///< another header field (mix hash, ommers, votes, base fee, Cancun fields)
    kBadGas,            ///< gas limit drift, gas used above limit, or gas used differing from execution
    kBadTxRoot,         ///< transactions root mismatch
    kInvalidTx,         ///< a transaction cannot be included (see tx_index)
    kBadStateRoot,      ///< state root mismatch
    kBadReceiptsRoot,   ///< receipts root mismatch
    kBadLogsBloom,      ///< logs bloom mismatch
    kStateUnavailable,  ///< the parent's state was pruned (a fork deeper than state_window())
    kStorage,           ///< the database failed; the block is not imported
};

/// A short English name ("bad seal", "signed recently", ...).
std::string_view to_string(ImportError e) noexcept;

/// An import failure with its details.
struct ImportFailure {
    ImportError error;
    /// The consensus rule, for header failures.
    std::optional<clique::ConsensusError> consensus;
    /// The execution failure, for body failures (includes the transaction index).
    std::optional<BlockFailure> execution;
    std::optional<StorageError> storage;
    /// The index of the offending transaction (kInvalidTx).
    std::optional<size_t> tx_index;
};

/// "invalid transaction at index 2: nonce too high", "not a signer", ...
std::string to_string(const ImportFailure& f);

/// The kind of successful import.
enum class ImportStatus : uint8_t {
    kNewHead,       ///< the block extends the head and is the new head
    kReorg,         ///< the block heads a side branch that won the fork choice: the head moved across branches
    kSideChain,     ///< valid and stored, but the head stays
    kAlreadyKnown,  ///< imported before; nothing changed
};

/// What an import did.
struct ImportResult {
    ImportStatus status = ImportStatus::kAlreadyKnown;
    Hash old_head;
    Hash new_head;
    /// For kReorg: the blocks that left the canonical chain, highest first.
    std::vector<Hash> removed;
};

/// Why build_block() could not produce a block.
enum class [[nodiscard]] BuildError : uint8_t{
    kNotASigner,      ///< the key is not in the signer set
    kSignedRecently,  ///< the key sealed one of the last floor(N/2) blocks: wait
    kBadTimestamp,    ///< timestamp < head + period
    kSealFailed,      ///< signing failed (practically unreachable)
    kStateUnavailable,
};
/// A short English name.
std::string_view to_string(BuildError e) noexcept;

/// Where a canonical transaction is.
struct TxLookup {
    Hash block_hash;
    uint64_t block_number = 0;
    uint64_t index = 0;
};

/// One node's chain (see the file comment).
class Blockchain {
  public:
    /// Post-states kept below the head: a full copy each, so memory grows with the window times the state
    /// (a task tree holding thousands of reports). Clique's recents rule (EIP-225) stops a minority of k of N
    /// signers after k blocks, so a competing branch is at most N / 2 blocks long; the window is twice the
    /// signer count, and at least 32 (state_window()).
    static constexpr uint64_t kStateWindow = 32;
    /// The post-state window of this chain: max(kStateWindow, 2 * signers).
    uint64_t state_window() const noexcept;
    /// With a store, blocks (bodies, receipts, lookups) are held in memory only this far below the head; older
    /// ones are read back from the store on demand. Covers BLOCKHASH's 256 ancestors and the state window.
    static constexpr uint64_t kMemoryWindow = 512;

    /// Opens the chain of `genesis`. With a store that holds a chain, resumes at its head (the stored genesis
    /// must match: else an Error); with an empty store, writes the genesis block. `store` may be null
    /// (memory only); when given it must outlive the Blockchain.
    static Result<std::unique_ptr<Blockchain>> open(const Genesis& genesis, ChainStore* store = nullptr);

    /// Imports one block (see the header comment). On failure nothing changes.
    Result<ImportResult, ImportFailure> import_block(const Block& block);

    /// Builds and seals a block on top of the head: candidates are applied in the order given, invalid ones
    /// skipped; difficulty by the signer's turn; extra data with the signer list at checkpoints. The block is
    /// not imported (pass it to import_block and gossip it).
    Result<Block, BuildError> build_block(const std::vector<Transaction>& candidates, uint64_t timestamp,
                                          const PrivateKey& signer);

    /// The head block's header (a copy).
    Header head() const;
    /// The head block (a copy).
    Block head_block() const;
    /// The genesis block hash (for the gossip handshake).
    Hash genesis_hash() const;
    /// The chain configuration from genesis (immutable).
    const ChainConfig& config() const noexcept { return genesis_.config; }
    /// The fixed signer set (immutable).
    const clique::SignerSet& signers() const noexcept { return signers_; }

    /// The canonical block at `number`, from memory or the store.
    std::optional<Block> block_by_number(uint64_t number) const;
    /// Any known block (canonical or side) by hash.
    std::optional<Block> block_by_hash(const Hash& hash) const;
    /// True when block_by_hash would find the block.
    bool has_block(const Hash& hash) const;
    /// Up to `count` consecutive canonical blocks from `from` (fewer past the head).
    std::vector<Block> blocks_by_range(uint64_t from, uint64_t count) const;
    /// The receipts of a known block.
    std::optional<std::vector<Receipt>> receipts(const Hash& block_hash) const;
    /// The total difficulty of a known block.
    std::optional<uint256> total_difficulty(const Hash& block_hash) const;
    /// Where a canonical transaction is.
    std::optional<TxLookup> tx_lookup(const Hash& tx_hash) const;
    /// The sealer of a known block (nullopt for genesis or unknown).
    std::optional<Address> sealer(const Hash& block_hash) const;

    /// The head's post-state, shared and immutable (a copy can execute eth_call). Never null.
    std::shared_ptr<const State> head_state() const;
    /// Account fields at the head (zero / empty for a missing account).
    uint256 balance(const Address& a) const;
    uint64_t nonce(const Address& a) const;
    bytes code(const Address& a) const;
    uint256 storage(const Address& a, const uint256& slot) const;

    /// Registers a callback for every head change: (new head, blocks removed from the canonical chain,
    /// highest first; empty unless a reorg). Not removable.
    void on_new_head(std::function<void(const Block&, const std::vector<Block>& removed)> callback);

  private:
    struct Entry {
        Block block;
        Hash hash;
        std::vector<Receipt> receipts;
        uint256 total_difficulty;
        std::optional<Address> sealer;
        /// Null when pruned or not loaded.
        std::shared_ptr<const State> state;
    };

    Blockchain(const Genesis& genesis, ChainStore* store);
    const Entry* find(const Hash& hash) const;
    std::vector<Address> recent_sealers(const Entry& parent) const;
    clique::ForkCandidate candidate(const Entry& e) const;
    void prune_states();

    /// The execution of the last block build_block() produced, for its import.
    struct BuiltBlock {
        Hash hash;
        std::shared_ptr<State> state;
        std::vector<Receipt> receipts;
    };

    Genesis genesis_;
    clique::SignerSet signers_;
    ChainStore* store_;
    Hash genesis_hash_;

    mutable std::mutex mutex_;
    std::map<Hash, Entry> entries_;
    std::map<uint64_t, Hash> canonical_;
    std::unordered_map<Hash, TxLookup, FixedBytesHasher> tx_index_;
    Hash head_;
    std::optional<BuiltBlock> built_;
    std::vector<std::function<void(const Block&, const std::vector<Block>&)>> callbacks_;
};

}  // namespace swarm::chain
