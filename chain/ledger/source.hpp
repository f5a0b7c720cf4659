#pragma once
/// Where the ledger reads a chain from: a node's data directory (LevelDB, opened read-only through
/// ChainStore's snapshot copy, so a running node keeps its lock) or a node's JSON-RPC endpoint. Both give the
/// same data model (chain/block's Header, Block, Receipt), so every command and audit works on either.
///
/// Errors: source failures (unreadable store, RPC unreachable, malformed answers) are swarm::Error values
/// naming the problem; "not there" is an empty optional, never an error.
/// Thread safety: a source is used by one thread at a time.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "chain/block/block.hpp"
#include "chain/block/genesis.hpp"
#include "chain/state/state.hpp"
#include "chain/storage/chain_store.hpp"
#include "vm/base/result.hpp"
#include "vm/native/registry.hpp"

namespace swarm::chain::ledger {

/// Account fields at the head.
struct AccountInfo {
    uint64_t nonce = 0;
    uint256 balance;
    bytes code;
};

/// What a read-only message call (eth_call semantics) returned.
struct CallResult {
    bool success = false;
    /// Return data, or revert data when !success.
    bytes output;
};

/// Read access to one node's chain (see the file comment).
class ChainSource {
  public:
    virtual ~ChainSource() = default;

    /// "datadir /path" or "rpc http://...", for messages.
    virtual std::string describe() const = 0;
    /// The head block's number.
    virtual Result<uint64_t> head_number() = 0;
    /// The canonical hash at `number`; nullopt above the head.
    virtual Result<std::optional<Hash>> canonical_hash(uint64_t number) = 0;
    /// A block by hash (canonical or, for a datadir, side branch); nullopt when unknown.
    virtual Result<std::optional<Block>> block_by_hash(const Hash& hash) = 0;
    /// The canonical block at `number`; nullopt above the head.
    virtual Result<std::optional<Block>> block_by_number(uint64_t number);
    /// The stored receipts of a block; nullopt when unknown.
    virtual Result<std::optional<std::vector<Receipt>>> receipts(const Block& block) = 0;
    /// Where a canonical transaction is; nullopt when unknown.
    virtual Result<std::optional<TxLocation>> tx_location(const Hash& tx_hash) = 0;
    /// Account fields at the head (zero for a missing account).
    virtual Result<AccountInfo> account(const Address& address) = 0;
    /// A storage slot at the head.
    virtual Result<uint256> storage(const Address& address, const uint256& slot) = 0;
    /// A call from the zero address on the head state, nothing written back.
    virtual Result<CallResult> call(const Address& to, const bytes& data) = 0;
    /// Blocks stored off the canonical chain (evidence of reorgs); nullopt when the source cannot tell.
    virtual Result<std::optional<uint64_t>> side_block_count() { return std::optional<uint64_t>{}; }
    /// The persisted head state, for a datadir; nullopt for a source that has none (RPC).
    virtual Result<std::optional<State>> head_state() { return std::optional<State>{}; }
};

/// A data directory, opened read-only.
class StoreSource final : public ChainSource {
  public:
    /// Opens `datadir` read-only (a snapshot copy). `natives` (may be null: native code then fails like the
    /// undefined opcode 0xEF) must outlive the source; it serves call(). Fails when there is no database or
    /// it cannot be copied or opened, or it holds no chain.
    static Result<std::unique_ptr<StoreSource>> open(const std::string& datadir,
                                                     const vm::native::NativeRegistry* natives);

    std::string describe() const override { return "datadir " + datadir_; }
    Result<uint64_t> head_number() override;
    Result<std::optional<Hash>> canonical_hash(uint64_t number) override;
    Result<std::optional<Block>> block_by_hash(const Hash& hash) override;
    Result<std::optional<std::vector<Receipt>>> receipts(const Block& block) override;
    Result<std::optional<TxLocation>> tx_location(const Hash& tx_hash) override;
    Result<AccountInfo> account(const Address& address) override;
    Result<uint256> storage(const Address& address, const uint256& slot) override;
    Result<CallResult> call(const Address& to, const bytes& data) override;
    Result<std::optional<uint64_t>> side_block_count() override;
    Result<std::optional<State>> head_state() override;

    /// The underlying store (read-only).
    const ChainStore& store() const noexcept { return *store_; }

  private:
    StoreSource() = default;
    Result<const State*> state();

    std::string datadir_;
    std::unique_ptr<ChainStore> store_;
    const vm::native::NativeRegistry* natives_ = nullptr;
    std::optional<State> state_;
    std::optional<Header> head_;
};

/// Opens a source from a command-line location: "http://..." or "https://..." is a JSON-RPC URL, anything
/// else a data directory.
Result<std::unique_ptr<ChainSource>> open_source(const std::string& location,
                                                 const vm::native::NativeRegistry* natives);

/// Reads and parses a genesis file.
Result<Genesis> load_genesis(const std::string& path);

/// The genesis file for a data directory when none is given: DIR/genesis.json, then DIR/../genesis.json.
/// nullopt when neither exists.
std::optional<std::string> default_genesis_path(const std::string& datadir);

}  // namespace swarm::chain::ledger
