// The ledger's audits, sources and CLI on chains built in-process (no ports, no processes): verify and replay
// pass on an honest chain; one changed byte of a stored transaction, receipt, header or state value makes them
// fail naming the block (and the transaction); diff finds where two chains part; the CLI's formats and exit
// codes; the JSON-RPC decoders against chain/rpc's encoders; the task-tree views against a fake source.
#include <gtest/gtest.h>
#include <leveldb/db.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "chain/consensus/clique.hpp"
#include "chain/ledger/abi_catalog.hpp"
#include "chain/ledger/audit.hpp"
#include "chain/ledger/cli.hpp"
#include "chain/ledger/rpc_source.hpp"
#include "chain/ledger/source.hpp"
#include "chain/ledger/views.hpp"
#include "chain/rpc/encode.hpp"
#include "tests/chain/ledger/test_chain.hpp"
#include "vm/abi/codec.hpp"

namespace swarm::chain::ledger {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using testing::ChainSpec;
using testing::TestChain;

std::string key_num_hash(char prefix, uint64_t number, const Hash& hash) {
    std::string k(1, prefix);
    for (int i = 7; i >= 0; --i) k.push_back(static_cast<char>(number >> (8 * i)));
    k.append(reinterpret_cast<const char*>(hash.data()), 32);
    return k;
}

/// Opens the (closed) database directly and rewrites one value.
template <class F>
void rewrite(const fs::path& datadir, const std::string& key, F&& change) {
    leveldb::DB* raw = nullptr;
    leveldb::Options options;
    ASSERT_TRUE(leveldb::DB::Open(options, datadir.string(), &raw).ok());
    std::unique_ptr<leveldb::DB> db(raw);
    std::string value;
    ASSERT_TRUE(db->Get(leveldb::ReadOptions(), key, &value).ok()) << "key not found";
    const std::string before = value;
    change(value);
    ASSERT_NE(value, before);
    size_t changed = 0;
    for (size_t i = 0; i < value.size() && i < before.size(); ++i) changed += value[i] != before[i];
    EXPECT_EQ(changed, 1u) << "exactly one byte changes";
    ASSERT_TRUE(db->Put(leveldb::WriteOptions(), key, value).ok());
}

/// Flips the last byte of the first occurrence of `needle` in `value`.
void flip_in(std::string& value, bytes_view needle) {
    const std::string n(reinterpret_cast<const char*>(needle.data()), needle.size());
    const size_t at = value.find(n);
    ASSERT_NE(at, std::string::npos);
    value[at + n.size() - 1] ^= 0x01;
}

std::unique_ptr<StoreSource> open_store(const TestChain& c) {
    auto s = StoreSource::open(c.datadir().string(), default_natives());
    EXPECT_TRUE(s) << (s ? "" : s.error().message);
    return s ? std::move(*s) : nullptr;
}

AuditReport verify(const TestChain& c) {
    auto s = open_store(c);
    auto r = verify_chain(*s, c.genesis());
    EXPECT_TRUE(r) << (r ? "" : r.error().message);
    return r ? *r : AuditReport{};
}

AuditReport replay(const TestChain& c, uint64_t from = 1) {
    auto s = open_store(c);
    ReplayOptions o;
    o.from = from;
    auto r = replay_chain(*s, c.genesis(), o);
    EXPECT_TRUE(r) << (r ? "" : r.error().message);
    return r ? *r : AuditReport{};
}

TEST(LedgerAuditTest, VerifyAndReplayPassOnAnHonestChain) {
    TestChain c;
    const AuditReport v = verify(c);
    EXPECT_TRUE(v.ok()) << to_string(*v.finding);
    EXPECT_EQ(v.blocks, 13u);
    EXPECT_EQ(v.transactions, c.transactions());
    const AuditReport r = replay(c);
    EXPECT_TRUE(r.ok()) << to_string(*r.finding);
    EXPECT_EQ(r.blocks, 13u);
    EXPECT_EQ(r.transactions, c.transactions());
}

TEST(LedgerAuditTest, ChangedTransactionByteIsNamedByVerifyAndReplay) {
    TestChain c;
    const uint64_t n = 5;
    auto s = open_store(c);
    auto block = s->block_by_number(n);
    ASSERT_TRUE(block && *block);
    s.reset();
    // The second transaction's s value: RLP stays valid, its hash (and the body's root) change.
    const bytes sig = to_be_compact((*block)->transactions[1].s);
    rewrite(c.datadir(), key_num_hash('b', n, c.hashes()[n]), [&](std::string& v) { flip_in(v, sig); });
    const AuditReport v = verify(c);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.finding->block_number, n);
    EXPECT_EQ(v.finding->check, "transactions root");
    ASSERT_TRUE(v.finding->tx_index.has_value());
    EXPECT_EQ(*v.finding->tx_index, 1u);
    const AuditReport r = replay(c);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.finding->block_number, n);
    EXPECT_EQ(r.finding->check, "transactions root");
    EXPECT_EQ(r.finding->tx_index, std::optional<size_t>{1});
}

