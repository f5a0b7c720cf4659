#pragma once
/// The audits of `ledger`: verify (the chain's headers, seals, links and stored data against each other),
/// replay (re-execution from genesis in a fresh state, block by block against the headers and the stored
/// receipts and state), diff (where two nodes' chains part) and stats (sealers, turns, intervals, load).
///
/// Every audit reads through a ChainSource and stops at the first divergence it finds, naming the block and,
/// when the divergence is a transaction's, its index. A source that cannot be read at all is an Error; data
/// that is there but wrong (does not decode, does not hash to its key, breaks a rule) is a Finding.
/// Deterministic; not thread-safe per source.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "chain/block/genesis.hpp"
#include "chain/ledger/source.hpp"
#include "vm/base/result.hpp"
#include "vm/native/registry.hpp"

namespace swarm::chain::ledger {

/// One divergence: where, which rule, and what was expected against what was found.
struct Finding {
    uint64_t block_number = 0;
    /// The canonical hash at block_number (zero when even that could not be read).
    Hash block_hash;
    /// The transaction's index in the block, for a transaction-level divergence.
    std::optional<size_t> tx_index;
    /// The transaction's hash when tx_index is set.
    std::optional<Hash> tx_hash;
    /// Short rule name: "seal", "parent link", "receipts root", "receipt", "state root", ...
    std::string check;
    /// One readable sentence.
    std::string message;
    std::string expected;
    std::string actual;
};

/// "block 12 (0xab..) tx 2: receipt: ... expected X, actual Y".
std::string to_string(const Finding& f);

/// The outcome of verify or replay.
struct AuditReport {
    /// Blocks checked (genesis included) and transactions in them.
    uint64_t blocks = 0;
    uint64_t transactions = 0;
    /// Wall time of the audit (reporting only; never on chain).
    double seconds = 0;
    /// The first divergence, if any.
    std::optional<Finding> finding;

    bool ok() const noexcept { return !finding.has_value(); }
};

/// Called after each block with (blocks done, blocks in total).
using Progress = std::function<void(uint64_t done, uint64_t total)>;

/// The genesis state of `genesis`, native contracts included when the build has them. Fails when a native
/// entry cannot be instantiated.
Result<State> build_genesis_state(const Genesis& genesis);

/// The native contract registry every audit and call uses (the token, and the task tree when built); built
/// once, then read-only. Never null.
const vm::native::NativeRegistry* default_natives();

/// Verifies the canonical chain of `source` against `genesis`: the genesis hash; per block, the stored data
/// decodes and hashes to its key, the parent link, Clique (EIP-225) header rules, seal, signer, recents,
/// difficulty and timestamp (clique::verify_header), the transactions root of the body (naming the
/// transaction whose lookup entry no longer matches), the tx-lookup entries, the stored receipts against the
/// receipts root, logs bloom and gas used of the header; finally the persisted head state against the head's
/// state root. Fails (Error) only when the source cannot be read.
Result<AuditReport> verify_chain(ChainSource& source, const Genesis& genesis, const Progress& progress = {});

/// Options of replay_chain.
struct ReplayOptions {
    /// Blocks below this number are executed but not compared (their results are trusted). Default 1.
    uint64_t from = 1;
    /// Native contracts for execution; null means what block_env() gives, as the node's import uses.
    const vm::native::NativeRegistry* natives = nullptr;
};

/// Re-executes every canonical block from the genesis state of `genesis` and compares, per block: each
/// transaction's validity, each receipt with the stored one, gas used, receipts root, logs bloom and state
/// root with the header; at the end the replayed state with the persisted head state (naming the account and
/// slot). Stops at the first divergence. Fails (Error) only when the source cannot be read or the genesis
/// does not match the stored genesis block.
Result<AuditReport> replay_chain(ChainSource& source, const Genesis& genesis, const ReplayOptions& options = {},
                                 const Progress& progress = {});

/// Where two chains part.
struct DiffReport {
    uint64_t head_a = 0;
    uint64_t head_b = 0;
    /// The highest block number with the same canonical hash on both; nullopt when even genesis differs.
    std::optional<uint64_t> common;
    /// The first block after `common` on each side, when both have one.
    std::optional<Hash> first_a;
    std::optional<Hash> first_b;
    std::optional<Address> sealer_a;
    std::optional<Address> sealer_b;

    /// True when both chains are the same block for block up to the lower head (one may be longer).
    bool same_chain() const noexcept { return common && *common == std::min(head_a, head_b); }
    /// True when the heads are equal too.
    bool identical() const noexcept { return same_chain() && head_a == head_b; }
};

/// Compares the canonical hashes of two sources (binary search: hashes link, so equal at n means equal
/// below n).
Result<DiffReport> diff_chains(ChainSource& a, ChainSource& b);

/// Per-sealer counts.
struct SealerStats {
    uint64_t blocks = 0;
    uint64_t in_turn = 0;
};

/// Chain statistics over a block range.
struct ChainStats {
    uint64_t from = 0;
    uint64_t to = 0;
    uint64_t blocks = 0;
    uint64_t in_turn = 0;
    uint64_t transactions = 0;
    uint64_t max_transactions = 0;
    uint64_t gas_used = 0;
    /// Seconds between consecutive blocks: min, max, sum and a histogram (interval -> count).
    uint64_t interval_min = 0;
    uint64_t interval_max = 0;
    uint64_t interval_sum = 0;
    uint64_t intervals = 0;
    std::map<uint64_t, uint64_t> interval_histogram;
    std::map<Address, SealerStats> sealers;
    /// Stored blocks off the canonical chain (each a reorg or a lost race); nullopt when unknown (RPC).
    std::optional<uint64_t> side_blocks;
};

/// Statistics of the canonical blocks [from, to] (to clamped to the head; genesis has no sealer and is
/// skipped).
Result<ChainStats> chain_stats(ChainSource& source, uint64_t from, uint64_t to);

}  // namespace swarm::chain::ledger
