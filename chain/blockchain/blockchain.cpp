#include "chain/blockchain/blockchain.hpp"

#include <algorithm>

#include "chain/natives/natives.hpp"
#include "chain/state/state_root.hpp"

namespace swarm::chain {

std::string_view to_string(ImportError e) noexcept {
    switch (e) {
        case ImportError::kUnknownParent:
            return "unknown parent";
        case ImportError::kBadNumber:
            return "bad block number";
        case ImportError::kBadSeal:
            return "bad seal";
        case ImportError::kNotASigner:
            return "not a signer";
        case ImportError::kSignedRecently:
            return "signed recently";
        case ImportError::kBadDifficulty:
            return "bad difficulty";
        case ImportError::kBadTimestamp:
            return "bad timestamp";
        case ImportError::kBadExtraData:
            return "bad extra data";
        case ImportError::kBadHeader:
            return "bad header field";
        case ImportError::kBadGas:
            return "bad gas";
        case ImportError::kBadTxRoot:
            return "bad transactions root";
        case ImportError::kInvalidTx:
            return "invalid transaction";
        case ImportError::kBadStateRoot:
            return "bad state root";
        case ImportError::kBadReceiptsRoot:
            return "bad receipts root";
        case ImportError::kBadLogsBloom:
            return "bad logs bloom";
        case ImportError::kStateUnavailable:
            return "parent state unavailable";
        case ImportError::kStorage:
            return "storage failure";
    }
    return "unknown import error";
}

std::string to_string(const ImportFailure& f) {
    std::string s(to_string(f.error));
    if (f.consensus) s += std::string(" (") + std::string(clique::to_string(*f.consensus)) + ")";
    if (f.execution) s += " (" + to_string(*f.execution) + ")";
    if (f.storage) s += std::string(" (") + std::string(to_string(*f.storage)) + ")";
    return s;
}

std::string_view to_string(BuildError e) noexcept {
    switch (e) {
        case BuildError::kNotASigner:
            return "not a signer";
        case BuildError::kSignedRecently:
            return "signed recently";
        case BuildError::kBadTimestamp:
            return "timestamp before head + period";
        case BuildError::kSealFailed:
            return "sealing failed";
        case BuildError::kStateUnavailable:
            return "head state unavailable";
    }
    return "unknown build error";
}

namespace {

using clique::ConsensusError;

ImportError map_consensus(ConsensusError e) noexcept {
    switch (e) {
        case ConsensusError::kUnknownParent:
            return ImportError::kUnknownParent;
        case ConsensusError::kBadNumber:
            return ImportError::kBadNumber;
        case ConsensusError::kMissingSeal:
        case ConsensusError::kBadSeal:
            return ImportError::kBadSeal;
        case ConsensusError::kUnauthorizedSigner:
            return ImportError::kNotASigner;
        case ConsensusError::kRecentlySigned:
            return ImportError::kSignedRecently;
        case ConsensusError::kInvalidDifficulty:
        case ConsensusError::kWrongDifficulty:
            return ImportError::kBadDifficulty;
        case ConsensusError::kInvalidTimestamp:
            return ImportError::kBadTimestamp;
        case ConsensusError::kMissingVanity:
        case ConsensusError::kExtraSigners:
        case ConsensusError::kInvalidCheckpoint:
            return ImportError::kBadExtraData;
        case ConsensusError::kInvalidGasLimit:
        case ConsensusError::kGasUsedAboveLimit:
            return ImportError::kBadGas;
        case ConsensusError::kInvalidMixDigest:
        case ConsensusError::kInvalidOmmersHash:
        case ConsensusError::kInvalidVote:
        case ConsensusError::kInvalidBaseFee:
        case ConsensusError::kInvalidCancunFields:
            return ImportError::kBadHeader;
    }
    return ImportError::kBadHeader;
}

ImportError map_execution(BlockError e) noexcept {
    switch (e) {
        case BlockError::kBadTransactionsRoot:
            return ImportError::kBadTxRoot;
        case BlockError::kBadSignature:
        case BlockError::kInvalidTransaction:
        case BlockError::kTransactionRejected:
            return ImportError::kInvalidTx;
        case BlockError::kBadGasUsed:
        case BlockError::kBadBlobGasUsed:
            return ImportError::kBadGas;
        case BlockError::kBadReceiptsRoot:
            return ImportError::kBadReceiptsRoot;
        case BlockError::kBadLogsBloom:
            return ImportError::kBadLogsBloom;
        case BlockError::kBadStateRoot:
            return ImportError::kBadStateRoot;
    }
    return ImportError::kInvalidTx;
}

/// BLOCKHASH for the 256 ancestors of the block being executed, collected once per import.
class AncestorHashes final : public BlockHashSource {
  public:
    Hash block_hash(int64_t number) const noexcept override {
        auto it = hashes_.find(number);
        return it == hashes_.end() ? Hash{} : it->second;
    }
    void add(int64_t number, const Hash& h) { hashes_[number] = h; }