TEST(LedgerAuditTest, ChangedReceiptByteIsNamedWithItsTransaction) {
    TestChain c;
    const uint64_t n = 7;
    auto s = open_store(c);
    auto block = s->block_by_number(n);
    ASSERT_TRUE(block && *block);
    auto receipts = s->receipts(**block);
    ASSERT_TRUE(receipts && *receipts);
    s.reset();
    // The counter's Bumped value in the first transaction's log.
    const bytes data = (**receipts)[0].logs.at(0).data;
    rewrite(c.datadir(), key_num_hash('r', n, c.hashes()[n]), [&](std::string& v) { flip_in(v, data); });
    const AuditReport v = verify(c);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.finding->block_number, n);
    EXPECT_EQ(v.finding->check, "receipts root");
    const AuditReport r = replay(c);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.finding->block_number, n);
    EXPECT_EQ(r.finding->check, "receipt");
    ASSERT_TRUE(r.finding->tx_index.has_value());
    EXPECT_EQ(*r.finding->tx_index, 0u);
    EXPECT_EQ(*r.finding->tx_hash, c.tx_hashes()[n][0]);
    EXPECT_NE(r.finding->message.find("differs"), std::string::npos);
}

TEST(LedgerAuditTest, ChangedHeaderByteIsNamed) {
    TestChain c;
    const uint64_t n = 9;
    rewrite(c.datadir(), key_num_hash('h', n, c.hashes()[n]), [&](std::string& v) {
        // A byte of the Clique vanity (extra data starts with 32 zero bytes after its RLP prefix).
        const size_t at = v.find(std::string(32, '\0') + std::string(1, '\0'));
        ASSERT_NE(at, std::string::npos);
        v[at + 5] = 0x7a;
    });
    const AuditReport v = verify(c);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.finding->block_number, n);
    EXPECT_EQ(v.finding->check, "header hash");
    EXPECT_EQ(v.finding->expected, c.hashes()[n].hex());
    const AuditReport r = replay(c);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.finding->block_number, n);
}

TEST(LedgerAuditTest, ChangedStateValueIsNamedWithItsSlot) {
    TestChain c;
    std::string key(1, 's');
    key.append(reinterpret_cast<const char*>(c.contract().data()), 20);
    bytes slot(32, 0);
    slot[31] = 1;
    key.append(reinterpret_cast<const char*>(slot.data()), 32);
    rewrite(c.datadir(), key, [&](std::string& v) { v.back() ^= 0x02; });
    const AuditReport v = verify(c);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.finding->check, "head state");
    EXPECT_EQ(v.finding->block_number, 12u);
    const AuditReport r = replay(c);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.finding->check, "head state");
    EXPECT_EQ(r.finding->block_number, 12u);
    EXPECT_NE(r.finding->message.find(c.contract().hex() + " slot 0x1"), std::string::npos) << r.finding->message;
}

