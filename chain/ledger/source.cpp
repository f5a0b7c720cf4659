#include "chain/ledger/source.hpp"

#include <leveldb/db.h>
#include <leveldb/iterator.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "chain/block/execute.hpp"
#include "chain/execution/transition.hpp"
#include "chain/ledger/rpc_source.hpp"

namespace swarm::chain::ledger {

namespace fs = std::filesystem;

Result<std::optional<Block>> ChainSource::block_by_number(uint64_t number) {
    auto h = canonical_hash(number);
    if (!h) return fail(h.error());
    if (!*h) return std::optional<Block>{};
    return block_by_hash(**h);
}

namespace {

Error storage_error(const std::string& what, StorageError e) {
    return Error{what + ": " + std::string(to_string(e))};
}

/// Counts the headers stored under the 'h' prefix whose hash is not the canonical one at their number. Works
/// on its own snapshot copy (ChainStore does not expose iteration), so a running node's lock is respected.
Result<uint64_t> count_side_headers(const std::string& datadir) {
    std::error_code ec;
    static int counter = 0;
    const fs::path copy = fs::temp_directory_path(ec) /
                          ("swarm-ledger-scan-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(copy, ec);
    fs::create_directories(copy, ec);
    if (ec) return fail_msg("cannot create " + copy.string());
    for (const auto& entry : fs::directory_iterator(datadir, ec)) {
        if (entry.path().filename() == "LOCK" || !entry.is_regular_file()) continue;
        fs::copy_file(entry.path(), copy / entry.path().filename(), ec);
        if (ec) break;
    }
    struct Cleanup {
        fs::path p;
        ~Cleanup() {
            std::error_code e;
            fs::remove_all(p, e);
        }
    } cleanup{copy};
    if (ec) return fail_msg("cannot copy " + datadir + ": " + ec.message());
    leveldb::DB* raw = nullptr;
    leveldb::Options options;
    const leveldb::Status s = leveldb::DB::Open(options, copy.string(), &raw);
    if (!s.ok()) return fail_msg("cannot open the copy of " + datadir + ": " + s.ToString());
    std::unique_ptr<leveldb::DB> db(raw);
    uint64_t side = 0;
    std::unique_ptr<leveldb::Iterator> it(db->NewIterator(leveldb::ReadOptions()));
    for (it->Seek("h"); it->Valid() && it->key().starts_with("h"); it->Next()) {
        if (it->key().size() != 41) continue;
        std::string ckey = "c" + std::string(it->key().data() + 1, 8);
        std::string canonical;
        const leveldb::Status g = db->Get(leveldb::ReadOptions(), ckey, &canonical);
        if (!g.ok() || canonical != std::string(it->key().data() + 9, 32)) ++side;
    }
    return side;
}

}  // namespace

Result<std::unique_ptr<StoreSource>> StoreSource::open(const std::string& datadir,
                                                       const vm::native::NativeRegistry* natives) {
    StorageOptions options;
    options.read_only = true;
    options.create_if_missing = false;
    auto store = ChainStore::open(datadir, options);
    if (!store) return fail(storage_error("cannot open datadir " + datadir, store.error()));
    std::unique_ptr<StoreSource> s(new StoreSource());
    s->datadir_ = datadir;
    s->store_ = std::move(*store);
    s->natives_ = natives;
    auto head = s->store_->head_hash();
    if (!head) return fail(storage_error("datadir " + datadir, head.error()));
    if (!*head) return fail_msg("datadir " + datadir + " holds no chain (no head block)");
    return s;
}

Result<uint64_t> StoreSource::head_number() {
    auto head = store_->head_hash();
    if (!head) return fail(storage_error("head", head.error()));
    if (!*head) return fail_msg("no head block");
    auto n = store_->block_number(**head);
    if (!n) return fail(storage_error("head number", n.error()));
    if (!*n) return fail_msg("the head block " + (*head)->hex() + " has no number entry");
    return **n;
}

Result<std::optional<Hash>> StoreSource::canonical_hash(uint64_t number) {
    auto h = store_->canonical_hash(number);
    if (!h) return fail(storage_error("canonical hash of block " + std::to_string(number), h.error()));
    return *h;
}

Result<std::optional<Block>> StoreSource::block_by_hash(const Hash& hash) {
    auto b = store_->read_block(hash);
    if (!b) return fail(storage_error("block " + hash.hex(), b.error()));
    return std::move(*b);
}

Result<std::optional<std::vector<Receipt>>> StoreSource::receipts(const Block& block) {
    auto r = store_->read_receipts(block.hash());
    if (!r) return fail(storage_error("receipts of block " + std::to_string(block.header.number), r.error()));
    return std::move(*r);
}

Result<std::optional<TxLocation>> StoreSource::tx_location(const Hash& tx_hash) {
    auto l = store_->tx_location(tx_hash);
    if (!l) return fail(storage_error("transaction " + tx_hash.hex(), l.error()));
    return *l;
}

Result<const State*> StoreSource::state() {
    if (!state_) {
        auto s = store_->load_state();
        if (!s) return fail(storage_error("head state", s.error()));
        state_ = std::move(*s);
    }
    return &*state_;
}

Result<std::optional<State>> StoreSource::head_state() {
    auto s = state();
    if (!s) return fail(s.error());
    return std::optional<State>{**s};
}

Result<AccountInfo> StoreSource::account(const Address& address) {
    auto s = state();
    if (!s) return fail(s.error());
    AccountInfo info;
    if (const Account* a = (*s)->find(address)) {
        info.nonce = a->nonce;
        info.balance = a->balance;
        info.code = *a->code;
    }
    return info;
}

Result<uint256> StoreSource::storage(const Address& address, const uint256& slot) {
    auto s = state();
    if (!s) return fail(s.error());
    return (*s)->get_storage(address, slot);
}

Result<CallResult> StoreSource::call(const Address& to, const bytes& data) {
    auto s = state();
    if (!s) return fail(s.error());
    if (!head_) {
        auto n = head_number();
        if (!n) return fail(n.error());
        auto b = block_by_number(*n);
        if (!b) return fail(b.error());
        if (!*b) return fail_msg("head block missing");
        head_ = (*b)->header;
    }
    // eth_call semantics (as chain/rpc): the head block's environment, zero base fee and gas price (geth's
    // NoBaseFee for calls), the block gas limit as the allowance, a private copy of the state.
    ChainConfig config;
    BlockEnv env = block_env(*head_, config, nullptr);
    env.base_fee = uint256{};
    if (env.natives == nullptr) env.natives = natives_;
    State scratch = **s;
    const Address from{};
    const Account* acc = scratch.find(from);
    Transaction tx;
    tx.type = TxType::kLegacy;
    tx.nonce = acc != nullptr ? acc->nonce : 0;
    tx.gas_limit = head_->gas_limit;
    tx.to = to;
    tx.data = data;
    auto r = transition(scratch, env, tx, from);
    if (!r) return fail_msg("call to " + to.hex() + " cannot start: " + std::string(to_string(r.error())));
    return CallResult{r->status == vm::StatusCode::success, std::move(r->output)};
}

Result<std::optional<uint64_t>> StoreSource::side_block_count() {
    auto n = count_side_headers(datadir_);
    if (!n) return fail(n.error());
    return std::optional<uint64_t>{*n};
}

Result<std::unique_ptr<ChainSource>> open_source(const std::string& location,
                                                 const vm::native::NativeRegistry* natives) {
    if (location.rfind("http://", 0) == 0 || location.rfind("https://", 0) == 0) {
        auto r = RpcSource::open(location);
        if (!r) return fail(r.error());
        return std::unique_ptr<ChainSource>(std::move(*r));
    }
    auto s = StoreSource::open(location, natives);
    if (!s) return fail(s.error());
    return std::unique_ptr<ChainSource>(std::move(*s));
}

Result<Genesis> load_genesis(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail_msg("cannot read genesis file " + path);
    std::stringstream ss;
    ss << in.rdbuf();
    auto g = parse_genesis(ss.str());
    if (!g) return fail_msg("genesis file " + path + ": " + g.error().message);
    return std::move(*g);
}

std::optional<std::string> default_genesis_path(const std::string& datadir) {
    std::error_code ec;
    fs::path dir = fs::absolute(fs::path(datadir), ec).lexically_normal();
    if (!dir.has_filename()) dir = dir.parent_path();  // "data/" -> "data"
    // DIR itself, a devnet's node-<i>/ beside genesis.json, and a swarm run's RUN/node-<i>/data.
    for (const fs::path& p : {dir / "genesis.json", dir.parent_path() / "genesis.json",
                              dir.parent_path().parent_path() / "genesis.json"})
        if (fs::is_regular_file(p, ec)) return p.string();
    return std::nullopt;
}

}  // namespace swarm::chain::ledger
