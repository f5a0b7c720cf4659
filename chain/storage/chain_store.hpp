#pragma once
/// The chain database: LevelDB with geth-like keys, one atomic write batch per imported block.
///
/// Keys (numbers are 8-byte big-endian, hashes 32 bytes, addresses 20 bytes):
///     'h' num hash  -> header RLP               'b' num hash -> body RLP         'r' num hash -> receipts RLP
///     't' num hash  -> total difficulty (RLP)   'H' hash     -> num              'c' num      -> canonical hash
///     'l' txhash    -> rlp([num, index])        "LastBlock"  -> head hash
///     'a' address   -> rlp([nonce, balance, code_hash])   's' address slot -> rlp(value)   'C' codehash -> code
/// The 'a'/'s' entries are the flat state of the head block (LastBlock): a restarted node reads them back and
/// resumes at its head without re-executing from genesis. Each commit() writes the block, its canonical and
/// tx-lookup changes, the state difference between the old and the new head and, last in the same batch,
/// LastBlock; LevelDB applies a batch atomically, so after a crash the store holds either the previous head
/// with its state or the new one with its state.
///
/// Read-only mode: LevelDB locks its directory, so a second process cannot open a running node's database.
/// open() with read_only copies the directory's files (all but LOCK) into a fresh temporary directory and
/// opens the copy; the copy is a consistent snapshot as of the moment of copying (LevelDB recovers a torn
/// write-ahead-log tail by dropping the incomplete record, which is the same as a crash just before that
/// batch). The copy is deleted when the store is destroyed. Writes on a read-only store fail with kReadOnly.
///
/// Thread safety: all methods may be called concurrently (LevelDB is internally synchronized); commit()
/// calls must be serialized by the caller (one writer, the Blockchain).

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "chain/block/block.hpp"
#include "chain/state/state.hpp"
#include "vm/base/result.hpp"

namespace leveldb {
class DB;
}

namespace swarm::chain {

/// Why a storage operation failed.
enum class [[nodiscard]] StorageError : uint8_t{
    kIo,          ///< LevelDB reported an I/O error, or the read-only copy could not be made
    kCorruption,  ///< LevelDB reported corruption, or a stored value does not decode
    kLocked,      ///< another process holds the database lock (open it read-only instead)
    kNotFound,    ///< open without create_if_missing and there is no database
    kReadOnly,    ///< a write on a store opened read-only
    kInvalid,     ///< a commit that contradicts itself (e.g. a canonical block without a state)
};

/// A short English description.
std::string_view to_string(StorageError e) noexcept;

/// Options for ChainStore::open().
struct StorageOptions {
    /// Open a snapshot copy, never write (see the header comment). Default false.
    bool read_only = false;
    /// Create an empty database when the directory has none. Ignored in read-only mode. Default true.
    bool create_if_missing = true;
    /// fsync every commit (durable across power loss, not only process crashes). Default true.
    bool sync = true;
};

/// Where a transaction sits in the canonical chain.
struct TxLocation {
    uint64_t block_number = 0;
    uint64_t index = 0;
    friend bool operator==(const TxLocation&, const TxLocation&) = default;
};

/// A change of the canonical chain that comes with a commit.
struct HeadUpdate {
    /// Canonical blocks that stop being canonical (old branch above the fork point), any order.
    std::vector<const Block*> removed;
    /// Blocks that become canonical, ascending by number, ending with the new head.
    std::vector<const Block*> added;
    /// The flat state currently persisted (the old head's post-state); null for the first commit.
    const State* old_state = nullptr;
    /// The new head's post-state (purely in memory). Must not be null.
    const State* new_state = nullptr;
};

/// One imported block and, when it moves the head, the canonical-chain change.
struct BlockCommit {
    const Block* block = nullptr;
    std::span<const Receipt> receipts;
    uint256 total_difficulty;
    std::optional<HeadUpdate> head;
};

/// The LevelDB-backed chain database (see the file comment).
class ChainStore {
  public:
    /// Opens (or creates) the database in directory `path`. Fails with kLocked when another process has it
    /// open for writing, kNotFound without create_if_missing, kIo/kCorruption on LevelDB failures. The
    /// returned store owns the LevelDB handle (and the read-only copy, if any).
    static Result<std::unique_ptr<ChainStore>, StorageError> open(const std::string& path,
                                                                  const StorageOptions& options = {});
    ~ChainStore();
    ChainStore(const ChainStore&) = delete;
    ChainStore& operator=(const ChainStore&) = delete;

    /// Writes one block (header, body, receipts, total difficulty, hash->number) and, when commit.head is
    /// set, the canonical entries, tx lookups, state difference and LastBlock, as one atomic batch.
    /// Fails with kReadOnly, kInvalid (null block, or a head update without new_state/added) or kIo.
    Result<void, StorageError> commit(const BlockCommit& commit);

    /// The head block hash (LastBlock), nullopt for an empty database.
    Result<std::optional<Hash>, StorageError> head_hash() const;
    /// The number of the block with this hash.
    Result<std::optional<uint64_t>, StorageError> block_number(const Hash& hash) const;
    /// The canonical block hash at `number`.
    Result<std::optional<Hash>, StorageError> canonical_hash(uint64_t number) const;
    /// Block data by hash (canonical or side); nullopt when unknown; kCorruption when a value does not decode.
    Result<std::optional<Header>, StorageError> read_header(const Hash& hash) const;
    Result<std::optional<Block>, StorageError> read_block(const Hash& hash) const;
    Result<std::optional<std::vector<Receipt>>, StorageError> read_receipts(const Hash& hash) const;
    Result<std::optional<uint256>, StorageError> total_difficulty(const Hash& hash) const;
    /// The canonical location of a transaction.
    Result<std::optional<TxLocation>, StorageError> tx_location(const Hash& tx_hash) const;
    /// The persisted flat state (of the head block) as a purely in-memory State.
    Result<State, StorageError> load_state() const;

    /// True when opened read-only.
    bool read_only() const noexcept { return read_only_; }

  private:
    ChainStore() = default;
    Result<std::optional<std::string>, StorageError> get(const std::string& key) const;

    std::unique_ptr<leveldb::DB> db_;
    bool read_only_ = false;
    bool sync_ = true;
    /// The temporary copy opened in read-only mode; removed in the destructor.
    std::string snapshot_dir_;
};

}  // namespace swarm::chain