/// A source that serves one re-sealed block in place of the stored one (the next block's parent link then
/// breaks, after the replaced block's own rules are checked).
class ReplacingSource final : public ChainSource {
  public:
    ReplacingSource(ChainSource& inner, Block original, Block replacement)
        : inner_(inner), original_(std::move(original)), replacement_(std::move(replacement)) {}
    std::string describe() const override { return "replacing"; }
    Result<uint64_t> head_number() override { return inner_.head_number(); }
    Result<std::optional<Hash>> canonical_hash(uint64_t n) override {
        if (n == replacement_.header.number) return std::optional<Hash>{replacement_.hash()};
        return inner_.canonical_hash(n);
    }
    Result<std::optional<Block>> block_by_hash(const Hash& h) override {
        if (h == replacement_.hash()) return std::optional<Block>{replacement_};
        return inner_.block_by_hash(h);
    }
    Result<std::optional<std::vector<Receipt>>> receipts(const Block& b) override {
        return inner_.receipts(b.hash() == replacement_.hash() ? original_ : b);
    }
    Result<std::optional<TxLocation>> tx_location(const Hash& h) override { return inner_.tx_location(h); }
    Result<AccountInfo> account(const Address& a) override { return inner_.account(a); }
    Result<uint256> storage(const Address& a, const uint256& k) override { return inner_.storage(a, k); }
    Result<CallResult> call(const Address& to, const bytes& d) override { return inner_.call(to, d); }

  private:
    ChainSource& inner_;
    Block original_;
    Block replacement_;
};

/// Verifies `c` with block `n` changed by `change` and re-sealed with `key`.
Finding verify_resealed(const TestChain& c, uint64_t n, const PrivateKey& key,
                        const std::function<void(Header&)>& change) {
    auto s = open_store(c);
    auto b = s->block_by_number(n);
    EXPECT_TRUE(b && *b);
    Block replaced = **b;
    change(replaced.header);
    EXPECT_TRUE(clique::seal(replaced.header, key));
    ReplacingSource src(*s, **b, replaced);
    auto r = verify_chain(src, c.genesis());
    EXPECT_TRUE(r);
    EXPECT_FALSE(r->ok());
    return r->ok() ? Finding{} : *r->finding;
}

TEST(LedgerAuditTest, CliqueRuleViolationsAreNamed) {
    TestChain c;
    const uint64_t n = 6;  // in turn for the signer at index 0 of the sorted set (6 % 3)
    std::vector<PrivateKey> keys;
    for (uint8_t b : {0x11, 0x22, 0x33}) keys.push_back(*PrivateKey::from_bytes(bytes(32, b)));
    const PrivateKey* in_turn = nullptr;
    const PrivateKey* other = nullptr;
    const clique::SignerSet set(c.genesis().signers);
    for (const auto& k : keys) (set.in_turn(n, k.address()) ? in_turn : other) = &k;
    ASSERT_TRUE(in_turn && other);

    Finding early = verify_resealed(c, n, *in_turn, [](Header& h) { h.timestamp -= 1; });
    EXPECT_EQ(early.block_number, n);
    EXPECT_EQ(early.check, "clique");
    EXPECT_EQ(early.message, "timestamp before parent + period");

    Finding stranger = verify_resealed(c, n, PrivateKey::from_seed("not a signer"), [](Header&) {});
    EXPECT_EQ(stranger.block_number, n);
    EXPECT_EQ(stranger.message, "not a signer");

    // An out-of-turn signer claiming the in-turn difficulty: the one that did not seal block n - 1 (the
    // recents rule is checked before the turn).
    const PrivateKey* fresh = nullptr;
    for (const auto& k : keys)
        if (!set.in_turn(n, k.address()) && !set.in_turn(n - 1, k.address())) fresh = &k;
    ASSERT_NE(fresh, nullptr);
    Finding turn = verify_resealed(c, n, *fresh, [](Header&) {});
    EXPECT_EQ(turn.message, "difficulty does not match turn");
    EXPECT_EQ(turn.expected, "1");
    EXPECT_EQ(turn.actual, "2");

    const PrivateKey* last = nullptr;  // sealed block n - 1
    for (const auto& k : keys)
        if (set.in_turn(n - 1, k.address())) last = &k;
    Finding recent = verify_resealed(c, n, *last, [](Header& h) { h.difficulty = uint256{1}; });
    EXPECT_EQ(recent.message, "signed recently");

    // A valid block with another vanity: only block n + 1's parent link breaks.
    Finding vanity = verify_resealed(c, n, *in_turn, [](Header& h) { h.extra_data[0] = 0x01; });
    EXPECT_EQ(vanity.check, "parent link");
    EXPECT_EQ(vanity.block_number, n + 1);
}

