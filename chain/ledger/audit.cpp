#include "chain/ledger/audit.hpp"

#include <algorithm>
#include <chrono>
#include <deque>

#include "chain/block/execute.hpp"
#include "chain/consensus/clique.hpp"
#include "chain/execution/transition.hpp"
#include "chain/natives/natives.hpp"
#include "chain/state/state_root.hpp"

namespace swarm::chain::ledger {

std::string to_string(const Finding& f) {
    std::string s = "block " + std::to_string(f.block_number);
    if (!f.block_hash.is_zero()) s += " (" + f.block_hash.hex() + ")";
    if (f.tx_index) {
        s += " tx " + std::to_string(*f.tx_index);
        if (f.tx_hash) s += " (" + f.tx_hash->hex() + ")";
    }
    s += ": " + f.check + ": " + f.message;
    if (!f.expected.empty() || !f.actual.empty()) s += "; expected " + f.expected + ", actual " + f.actual;
    return s;
}

Result<State> build_genesis_state(const Genesis& genesis) {
    return natives::genesis_state_with_natives(genesis);
}

const vm::native::NativeRegistry* default_natives() {
    // The chain's registry (token, task tree when built); a refused definition leaves native code
    // unexecutable, which replay then reports as a divergence rather than crashing.
    static const vm::native::NativeRegistry* registry = [] {
        auto r = natives::default_natives();
        return r ? *r : &vm::native::default_registry();
    }();
    return registry;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string hex(const Bloom& b) {
    return to_hex_0x(bytes_view{b.bytes.data(), b.bytes.size()});
}

std::string num(uint64_t v) {
    return std::to_string(v);
}

Finding finding(uint64_t number, const Hash& hash, std::string check, std::string message, std::string expected = {},
                std::string actual = {}) {
    Finding f;
    f.block_number = number;
    f.block_hash = hash;
    f.check = std::move(check);
    f.message = std::move(message);
    f.expected = std::move(expected);
    f.actual = std::move(actual);
    return f;
}

Finding tx_finding(Finding f, const Block& block, size_t index) {
    f.tx_index = index;
    if (index < block.transactions.size()) f.tx_hash = transaction_hash(block.transactions[index]);
    return f;
}

/// The difference between an executed receipt and a stored one, or empty when they are equal.
std::optional<std::pair<std::string, std::string>> receipt_difference(const Receipt& executed, const Receipt& stored) {
    auto pair = [](std::string what, std::string e, std::string a) {
        return std::optional<std::pair<std::string, std::string>>{{what + " " + e, what + " " + a}};
    };
    if (executed.type != stored.type)
        return pair("type", num(static_cast<uint64_t>(executed.type)), num(static_cast<uint64_t>(stored.type)));
    if (executed.success != stored.success)
        return pair("status", executed.success ? "1" : "0", stored.success ? "1" : "0");
    if (executed.cumulative_gas_used != stored.cumulative_gas_used)
        return pair("cumulative gas", num(executed.cumulative_gas_used), num(stored.cumulative_gas_used));
    if (executed.logs.size() != stored.logs.size())
        return pair("log count", num(executed.logs.size()), num(stored.logs.size()));
    for (size_t i = 0; i < executed.logs.size(); ++i) {
        const Log& e = executed.logs[i];
        const Log& s = stored.logs[i];
        const std::string what = "log " + num(i);
        if (e.address != s.address) return pair(what + " address", e.address.hex(), s.address.hex());
        if (e.topics != s.topics) {
            std::string et, st;
            for (const Hash& t : e.topics) et += t.hex() + " ";
            for (const Hash& t : s.topics) st += t.hex() + " ";
            return pair(what + " topics", et, st);
        }
        if (e.data != s.data) return pair(what + " data", to_hex_0x(e.data), to_hex_0x(s.data));
    }
    if (executed.bloom != stored.bloom) return pair("bloom", hex(executed.bloom), hex(stored.bloom));
    return std::nullopt;
}

/// BLOCKHASH for the 256 blocks before the one executing (the canonical chain being replayed).
class RecentHashes final : public BlockHashSource {
  public:
    Hash block_hash(int64_t number) const noexcept override {
        if (number < first_ || number >= first_ + static_cast<int64_t>(hashes_.size())) return {};
        return hashes_[static_cast<size_t>(number - first_)];
    }
    void push(const Hash& h) {
        hashes_.push_back(h);
        if (hashes_.size() > 256) {
            hashes_.pop_front();
            ++first_;
        }
    }

  private:
    std::deque<Hash> hashes_;
    int64_t first_ = 0;
};

/// Reads canonical block `n` for an audit: a read failure of data that should be there is a Finding.
struct LoadedBlock {
    Hash hash;
    std::optional<Block> block;
    std::optional<Finding> finding;
};

Result<LoadedBlock> load_block(ChainSource& source, uint64_t n) {
    LoadedBlock out;
    auto h = source.canonical_hash(n);
    if (!h) {
        out.finding = finding(n, {}, "canonical hash", "cannot be read: " + h.error().message);
        return out;
    }
    if (!*h) {
        out.finding = finding(n, {}, "canonical hash", "missing below the head");
        return out;
    }
    out.hash = **h;
    auto b = source.block_by_hash(out.hash);
    if (!b) {
        out.finding = finding(n, out.hash, "block data", "cannot be read: " + b.error().message);
        return out;
    }
    if (!*b) {
        out.finding = finding(n, out.hash, "block data", "header or body missing");
        return out;
    }
    const Hash actual = (*b)->hash();
    if (actual != out.hash) {
        out.finding = finding(n, out.hash, "header hash", "the stored header does not hash to its key", out.hash.hex(),
                              actual.hex());
        return out;
    }
    if ((*b)->header.number != n) {
        out.finding = finding(n, out.hash, "block number", "the header's number differs from its position", num(n),
                              num((*b)->header.number));
        return out;
    }
    out.block = std::move(*b);
    return out;
}

/// The body does not match the header's transactions root: name the first transaction whose lookup entry no
/// longer points at its position (the one that was changed), when there is one.
Finding tx_root_finding(ChainSource& source, const Block& b, const Hash& hash) {
    const uint64_t n = b.header.number;
    Finding f = finding(n, hash, "transactions root", "the stored body does not match the header",
                        b.header.transactions_root.hex(), transactions_root(b.transactions).hex());
    for (size_t i = 0; i < b.transactions.size(); ++i) {
        auto loc = source.tx_location(transaction_hash(b.transactions[i]));
        if (!loc || !*loc || **loc != TxLocation{n, i}) {
            f = tx_finding(std::move(f), b, i);
            f.message += " (this transaction is not the one indexed at its position)";
            break;
        }
    }
    return f;
}

/// The genesis block of `genesis` must be the stored one.
Result<std::optional<Finding>> check_genesis(ChainSource& source, const Genesis& genesis, const State& state) {
    const Block g = genesis_block(genesis, state);
    auto stored = source.canonical_hash(0);
    if (!stored) return fail(stored.error());
    if (!*stored) return std::optional<Finding>{finding(0, {}, "genesis", "no genesis block stored")};
    if (**stored != g.hash())
        return std::optional<Finding>{finding(0, **stored, "genesis",
                                              "the genesis file does not produce the stored genesis block",
                                              g.hash().hex(), (*stored)->hex())};
    return std::optional<Finding>{};
}

}  // namespace

Result<AuditReport> verify_chain(ChainSource& source, const Genesis& genesis, const Progress& progress) {
    const auto start = Clock::now();
    AuditReport report;
    auto head = source.head_number();
    if (!head) return fail(head.error());
    auto gstate = build_genesis_state(genesis);
    if (!gstate) return fail(gstate.error());
    auto gf = check_genesis(source, genesis, *gstate);
    if (!gf) return fail(gf.error());
    if (*gf) {
        report.finding = std::move(**gf);
        return report;
    }
    const clique::SignerSet signers(genesis.signers);
    std::deque<Address> recents;  // most recent first
    std::optional<Header> parent;
    Hash parent_hash;
    for (uint64_t n = 0; n <= *head; ++n) {
        auto loaded = load_block(source, n);
        if (!loaded) return fail(loaded.error());
        if (loaded->finding) {
            report.finding = std::move(loaded->finding);
            break;
        }
        const Block& b = *loaded->block;
        const Header& h = b.header;
        const Hash& hash = loaded->hash;
        ++report.blocks;
        report.transactions += b.transactions.size();
        if (n > 0) {
            if (h.parent_hash != parent_hash) {
                report.finding = finding(n, hash, "parent link", "parent hash is not block " + num(n - 1) + "'s hash",
                                         parent_hash.hex(), h.parent_hash.hex());
                break;
            }
            const std::vector<Address> r(recents.begin(), recents.end());
            auto sealer = clique::verify_header(h, *parent, genesis.config, signers, r);
            if (!sealer) {
                std::string expected, actual;
                if (sealer.error() == clique::ConsensusError::kWrongDifficulty) {
                    auto who = clique::recover_sealer(h);
                    expected = who ? num(signers.difficulty(n, *who)) : "";
                    actual = to_string(h.difficulty);
                } else if (sealer.error() == clique::ConsensusError::kInvalidTimestamp) {
                    expected = ">= " + num(parent->timestamp + genesis.config.clique.period);
                    actual = num(h.timestamp);
                } else if (sealer.error() == clique::ConsensusError::kUnauthorizedSigner ||
                           sealer.error() == clique::ConsensusError::kRecentlySigned) {
                    auto who = clique::recover_sealer(h);
                    actual = who ? who->hex() : "";
                }
                report.finding =
                    finding(n, hash, "clique", std::string(clique::to_string(sealer.error())), expected, actual);
                break;
            }
            recents.push_front(*sealer);
            while (recents.size() > signers.recent_limit()) recents.pop_back();
        }
        // The body against the header; a transaction whose lookup entry no longer points here was changed.
        if (transactions_root(b.transactions) != h.transactions_root) {
            report.finding = tx_root_finding(source, b, hash);
            break;
        }
        for (size_t i = 0; i < b.transactions.size() && !report.finding; ++i) {
            const Hash th = transaction_hash(b.transactions[i]);
            auto loc = source.tx_location(th);
            if (!loc) return fail(loc.error());
            if (!*loc || **loc != TxLocation{n, i})
                report.finding =
                    tx_finding(finding(n, hash, "tx lookup", "the transaction's lookup entry does not point here",
                                       num(n) + ":" + num(i),
                                       *loc ? num((*loc)->block_number) + ":" + num((*loc)->index) : "none"),
                               b, i);
        }
        if (report.finding) break;
        if (n > 0) {
            auto receipts = source.receipts(b);
            if (!receipts) {
                report.finding = finding(n, hash, "receipts", "cannot be read: " + receipts.error().message);
                break;
            }
            if (!*receipts) {
                report.finding = finding(n, hash, "receipts", "missing");
                break;
            }
            const std::vector<Receipt>& rs = **receipts;
            if (rs.size() != b.transactions.size()) {
                report.finding = finding(n, hash, "receipts", "one receipt per transaction", num(b.transactions.size()),
                                         num(rs.size()));
                break;
            }
            uint64_t previous = 0;
            for (size_t i = 0; i < rs.size() && !report.finding; ++i) {
                if (rs[i].bloom != logs_bloom(rs[i].logs))
                    report.finding =
                        tx_finding(finding(n, hash, "receipt bloom", "the receipt's bloom is not its logs'",
                                           hex(logs_bloom(rs[i].logs)), hex(rs[i].bloom)),
                                   b, i);
                else if (rs[i].cumulative_gas_used < previous)
                    report.finding = tx_finding(finding(n, hash, "receipt gas", "cumulative gas decreases",
                                                        ">= " + num(previous), num(rs[i].cumulative_gas_used)),
                                                b, i);
                else if (rs[i].type != b.transactions[i].type)
                    report.finding = tx_finding(finding(n, hash, "receipt type", "differs from the transaction's",
                                                        num(static_cast<uint64_t>(b.transactions[i].type)),
                                                        num(static_cast<uint64_t>(rs[i].type))),
                                                b, i);
                previous = rs[i].cumulative_gas_used;
            }
            if (report.finding) break;
            const uint64_t gas = rs.empty() ? 0 : rs.back().cumulative_gas_used;
            if (receipts_root(rs) != h.receipts_root) {
                report.finding = finding(n, hash, "receipts root", "the stored receipts do not match the header",
                                         h.receipts_root.hex(), receipts_root(rs).hex());
                break;
            }
            if (block_bloom(rs) != h.logs_bloom) {
                report.finding = finding(n, hash, "logs bloom", "the stored receipts do not match the header",
                                         hex(h.logs_bloom), hex(block_bloom(rs)));
                break;
            }
            if (gas != h.gas_used) {
                report.finding = finding(n, hash, "gas used", "the stored receipts do not match the header",
                                         num(h.gas_used), num(gas));
                break;
            }
        }
        parent = h;
        parent_hash = hash;
        if (progress) progress(n + 1, *head + 1);
    }
    if (!report.finding) {
        // The persisted head state (datadir only) must be the head's state root.
        auto state = source.head_state();
        if (!state) {
            report.finding = finding(*head, parent_hash, "head state", "cannot be read: " + state.error().message);
        } else if (*state && parent) {
            const Hash root = state_root(**state);
            if (root != parent->state_root)
                report.finding = finding(*head, parent_hash, "head state",
                                         "the persisted state does not match the head's state root",
                                         parent->state_root.hex(), root.hex());
        }
    }
    report.seconds = seconds_since(start);
    return report;
}

namespace {

/// The first difference between the replayed state and the persisted one ("account X slot Y"), as a
/// (what, expected, actual) triple.
struct StateDifference {
    std::string what;
    std::string expected;
    std::string actual;
};

std::optional<StateDifference> state_difference(const State& replayed, const State& stored) {
    std::map<Address, const Account*> a, b;
    for (const auto& [addr, acc] : replayed.accounts()) a[addr] = &acc;
    for (const auto& [addr, acc] : stored.accounts()) b[addr] = &acc;
    for (const auto& [addr, acc] : a) {
        auto it = b.find(addr);
        if (it == b.end()) return StateDifference{"account " + addr.hex(), "present", "missing"};
        const Account& s = *it->second;
        if (acc->nonce != s.nonce)
            return StateDifference{"account " + addr.hex() + " nonce", num(acc->nonce), num(s.nonce)};
        if (acc->balance != s.balance)
            return StateDifference{"account " + addr.hex() + " balance", to_string(acc->balance), to_string(s.balance)};
        if (acc->code_hash != s.code_hash)
            return StateDifference{"account " + addr.hex() + " code", acc->code_hash.hex(), s.code_hash.hex()};
        std::map<uint256, std::pair<uint256, uint256>> slots;
        for (const auto& [k, v] : acc->storage)
            if (v.current) slots[k].first = v.current;
        for (const auto& [k, v] : s.storage)
            if (v.current) slots[k].second = v.current;
        for (const auto& [k, v] : slots)
            if (v.first != v.second)
                return StateDifference{"account " + addr.hex() + " slot " + to_hex_quantity(k),
                                       to_hex_quantity(v.first), to_hex_quantity(v.second)};
    }
    for (const auto& [addr, acc] : b)
        if (a.find(addr) == a.end()) return StateDifference{"account " + addr.hex(), "missing", "present"};
    return std::nullopt;
}

}  // namespace

Result<AuditReport> replay_chain(ChainSource& source, const Genesis& genesis, const ReplayOptions& options,
                                 const Progress& progress) {
    const auto start = Clock::now();
    AuditReport report;
    auto head = source.head_number();
    if (!head) return fail(head.error());
    auto state = build_genesis_state(genesis);
    if (!state) return fail(state.error());
    auto gf = check_genesis(source, genesis, *state);
    if (!gf) return fail(gf.error());
    if (*gf) {
        report.finding = std::move(**gf);
        return report;
    }
    RecentHashes hashes;
    auto genesis_hash = source.canonical_hash(0);
    if (!genesis_hash || !*genesis_hash) return fail_msg("genesis hash unreadable");
    hashes.push(**genesis_hash);
    report.blocks = 1;
    Hash head_hash = **genesis_hash;
    Hash head_state_root;
    for (uint64_t n = 1; n <= *head; ++n) {
        auto loaded = load_block(source, n);
        if (!loaded) return fail(loaded.error());
        if (loaded->finding) {
            report.finding = std::move(loaded->finding);
            break;
        }
        const Block& b = *loaded->block;
        const Header& h = b.header;
        const Hash& hash = loaded->hash;
        const bool compare = n >= options.from;
        ++report.blocks;
        report.transactions += b.transactions.size();

        if (transactions_root(b.transactions) != h.transactions_root) {
            report.finding = tx_root_finding(source, b, hash);
            break;
        }
        // The same steps as execute_block (chain/block/execute.cpp), transaction by transaction, so that a
        // divergence can be pinned to the transaction where it starts.
        // block_env decides which native contracts execute, exactly as for the node's own import.
        BlockEnv env = block_env(h, genesis.config, &hashes);
        if (options.natives != nullptr) env.natives = options.natives;
        std::vector<Receipt> receipts;
        receipts.reserve(b.transactions.size());
        uint64_t gas_used = 0;
        uint64_t blob_gas_used = 0;
        for (size_t i = 0; i < b.transactions.size() && !report.finding; ++i) {
            const Transaction& tx = b.transactions[i];
            if (auto c = check_transaction(tx, genesis.config.chain_id); !c) {
                report.finding = tx_finding(
                    finding(n, hash, "transaction", "fails the stateless checks: " + std::string(to_string(c.error()))),
                    b, i);
                break;
            }
            auto sender = recover_sender(tx);
            if (!sender) {
                report.finding =
                    tx_finding(finding(n, hash, "transaction",
                                       "the sender cannot be recovered: " + std::string(to_string(sender.error()))),
                               b, i);
                break;
            }
            const int64_t gas_left = static_cast<int64_t>(h.gas_limit - std::min(h.gas_limit, gas_used));
            auto r = transition(*state, env, tx, *sender, gas_left);
            if (!r) {
                report.finding = tx_finding(
                    finding(n, hash, "transaction", "cannot be included: " + std::string(to_string(r.error()))), b, i);
                break;
            }
            gas_used += r->gas_used;
            blob_gas_used += r->blob_gas_used;
            Receipt receipt = std::move(r->receipt);
            receipt.cumulative_gas_used = gas_used;
            receipts.push_back(std::move(receipt));
        }
        if (report.finding) {
            if (!compare) report.finding->message += " (in a trusted block below --from)";
            break;
        }
        const Hash root = state_root(*state);
        if (compare) {
            // The first transaction whose receipt differs from the stored one, if any: where execution parts.
            std::optional<Finding> receipt_finding;
            auto stored = source.receipts(b);
            if (!stored || !*stored) {
                receipt_finding =
                    finding(n, hash, "receipts", stored ? "missing" : "cannot be read: " + stored.error().message);
            } else {
                for (size_t i = 0; i < receipts.size(); ++i) {
                    if (i >= (*stored)->size()) {
                        receipt_finding = tx_finding(finding(n, hash, "receipt", "no stored receipt"), b, i);
                        break;
                    }
                    if (auto d = receipt_difference(receipts[i], (**stored)[i])) {
                        receipt_finding =
                            tx_finding(finding(n, hash, "receipt", "the stored receipt differs from re-execution",
                                               d->first, d->second),
                                       b, i);
                        break;
                    }
                }
                if (!receipt_finding && (*stored)->size() != receipts.size())
                    receipt_finding = finding(n, hash, "receipts", "one receipt per transaction", num(receipts.size()),
                                              num((*stored)->size()));
            }
            std::optional<Finding> header_finding;
            const Bloom bloom = block_bloom(receipts);
            if (gas_used != h.gas_used)
                header_finding = finding(n, hash, "gas used", "re-execution differs from the header", num(h.gas_used),
                                         num(gas_used));
            else if (blob_gas_used != h.blob_gas_used)
                header_finding = finding(n, hash, "blob gas used", "re-execution differs from the header",
                                         num(h.blob_gas_used), num(blob_gas_used));
            else if (receipts_root(receipts) != h.receipts_root)
                header_finding = finding(n, hash, "receipts root", "re-execution differs from the header",
                                         h.receipts_root.hex(), receipts_root(receipts).hex());
            else if (bloom != h.logs_bloom)
                header_finding = finding(n, hash, "logs bloom", "re-execution differs from the header",
                                         hex(h.logs_bloom), hex(bloom));
            else if (root != h.state_root)
                header_finding = finding(n, hash, "state root", "re-execution differs from the header",
                                         h.state_root.hex(), root.hex());
            if (header_finding) {
                // Name the transaction where execution first parts from what the node stored.
                if (receipt_finding && receipt_finding->tx_index) {
                    header_finding->tx_index = receipt_finding->tx_index;
                    header_finding->tx_hash = receipt_finding->tx_hash;
                    header_finding->message += " (first differing receipt: " + receipt_finding->expected + " vs " +
                                               receipt_finding->actual + ")";
                }
                report.finding = std::move(header_finding);
                break;
            }
            if (receipt_finding) {
                report.finding = std::move(receipt_finding);
                break;
            }
        }
        hashes.push(hash);
        head_hash = hash;
        head_state_root = h.state_root;
        if (progress) progress(n + 1, *head + 1);
    }
    if (!report.finding) {
        auto stored = source.head_state();
        if (!stored) {
            report.finding = finding(*head, head_hash, "head state", "cannot be read: " + stored.error().message);
        } else if (*stored) {
            if (auto d = state_difference(*state, **stored)) {
                report.finding =
                    finding(*head, head_hash, "head state",
                            "the persisted state differs from re-execution at " + d->what, d->expected, d->actual);
            }
        }
    }
    report.seconds = seconds_since(start);
    return report;
}

Result<DiffReport> diff_chains(ChainSource& a, ChainSource& b) {
    DiffReport r;
    auto ha = a.head_number();
    if (!ha) return fail(ha.error());
    auto hb = b.head_number();
    if (!hb) return fail(hb.error());
    r.head_a = *ha;
    r.head_b = *hb;
    auto same = [&](uint64_t n) -> Result<bool> {
        auto x = a.canonical_hash(n);
        if (!x) return fail(x.error());
        auto y = b.canonical_hash(n);
        if (!y) return fail(y.error());
        return *x && *y && **x == **y;
    };
    auto g = same(0);
    if (!g) return fail(g.error());
    if (*g) {
        // Invariant: same(lo) holds; find the largest such lo <= min(heads).
        uint64_t lo = 0, hi = std::min(r.head_a, r.head_b);
        while (lo < hi) {
            const uint64_t mid = lo + (hi - lo + 1) / 2;
            auto s = same(mid);
            if (!s) return fail(s.error());
            if (*s)
                lo = mid;
            else
                hi = mid - 1;
        }
        r.common = lo;
    }
    const uint64_t next = r.common ? *r.common + 1 : 0;
    auto side = [&](ChainSource& s, uint64_t head, std::optional<Hash>& first,
                    std::optional<Address>& sealer) -> Result<void> {
        if (next > head) return {};
        auto blk = s.block_by_number(next);
        if (!blk) return fail(blk.error());
        if (!*blk) return {};
        first = (*blk)->hash();
        if (next > 0)
            if (auto who = clique::recover_sealer((*blk)->header)) sealer = *who;
        return {};
    };
    if (r.common != std::min(r.head_a, r.head_b) || !r.common) {
        if (auto e = side(a, r.head_a, r.first_a, r.sealer_a); !e) return fail(e.error());
        if (auto e = side(b, r.head_b, r.first_b, r.sealer_b); !e) return fail(e.error());
    }
    return r;
}

Result<ChainStats> chain_stats(ChainSource& source, uint64_t from, uint64_t to) {
    ChainStats st;
    auto head = source.head_number();
    if (!head) return fail(head.error());
    st.from = std::max<uint64_t>(from, 1);
    st.to = std::min(to, *head);
    std::optional<uint64_t> previous_time;
    if (st.from <= st.to && st.from > 0) {
        auto prev = source.block_by_number(st.from - 1);
        if (!prev) return fail(prev.error());
        if (*prev) previous_time = (*prev)->header.timestamp;
    }
    for (uint64_t n = st.from; n <= st.to; ++n) {
        auto blk = source.block_by_number(n);
        if (!blk) return fail(blk.error());
        if (!*blk) return fail_msg("block " + num(n) + " missing");
        const Header& h = (*blk)->header;
        ++st.blocks;
        const bool in_turn = h.difficulty == uint256{clique::kDiffInTurn};
        if (in_turn) ++st.in_turn;
        st.transactions += (*blk)->transactions.size();
        st.max_transactions = std::max<uint64_t>(st.max_transactions, (*blk)->transactions.size());
        st.gas_used += h.gas_used;
        if (auto who = clique::recover_sealer(h)) {
            SealerStats& s = st.sealers[*who];
            ++s.blocks;
            if (in_turn) ++s.in_turn;
        }
        if (previous_time) {
            const uint64_t dt = h.timestamp >= *previous_time ? h.timestamp - *previous_time : 0;
            st.interval_min = st.intervals == 0 ? dt : std::min(st.interval_min, dt);
            st.interval_max = std::max(st.interval_max, dt);
            st.interval_sum += dt;
            ++st.intervals;
            ++st.interval_histogram[dt];
        }
        previous_time = h.timestamp;
    }
    auto side = source.side_block_count();
    if (!side) return fail(side.error());
    st.side_blocks = *side;
    return st;
}

}  // namespace swarm::chain::ledger