  private:
    std::map<int64_t, Hash> hashes_;
};

ImportFailure failure(ImportError e) {
    return ImportFailure{e, {}, {}, {}, {}};
}

}  // namespace

Blockchain::Blockchain(const Genesis& genesis, ChainStore* store)
    : genesis_(genesis), signers_(genesis.signers), store_(store) {}

Result<std::unique_ptr<Blockchain>> Blockchain::open(const Genesis& genesis, ChainStore* store) {
    std::unique_ptr<Blockchain> bc(new Blockchain(genesis, store));
    // The genesis state includes the native contracts of genesis.native (and registers their kinds).
    auto initial = natives::genesis_state_with_natives(genesis);
    if (!initial) return fail(initial.error());
    auto state = std::make_shared<State>(std::move(*initial));
    Block gblock = genesis_block(genesis, *state);
    bc->genesis_hash_ = gblock.hash();

    auto add_genesis = [&] {
        Entry e{gblock, bc->genesis_hash_, {}, gblock.header.difficulty, std::nullopt, state};
        bc->entries_.emplace(bc->genesis_hash_, std::move(e));
        bc->canonical_[0] = bc->genesis_hash_;
        bc->head_ = bc->genesis_hash_;
    };
    if (store == nullptr) {
        add_genesis();
        return bc;
    }
    auto head = store->head_hash();
    if (!head) return fail_msg("chain store: " + std::string(to_string(head.error())));
    if (!head->has_value()) {
        BlockCommit c;
        c.block = &gblock;
        c.total_difficulty = gblock.header.difficulty;
        HeadUpdate u;
        u.added.push_back(&gblock);
        u.new_state = state.get();
        c.head = std::move(u);
        if (auto w = store->commit(c); !w) return fail_msg("chain store: " + std::string(to_string(w.error())));
        add_genesis();
        return bc;
    }
    auto stored_genesis = store->canonical_hash(0);
    if (!stored_genesis || !stored_genesis->has_value() || **stored_genesis != bc->genesis_hash_)
        return fail_msg("chain store: the database holds another chain (genesis hash differs)");
    auto head_block = store->read_block(**head);
    if (!head_block || !head_block->has_value()) return fail_msg("chain store: head block missing");
    auto head_state = store->load_state();
    if (!head_state) return fail_msg("chain store: " + std::string(to_string(head_state.error())));
    if (state_root(*head_state) != (*head_block)->header.state_root)
        return fail_msg("chain store: persisted state does not match the head's state root");
    const uint64_t head_number = (*head_block)->header.number;
    const uint64_t first = head_number > 256 ? head_number - 256 : 0;
    for (uint64_t n = first; n <= head_number; ++n) {
        auto h = store->canonical_hash(n);
        if (!h || !h->has_value()) return fail_msg("chain store: canonical block missing");
        auto b = store->read_block(**h);
        auto r = store->read_receipts(**h);
        auto td = store->total_difficulty(**h);
        if (!b || !b->has_value() || !r || !r->has_value() || !td || !td->has_value())
            return fail_msg("chain store: block data missing");
        Entry e{std::move(**b), **h, std::move(**r), **td, std::nullopt, nullptr};
        if (n > 0) {
            auto s = clique::recover_sealer(e.block.header);
            if (!s) return fail_msg("chain store: stored block with a bad seal");
            e.sealer = *s;
        }
        for (size_t i = 0; i < e.block.transactions.size(); ++i)
            bc->tx_index_[transaction_hash(e.block.transactions[i])] = TxLookup{**h, n, i};
        if (n == head_number) e.state = std::make_shared<State>(std::move(*head_state));
        bc->canonical_[n] = **h;
        bc->entries_.emplace(**h, std::move(e));
    }
    bc->head_ = **head;
    return bc;
}

const Blockchain::Entry* Blockchain::find(const Hash& hash) const {
    auto it = entries_.find(hash);
    return it == entries_.end() ? nullptr : &it->second;
}

std::vector<Address> Blockchain::recent_sealers(const Entry& parent) const {
    std::vector<Address> out;
    const size_t want = signers_.recent_limit() - 1;
    const Entry* e = &parent;
    while (e != nullptr && out.size() < want && e->sealer.has_value()) {
        out.push_back(*e->sealer);
        e = find(e->block.header.parent_hash);
    }
    return out;
}

clique::ForkCandidate Blockchain::candidate(const Entry& e) const {
    return clique::ForkCandidate{e.total_difficulty, e.block.header.number, e.hash, e.sealer.value_or(Address{})};
}

uint64_t Blockchain::state_window() const noexcept {
    return std::max<uint64_t>(kStateWindow, 2 * static_cast<uint64_t>(signers_.size()));
}

void Blockchain::prune_states() {
    const uint64_t window = state_window();
    const uint64_t head_number = entries_.at(head_).block.header.number;
    for (auto it = entries_.begin(); it != entries_.end();) {
        Entry& e = it->second;
        const uint64_t number = e.block.header.number;
        // With a store, blocks far below the head are served from it (every lookup falls back to the store), so
        // memory stays bounded over a long run instead of growing with every block.
        if (store_ != nullptr && number != 0 && number + kMemoryWindow < head_number) {
            if (auto c = canonical_.find(number); c != canonical_.end() && c->second == it->first) {
                for (const Transaction& tx : e.block.transactions) tx_index_.erase(transaction_hash(tx));
                canonical_.erase(c);
            }
            it = entries_.erase(it);
            continue;
        }
        if (it->first != head_ && number + window < head_number) e.state.reset();
        ++it;
    }
}

Result<ImportResult, ImportFailure> Blockchain::import_block(const Block& block) {
    std::vector<std::function<void(const Block&, const std::vector<Block>&)>> callbacks;
    Block new_head_block;
    std::vector<Block> removed_blocks;
    ImportResult result;
    const Hash hash = block.hash();
    // Phase 1, locked: the header against its parent, and a snapshot of what execution needs. Execution
    // itself runs unlocked (phase 2) so readers (RPC, the mempool's account lookups) are not stalled for the
    // length of a large block; published states are immutable, so the parent's state can be read unlocked.
    std::shared_ptr<const State> parent_state;
    AncestorHashes hashes;
    Address sealer_address;
    uint256 parent_total_difficulty;
    std::optional<BuiltBlock> built;
    {
        std::lock_guard lock(mutex_);
        result.old_head = head_;
        result.new_head = head_;
        if (entries_.count(hash) != 0) return result;  // kAlreadyKnown
        const Entry* parent = find(block.header.parent_hash);
        if (parent == nullptr) return fail(failure(ImportError::kUnknownParent));

        const std::vector<Address> recents = recent_sealers(*parent);
        auto sealer = clique::verify_header(block.header, parent->block.header, genesis_.config, signers_, recents);
        if (!sealer) {
            ImportFailure f = failure(map_consensus(sealer.error()));
            f.consensus = sealer.error();
            return fail(std::move(f));
        }
        if (!parent->state) return fail(failure(ImportError::kStateUnavailable));
        sealer_address = *sealer;
        parent_total_difficulty = parent->total_difficulty;
        parent_state = parent->state;

        const Entry* a = parent;
        for (int i = 0; i < 256 && a != nullptr; ++i) {
            hashes.add(static_cast<int64_t>(a->block.header.number), a->hash);
            if (a->block.header.number == 0) break;
            a = find(a->block.header.parent_hash);
        }
        if (built_ && built_->hash == hash) built = std::move(*built_);
        built_.reset();
    }

    // Phase 2, unlocked: execute on a private copy (or reuse the execution of a block this node built).
    std::shared_ptr<State> state;
    std::vector<Receipt> receipts;
    if (built) {
        state = std::move(built->state);
        receipts = std::move(built->receipts);
    } else {
        state = std::make_shared<State>(*parent_state);
        auto outcome = execute_block(*state, block, genesis_.config, &hashes);
        if (!outcome) {
            ImportFailure f = failure(map_execution(outcome.error().error));
            f.tx_index = outcome.error().tx_index;
            f.execution = outcome.error();
            return fail(std::move(f));
        }
        receipts = std::move(outcome->receipts);
    }

    // Phase 3, locked: store, fork choice, canonical chain.
    {
        std::lock_guard lock(mutex_);
        result.old_head = head_;
        result.new_head = head_;
        if (entries_.count(hash) != 0) return result;  // imported meanwhile by another thread
        Entry entry{block,
                    hash,
                    std::move(receipts),
                    parent_total_difficulty + block.header.difficulty,
                    sealer_address,
                    std::move(state)};
        const Entry& head = entries_.at(head_);
        const bool better = clique::is_better(candidate(entry), candidate(head), signers_);
        const Hash parent_hash = block.header.parent_hash;
        auto [it, inserted] = entries_.emplace(hash, std::move(entry));
        const Entry& added_entry = it->second;

        // The branch that becomes canonical (fork point exclusive, ascending) and the blocks leaving it.
        std::vector<const Entry*> added;
        std::vector<const Entry*> removed;
        if (better) {
            const Entry* e = &added_entry;
            while (e != nullptr) {
                auto c = canonical_.find(e->block.header.number);
                if (c != canonical_.end() && c->second == e->hash) break;
                added.push_back(e);
                e = find(e->block.header.parent_hash);
            }
            if (e == nullptr) {
                entries_.erase(it);
                return fail(failure(ImportError::kStateUnavailable));
            }
            std::reverse(added.begin(), added.end());
            const uint64_t fork_number = e->block.header.number;
            for (auto c = canonical_.rbegin(); c != canonical_.rend() && c->first > fork_number; ++c)
                removed.push_back(find(c->second));
        }

        if (store_ != nullptr) {
            BlockCommit c;
            c.block = &added_entry.block;
            c.receipts = added_entry.receipts;
            c.total_difficulty = added_entry.total_difficulty;
            if (better) {
                HeadUpdate u;
                for (const Entry* r : removed) u.removed.push_back(&r->block);
                for (const Entry* n : added) u.added.push_back(&n->block);
                u.old_state = entries_.at(head_).state.get();
                u.new_state = added_entry.state.get();
                c.head = std::move(u);
            }
            if (auto w = store_->commit(c); !w) {
                entries_.erase(it);
                ImportFailure f = failure(ImportError::kStorage);
                f.storage = w.error();
                return fail(std::move(f));
            }
        }

        if (!better) {
            result.status = ImportStatus::kSideChain;
            return result;
        }
        result.status = parent_hash == head_ ? ImportStatus::kNewHead : ImportStatus::kReorg;
        for (const Entry* r : removed) {
            canonical_.erase(r->block.header.number);
            for (const Transaction& tx : r->block.transactions) tx_index_.erase(transaction_hash(tx));
            result.removed.push_back(r->hash);
            removed_blocks.push_back(r->block);
        }
        for (const Entry* n : added) {
            canonical_[n->block.header.number] = n->hash;
            for (size_t i = 0; i < n->block.transactions.size(); ++i)
                tx_index_[transaction_hash(n->block.transactions[i])] = TxLookup{n->hash, n->block.header.number, i};
        }
        head_ = hash;
        result.new_head = hash;
        prune_states();
        new_head_block = added_entry.block;
        callbacks = callbacks_;
    }
    for (const auto& cb : callbacks) cb(new_head_block, removed_blocks);
    return result;
}

Result<Block, BuildError> Blockchain::build_block(const std::vector<Transaction>& candidates, uint64_t timestamp,
                                                  const PrivateKey& signer) {
    // Header and snapshot under the lock; execution and sealing without it (as in import_block).
    Block b;
    Header& h = b.header;
    AncestorHashes hashes;
    std::shared_ptr<const State> parent_state;
    {
        std::lock_guard lock(mutex_);
        const Entry& parent = entries_.at(head_);
        const Address me = signer.address();
        if (!signers_.contains(me)) return fail(BuildError::kNotASigner);
        if (!clique::may_seal(signers_, me, recent_sealers(parent))) return fail(BuildError::kSignedRecently);
        const Header& ph = parent.block.header;
        if (timestamp < ph.timestamp || timestamp - ph.timestamp < genesis_.config.clique.period)
            return fail(BuildError::kBadTimestamp);
        if (!parent.state) return fail(BuildError::kStateUnavailable);
        parent_state = parent.state;

        h.parent_hash = parent.hash;
        h.number = ph.number + 1;
        h.gas_limit = ph.gas_limit;
        h.timestamp = timestamp;
        h.difficulty = signers_.difficulty(h.number, me);
        h.base_fee_per_gas = genesis_.config.base_fee_per_gas;
        h.extra_data = clique::is_checkpoint(h.number, genesis_.config.clique)
                           ? checkpoint_extra_data(signers_.signers())
                           : bytes(clique::kExtraVanity + clique::kExtraSeal, 0);
        const Entry* a = &parent;
        for (int i = 0; i < 256 && a != nullptr; ++i) {
            hashes.add(static_cast<int64_t>(a->block.header.number), a->hash);
            if (a->block.header.number == 0) break;
            a = find(a->block.header.parent_hash);
        }
    }
    auto state = std::make_shared<State>(*parent_state);
    AppliedTransactions applied = apply_candidates(*state, h, candidates, genesis_.config, &hashes);
    b.transactions = std::move(applied.included);
    h.gas_used = applied.gas_used;
    h.blob_gas_used = applied.blob_gas_used;
    h.transactions_root = transactions_root(b.transactions);
    h.receipts_root = receipts_root(applied.receipts);
    h.logs_bloom = block_bloom(applied.receipts);
    h.state_root = state_root(*state);
    if (!clique::seal(h, signer)) return fail(BuildError::kSealFailed);
    // import_block of this very block (same hash, hence same parent and contents) reuses this execution.
    std::lock_guard lock(mutex_);
    built_ = BuiltBlock{b.hash(), std::move(state), std::move(applied.receipts)};
    return b;
}

Header Blockchain::head() const {
    std::lock_guard lock(mutex_);
    return entries_.at(head_).block.header;
}

Block Blockchain::head_block() const {
    std::lock_guard lock(mutex_);
    return entries_.at(head_).block;
}

Hash Blockchain::genesis_hash() const {
    return genesis_hash_;
}

std::optional<Block> Blockchain::block_by_number(uint64_t number) const {
    std::lock_guard lock(mutex_);
    if (auto it = canonical_.find(number); it != canonical_.end()) return entries_.at(it->second).block;
    if (store_ == nullptr || number > entries_.at(head_).block.header.number) return std::nullopt;
    auto h = store_->canonical_hash(number);
    if (!h || !h->has_value()) return std::nullopt;
    auto b = store_->read_block(**h);
    if (!b || !b->has_value()) return std::nullopt;
    return std::move(**b);
}

std::optional<Block> Blockchain::block_by_hash(const Hash& hash) const {
    std::lock_guard lock(mutex_);
    if (const Entry* e = find(hash)) return e->block;
    if (store_ == nullptr) return std::nullopt;
    auto b = store_->read_block(hash);
    if (!b || !b->has_value()) return std::nullopt;
    return std::move(**b);
}

bool Blockchain::has_block(const Hash& hash) const {
    return block_by_hash(hash).has_value();
}

std::vector<Block> Blockchain::blocks_by_range(uint64_t from, uint64_t count) const {
    std::vector<Block> out;
    for (uint64_t n = from; n < from + count; ++n) {
        auto b = block_by_number(n);
        if (!b) break;
        out.push_back(std::move(*b));
    }
    return out;
}

std::optional<std::vector<Receipt>> Blockchain::receipts(const Hash& block_hash) const {
    std::lock_guard lock(mutex_);
    if (const Entry* e = find(block_hash)) return e->receipts;
    if (store_ == nullptr) return std::nullopt;
    auto r = store_->read_receipts(block_hash);
    if (!r || !r->has_value()) return std::nullopt;
    return std::move(**r);
}

std::optional<uint256> Blockchain::total_difficulty(const Hash& block_hash) const {
    std::lock_guard lock(mutex_);
    if (const Entry* e = find(block_hash)) return e->total_difficulty;
    if (store_ == nullptr) return std::nullopt;
    auto td = store_->total_difficulty(block_hash);
    if (!td || !td->has_value()) return std::nullopt;
    return **td;
}

std::optional<TxLookup> Blockchain::tx_lookup(const Hash& tx_hash) const {
    std::lock_guard lock(mutex_);
    if (auto it = tx_index_.find(tx_hash); it != tx_index_.end()) return it->second;
    if (store_ == nullptr) return std::nullopt;
    auto loc = store_->tx_location(tx_hash);
    if (!loc || !loc->has_value()) return std::nullopt;
    auto h = store_->canonical_hash((*loc)->block_number);
    if (!h || !h->has_value()) return std::nullopt;
    return TxLookup{**h, (*loc)->block_number, (*loc)->index};
}

std::optional<Address> Blockchain::sealer(const Hash& block_hash) const {
    std::lock_guard lock(mutex_);
    if (const Entry* e = find(block_hash)) return e->sealer;
    return std::nullopt;
}

std::shared_ptr<const State> Blockchain::head_state() const {
    std::lock_guard lock(mutex_);
    return entries_.at(head_).state;
}

uint256 Blockchain::balance(const Address& a) const {
    const auto s = head_state();
    const Account* acc = s->find(a);
    return acc == nullptr ? uint256{} : acc->balance;
}

uint64_t Blockchain::nonce(const Address& a) const {
    const auto s = head_state();
    const Account* acc = s->find(a);
    return acc == nullptr ? 0 : acc->nonce;
}

bytes Blockchain::code(const Address& a) const {
    const auto s = head_state();
    const Account* acc = s->find(a);
    return acc == nullptr ? bytes{} : *acc->code;
}

uint256 Blockchain::storage(const Address& a, const uint256& slot) const {
    return head_state()->get_storage(a, slot);
}

void Blockchain::on_new_head(std::function<void(const Block&, const std::vector<Block>& removed)> callback) {
    std::lock_guard lock(mutex_);
    callbacks_.push_back(std::move(callback));
}

}  // namespace swarm::chain