TEST(LedgerAuditTest, ReplayFromTrustsEarlierBlocks) {
    TestChain c;
    const AuditReport r = replay(c, 6);
    EXPECT_TRUE(r.ok());
    EXPECT_EQ(r.blocks, 13u);
}

TEST(LedgerAuditTest, WrongGenesisIsAFinding) {
    TestChain c;
    Genesis other = c.genesis();
    other.gas_limit += 1;
    auto s = open_store(c);
    auto r = replay_chain(*s, other);
    ASSERT_TRUE(r);
    ASSERT_FALSE(r->ok());
    EXPECT_EQ(r->finding->check, "genesis");
}

TEST(LedgerDiffTest, FindsWhereChainsPart) {
    testing::TempDir root_a, root_b, root_c;
    const fs::path pa = root_a.path(), pb = root_b.path(), pc = root_c.path();
    TestChain a(ChainSpec{10, 2, 1, 0, 0}, &pa);
    TestChain b(ChainSpec{10, 2, 1, 0x5a, 7}, &pb);  // differs from block 7 on
    TestChain same(ChainSpec{8, 2, 1, 0, 0}, &pc);   // a prefix of a
    auto sa = open_store(a);
    auto sb = open_store(b);
    auto sc = open_store(same);
    auto d = diff_chains(*sa, *sb);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->common.has_value());
    EXPECT_EQ(*d->common, 6u);
    EXPECT_FALSE(d->same_chain());
    EXPECT_EQ(*d->first_a, a.hashes()[7]);
    EXPECT_EQ(*d->first_b, b.hashes()[7]);
    auto p = diff_chains(*sa, *sc);
    ASSERT_TRUE(p);
    EXPECT_TRUE(p->same_chain());
    EXPECT_FALSE(p->identical());
    EXPECT_EQ(*p->common, 8u);
    auto self = diff_chains(*sa, *sa);
    ASSERT_TRUE(self);
    EXPECT_TRUE(self->identical());
}

TEST(LedgerStatsTest, CountsSealersTurnsAndIntervals) {
    TestChain c;
    auto s = open_store(c);
    auto st = chain_stats(*s, 1, UINT64_MAX);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->blocks, 12u);
    EXPECT_EQ(st->in_turn, 12u);
    EXPECT_EQ(st->sealers.size(), 3u);
    for (const auto& [a, ss] : st->sealers) EXPECT_EQ(ss.blocks, 4u);
    EXPECT_EQ(st->interval_min, 1u);
    EXPECT_EQ(st->interval_max, 1u);
    EXPECT_EQ(st->transactions, c.transactions());
    ASSERT_TRUE(st->side_blocks.has_value());
    EXPECT_EQ(*st->side_blocks, 0u);
}

TEST(LedgerStatsTest, CountsStoredSideBlocksAsReorgsSeen) {
    TestChain c(ChainSpec{2, 0, 1, 0, 0});
    {
        // Two competing blocks at height 3: the in-turn one wins, the out-of-turn one stays a side block.
        auto store = ChainStore::open(c.datadir().string());
        ASSERT_TRUE(store);
        auto chain = Blockchain::open(c.genesis(), store->get());
        ASSERT_TRUE(chain) << chain.error().message;
        const uint64_t n = 3;
        std::vector<PrivateKey> keys;
        for (uint8_t b : {0x11, 0x22, 0x33}) keys.push_back(*PrivateKey::from_bytes(bytes(32, b)));
        const clique::SignerSet& set = (*chain)->signers();
        const PrivateKey* in_turn = nullptr;
        const PrivateKey* out_of_turn = nullptr;
        for (const auto& k : keys) {
            if (set.in_turn(n, k.address()))
                in_turn = &k;
            else if (!set.in_turn(n - 1, k.address()))
                out_of_turn = &k;
        }
        ASSERT_TRUE(in_turn && out_of_turn);
        const uint64_t t = c.genesis().timestamp + n;
        auto side = (*chain)->build_block({}, t + 1, *out_of_turn);
        auto main = (*chain)->build_block({}, t, *in_turn);
        ASSERT_TRUE(side && main);
        ASSERT_TRUE((*chain)->import_block(*side));
        ASSERT_TRUE((*chain)->import_block(*main));
        EXPECT_EQ((*chain)->head().hash(), main->hash());
    }
    auto s = open_store(c);
    auto st = chain_stats(*s, 1, UINT64_MAX);
    ASSERT_TRUE(st);
    EXPECT_EQ(st->blocks, 3u);
    EXPECT_EQ(st->side_blocks, std::optional<uint64_t>{1});
    const AuditReport v = verify(c);
    EXPECT_TRUE(v.ok()) << to_string(*v.finding);
    const AuditReport r = replay(c);
    EXPECT_TRUE(r.ok()) << to_string(*r.finding);
}

// ---- CLI ---------------------------------------------------------------------------------------------

struct CliRun {
    int code;
    std::string out;
    std::string err;
};

CliRun run(std::vector<std::string> args) {
    args.insert(args.begin(), "ledger");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = run_ledger(static_cast<int>(argv.size()), argv.data(), out, err);
    return {code, out.str(), err.str()};
}

TEST(LedgerCliTest, HeadBlocksAndFormats) {
    TestChain c;
    const std::string dir = c.datadir().string();
    auto head = run({"--datadir", dir, "--json", "head"});
    ASSERT_EQ(head.code, kExitOk) << head.err;
    json h = json::parse(head.out);
    EXPECT_EQ(h["number"], 12);
    EXPECT_EQ(h["hash"], c.hashes()[12].hex());
    EXPECT_EQ(h["in_turn"], true);

    auto blocks = run({"blocks", "--datadir", dir, "--from", "3", "--to", "5", "--jsonl"});
    ASSERT_EQ(blocks.code, kExitOk) << blocks.err;
    std::istringstream lines(blocks.out);
    std::string line;
    std::vector<json> rows;
    while (std::getline(lines, line)) rows.push_back(json::parse(line));
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0]["number"], 3);
    EXPECT_EQ(rows[2]["transactions"], 2);

    auto table = run({"--datadir", dir, "blocks"});
    ASSERT_EQ(table.code, kExitOk);
    EXPECT_NE(table.out.find("SEALER"), std::string::npos);
    EXPECT_NE(table.out.find("IN-TURN"), std::string::npos);

    auto block = run({"--datadir", dir, "--json", "block", c.hashes()[4].hex(), "--full"});
    ASSERT_EQ(block.code, kExitOk) << block.err;
    EXPECT_EQ(json::parse(block.out)["number"], "0x4");

    auto tx = run({"--datadir", dir, "--json", "tx", c.tx_hashes()[3][1].hex()});
    ASSERT_EQ(tx.code, kExitOk) << tx.err;
    EXPECT_EQ(json::parse(tx.out)["blockNumber"], "0x3");
}

TEST(LedgerCliTest, ReceiptsAndLogsAreDecodedByAGivenAbi) {
    TestChain c;
    const testing::TempDir tmp;
    const fs::path abi = tmp.path() / "counter.json";
    std::ofstream(abi) << R"([{"type":"event","name":"Bumped","anonymous":false,
        "inputs":[{"name":"value","type":"uint256","indexed":false}]}])";
    const std::string dir = c.datadir().string();
    auto logs = run({"--datadir", dir, "--abi", abi.string(), "--jsonl", "logs", "--event", "Bumped", "--from", "2"});
    ASSERT_EQ(logs.code, kExitOk) << logs.err;
    std::istringstream lines(logs.out);
    std::string line;
    std::vector<json> rows;
    while (std::getline(lines, line)) rows.push_back(json::parse(line));
    ASSERT_EQ(rows.size(), 11u);  // one counter call in each of blocks 2..12
    EXPECT_EQ(rows[0]["event"], "Bumped");
    EXPECT_EQ(rows[0]["args"]["value"], "1");
    EXPECT_EQ(rows[10]["args"]["value"], "11");

    auto receipt = run({"--datadir", dir, "--abi", abi.string(), "--json", "receipt", c.tx_hashes()[4][0].hex()});
    ASSERT_EQ(receipt.code, kExitOk) << receipt.err;
    EXPECT_EQ(json::parse(receipt.out)["logs"][0]["decoded"]["args"]["value"], "3");
}

TEST(LedgerCliTest, AccountStorageAndTokenBalances) {
    TestChain c;
    const std::string dir = c.datadir().string();
    auto st = run({"--datadir", dir, "--json", "storage", c.contract().hex(), "1"});
    ASSERT_EQ(st.code, kExitOk) << st.err;
    EXPECT_EQ(json::parse(st.out)["decimal"], "11");
    auto acc = run({"--datadir", dir, "--json", "account", "0x0000000000000000000000000000000000005001"});
    ASSERT_EQ(acc.code, kExitOk) << acc.err;
    EXPECT_EQ(json::parse(acc.out)["native"], "swarm:token");
    auto bal = run({"--datadir", dir, "--json", "balances"});
    ASSERT_EQ(bal.code, kExitOk) << bal.err;
    json rows = json::parse(bal.out);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0]["address"], c.alice().hex());
    EXPECT_EQ(rows[0]["balance"], "1000000");
}

TEST(LedgerCliTest, AuditsAndExitCodes) {
    TestChain c;
    const std::string dir = c.datadir().string();
    auto v = run({"verify", "--datadir", dir});  // genesis found beside the datadir
    EXPECT_EQ(v.code, kExitOk) << v.out << v.err;
    EXPECT_NE(v.out.find("verify: OK: 13 blocks"), std::string::npos) << v.out;
    auto r = run({"--json", "replay", "--datadir", dir, "--genesis", c.genesis_path().string()});
    EXPECT_EQ(r.code, kExitOk) << r.out << r.err;
    EXPECT_EQ(json::parse(r.out)["ok"], true);
    auto p = run({"replay", "--datadir", dir, "--progress"});
    EXPECT_EQ(p.code, kExitOk);
    EXPECT_NE(p.err.find("replay ["), std::string::npos) << p.err;
    EXPECT_NE(p.err.find("13/13 blocks"), std::string::npos) << p.err;
    auto d = run({"diff", dir, dir});
    EXPECT_EQ(d.code, kExitOk);
    EXPECT_NE(d.out.find("identical"), std::string::npos);
    auto stats = run({"--datadir", dir, "stats"});
    EXPECT_EQ(stats.code, kExitOk) << stats.err;
    EXPECT_NE(stats.out.find("in turn: 12"), std::string::npos) << stats.out;

    EXPECT_EQ(run({"--datadir", dir, "tx", Hash{}.hex()}).code, kExitNotFound);
    EXPECT_EQ(run({"--datadir", dir, "block", "999"}).code, kExitNotFound);
    EXPECT_EQ(run({"--datadir", dir, "block", "twelve"}).code, kExitUsage);
    EXPECT_EQ(run({"--datadir", dir, "block", "-1"}).code, kExitUsage);
    EXPECT_EQ(run({"--datadir", dir, "--json", "block", "0xc"}).code, kExitOk);
    EXPECT_EQ(run({"--datadir", dir, "--no-such-flag", "head"}).code, kExitUsage);
    EXPECT_EQ(run({"head"}).code, kExitUsage);
    EXPECT_EQ(run({"--datadir", (c.root() / "missing").string(), "head"}).code, kExitSource);
    EXPECT_EQ(run({"--help"}).code, kExitOk);
    EXPECT_EQ(run({"replay", "--help"}).code, kExitOk);

    // A tampered chain: replay exits 1 and names the block.
    const uint64_t n = 3;
    rewrite(c.datadir(), key_num_hash('h', n, c.hashes()[n]), [&](std::string& val) {
        const size_t at = val.find(std::string(33, '\0'));
        ASSERT_NE(at, std::string::npos);
        val[at + 3] = 0x01;
    });
    auto bad = run({"replay", "--datadir", dir});
    EXPECT_EQ(bad.code, kExitAuditFailed);
    EXPECT_NE(bad.out.find("FAILED at block 3"), std::string::npos) << bad.out;
}

// ---- JSON-RPC decoders -------------------------------------------------------------------------------

TEST(LedgerRpcTest, DecodersInvertChainRpcEncoders) {
    TestChain c;
    auto s = open_store(c);
    for (uint64_t n : {0u, 1u, 6u}) {
        auto b = s->block_by_number(n);
        ASSERT_TRUE(b && *b);
        const json j = rpc::block_json(**b, uint256{}, true);
        auto h = header_from_json(j);
        ASSERT_TRUE(h) << h.error().message;
        EXPECT_EQ(*h, (*b)->header);
        for (size_t i = 0; i < (*b)->transactions.size(); ++i) {
            auto tx = transaction_from_json(j["transactions"][i]);
            ASSERT_TRUE(tx) << tx.error().message;
            EXPECT_EQ(*tx, (*b)->transactions[i]);
        }
        auto rs = s->receipts(**b);
        ASSERT_TRUE(rs && *rs);
        for (size_t i = 0; i < (*rs)->size(); ++i) {
            auto r = receipt_from_json(rpc::receipt_json(**b, **rs, i));
            ASSERT_TRUE(r) << r.error().message;
            EXPECT_EQ(*r, (**rs)[i]);
        }
    }
    // A legacy EIP-155 transaction survives too.
    Transaction legacy;
    legacy.chain_id = 1337;
    legacy.nonce = 3;
    legacy.gas_limit = 21000;
    legacy.max_fee_per_gas = legacy.max_priority_fee_per_gas = 7;
    legacy.to = c.alice();
    ASSERT_TRUE(sign_transaction(legacy, PrivateKey::from_seed("legacy")));
    auto back = transaction_from_json(rpc::transaction_json(legacy, std::nullopt));
    ASSERT_TRUE(back);
    EXPECT_EQ(*back, legacy);
    // A header whose fields do not hash to the reported hash is rejected.
    auto b = s->block_by_number(2);
    json j = rpc::block_json(**b, uint256{}, true);
    j["gasUsed"] = "0x1";
    EXPECT_FALSE(header_from_json(j));
    json missing = rpc::block_json(**b, uint256{}, true);
    missing.erase("stateRoot");
    EXPECT_FALSE(header_from_json(missing));
}

// ---- task-tree views against a fake source -------------------------------------------------------------

/// Answers calls to the task tree from canned return data; everything else is empty.
class FakeSource final : public ChainSource {
  public:
    std::map<std::string, bytes> answers;  // function name -> return data
    vm::ContractAbi abi = task_tree_fallback_abi();

    std::string describe() const override { return "fake"; }
    Result<uint64_t> head_number() override { return uint64_t{0}; }
    Result<std::optional<Hash>> canonical_hash(uint64_t) override { return std::optional<Hash>{}; }
    Result<std::optional<Block>> block_by_hash(const Hash&) override { return std::optional<Block>{}; }
    Result<std::optional<std::vector<Receipt>>> receipts(const Block&) override {
        return std::optional<std::vector<Receipt>>{};
    }
    Result<std::optional<TxLocation>> tx_location(const Hash&) override { return std::optional<TxLocation>{}; }
    Result<AccountInfo> account(const Address& a) override {
        AccountInfo info;
        if (a == task_tree_address()) info.code = bytes{0xef, 0x00};
        return info;
    }
    Result<uint256> storage(const Address&, const uint256&) override { return uint256{}; }
    Result<CallResult> call(const Address&, const bytes& data) override {
        for (const auto& f : abi.functions) {
            const auto sel = f.selector();
            if (data.size() >= 4 && std::equal(sel.begin(), sel.end(), data.begin())) {
                auto it = answers.find(f.name);
                if (it == answers.end()) return CallResult{false, {}};
                return CallResult{true, it->second};
            }
        }
        return CallResult{false, {}};
    }
};

vm::AbiValue ints(std::vector<int64_t> v) {
    vm::AbiValue::List l;
    for (int64_t x : v) l.push_back(vm::AbiValue::of_int(x));
    return vm::AbiValue::of_list(std::move(l));
}

TEST(LedgerViewsTest, ConsensusSetProposalsAndReports) {
    FakeSource src;
    const AbiCatalog catalog;
    const vm::ContractAbi& abi = src.abi;
    auto encode = [&](const char* name, std::vector<vm::AbiValue> values) {
        auto out = vm::encode_return(*abi.find_function(name), values);
        EXPECT_TRUE(out);
        src.answers[name] = *out;
    };
    encode("consensusSet", {ints({7, 9}), ints({-1500000, 250}), ints({42, -7})});
    encode("proposals", {ints({3}), ints({10}), ints({20}), ints({500})});
    encode("reportsOf", {ints({3})});
    encode("getReport",
           {vm::AbiValue::of_address(Address{}), vm::AbiValue::of_int(10), vm::AbiValue::of_int(-20),
            vm::AbiValue::of_uint(uint256{1}), vm::AbiValue::of_uint(uint256{500}), vm::AbiValue::of_int(-12),
            vm::AbiValue::of_uint(uint256{2}), vm::AbiValue::of_uint(uint256{77})});
    auto cs = consensus_set_rows(src, catalog);
    ASSERT_TRUE(cs) << cs.error().message;
    ASSERT_EQ(cs->size(), 2u);
    EXPECT_EQ((*cs)[0]["landmark_id"], "7");
    EXPECT_EQ((*cs)[0]["x_um"], "-1500000");
    EXPECT_EQ((*cs)[1]["y_um"], "-7");
    auto pr = proposals_rows(src, catalog);
    ASSERT_TRUE(pr);
    EXPECT_EQ((*pr)[0]["deposit"], "500");
    auto rep = robot_reports_rows(src, catalog, Address{});
    ASSERT_TRUE(rep) << rep.error().message;
    ASSERT_EQ(rep->size(), 1u);
    EXPECT_EQ((*rep)[0]["reward"], "-12");
    EXPECT_EQ((*rep)[0]["y_um"], "-20");
    EXPECT_EQ((*rep)[0]["block"], "77");
    src.answers.erase("proposals");
    auto reverted = proposals_rows(src, catalog);
    ASSERT_FALSE(reverted);
    EXPECT_NE(reverted.error().message.find("reverted"), std::string::npos);
}

#if SWARM_NATIVES_TASK_TREE
TEST(LedgerViewsTest, GenesisTaskTreeAnswersItsViews) {
    TestChain c;
    const std::string dir = c.datadir().string();
    auto cs = run({"--datadir", dir, "--json", "consensus-set"});
    ASSERT_EQ(cs.code, kExitOk) << cs.err;
    EXPECT_EQ(json::parse(cs.out), json::array());
    auto pr = run({"--datadir", dir, "--json", "proposals"});
    ASSERT_EQ(pr.code, kExitOk) << pr.err;
    EXPECT_EQ(json::parse(pr.out), json::array());
    auto robot = run({"--datadir", dir, "--json", "robot", c.alice().hex()});
    ASSERT_EQ(robot.code, kExitOk) << robot.err;
    EXPECT_EQ(json::parse(robot.out)["reports"], json::array());
    EXPECT_EQ(json::parse(robot.out)["rewards"], json::array());
}
#endif

TEST(LedgerViewsTest, MissingAbiOrContractIsAClearError) {
    FakeSource src;  // only the task tree has code
    const AbiCatalog catalog;
    auto no_abi = call_view(src, catalog, Address{}, "consensusSet");
    ASSERT_FALSE(no_abi);
    EXPECT_NE(no_abi.error().message.find("no ABI"), std::string::npos) << no_abi.error().message;
    const vm::AbiValue arg = vm::AbiValue::of_address(Address{});
    auto no_code = call_view(src, catalog, token_address(), "balanceOf", {&arg, 1});
    ASSERT_FALSE(no_code);
    EXPECT_NE(no_code.error().message.find("not deployed"), std::string::npos) << no_code.error().message;
}

}  // namespace
}  // namespace swarm::chain::ledger
