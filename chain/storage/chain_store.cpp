#include "chain/storage/chain_store.hpp"

#include <leveldb/db.h>
#include <leveldb/iterator.h>
#include <leveldb/write_batch.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <system_error>

#include "chain/state/state_root.hpp"
#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

std::string_view to_string(StorageError e) noexcept {
    switch (e) {
        case StorageError::kIo:
            return "storage I/O error";
        case StorageError::kCorruption:
            return "storage corruption";
        case StorageError::kLocked:
            return "database locked by another process";
        case StorageError::kNotFound:
            return "no database";
        case StorageError::kReadOnly:
            return "store is read-only";
        case StorageError::kInvalid:
            return "invalid commit";
    }
    return "unknown storage error";
}

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kLastBlockKey = "LastBlock";

StorageError from_status(const leveldb::Status& s) noexcept {
    if (s.IsCorruption()) return StorageError::kCorruption;
    if (s.IsNotFound()) return StorageError::kNotFound;
    // LevelDB reports a held lock as an IO error naming the LOCK file.
    if (s.IsIOError() && s.ToString().find("lock") != std::string::npos) return StorageError::kLocked;
    return StorageError::kIo;
}

void append_u64(std::string& k, uint64_t v) {
    for (int i = 7; i >= 0; --i) k.push_back(static_cast<char>(v >> (8 * i)));
}
void append_view(std::string& k, bytes_view b) {
    k.append(reinterpret_cast<const char*>(b.data()), b.size());
}

std::string key_num_hash(char prefix, uint64_t number, const Hash& hash) {
    std::string k(1, prefix);
    append_u64(k, number);
    append_view(k, hash);
    return k;
}
std::string key_hash(char prefix, const Hash& hash) {
    std::string k(1, prefix);
    append_view(k, hash);
    return k;
}
std::string key_num(char prefix, uint64_t number) {
    std::string k(1, prefix);
    append_u64(k, number);
    return k;
}
std::string key_account(const Address& a) {
    std::string k(1, 'a');
    append_view(k, a);
    return k;
}
std::string key_slot(const Address& a, const uint256& slot) {
    std::string k(1, 's');
    append_view(k, a);
    uint8_t buf[32];
    store_be(buf, slot);
    append_view(k, bytes_view{buf, 32});
    return k;
}

leveldb::Slice slice(const bytes& b) {
    return {reinterpret_cast<const char*>(b.data()), b.size()};
}
bytes_view view(const std::string& s) {
    return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

bytes encode_flat_account(const Account& a) {
    rlp::Encoder e;
    e.begin_list().add_uint(a.nonce).add_uint(a.balance).add_string(a.code_hash).end_list();
    return std::move(e).finish();
}

bool same_fields(const Account& a, const Account& b) {
    return a.nonce == b.nonce && a.balance == b.balance && a.code_hash == b.code_hash;
}

// Puts a slot's new value, or deletes the slot when it became zero; nothing when it did not change.
void write_slot(leveldb::WriteBatch& batch, const Address& addr, const uint256& slot, const uint256& now,
                const uint256& before) {
    if (now == before) return;
    if (now)
        batch.Put(key_slot(addr, slot), slice(rlp::encode_uint(now)));
    else
        batch.Delete(key_slot(addr, slot));
}

// Writes the difference between the persisted flat state `old_state` (null: nothing persisted) and
// `new_state`. Iteration order of the unordered account maps does not matter: a batch's effect is the same
// whatever order its independent keys are put in.
void write_state_diff(leveldb::WriteBatch& batch, const State* old_state, const State& new_state) {
    for (const auto& [addr, acc] : new_state.accounts()) {
        const Account* old = old_state != nullptr ? old_state->find(addr) : nullptr;
        if (old == nullptr || !same_fields(*old, acc)) {
            batch.Put(key_account(addr), slice(encode_flat_account(acc)));
            if (!acc.code->empty() && (old == nullptr || old->code_hash != acc.code_hash)) {
                const std::string ck = key_hash('C', acc.code_hash);
                batch.Put(ck, slice(*acc.code));
            }
        }
        // The same storage-trie memo and no write since (chain/state/state_root.hpp): the storage is unchanged,
        // so an untouched contract costs nothing however large its storage.
        if (old != nullptr && acc.storage_memo && acc.storage_memo == old->storage_memo && acc.storage_dirty.empty() &&
            old->storage_dirty.empty())
            continue;
        // The memo was made from the persisted one by writing `changed`: only those slots can differ, so a
        // block costs its writes, not the size of the contract's storage.
        if (old != nullptr && acc.storage_memo && old->storage_memo && acc.storage_dirty.empty() &&
            old->storage_dirty.empty() && acc.storage_memo->base_id == old->storage_memo->id) {
            for (const uint256& slot : acc.storage_memo->changed)
                write_slot(batch, addr, slot, new_state.get_storage(addr, slot), old_state->get_storage(addr, slot));
            continue;
        }
        for (const auto& [slot, value] : acc.storage)
            write_slot(batch, addr, slot, value.current,
                       old != nullptr ? old_state->get_storage(addr, slot) : uint256{});
        if (old != nullptr) {
            for (const auto& [slot, value] : old->storage)
                if (value.current && acc.storage.find(slot) == acc.storage.end()) batch.Delete(key_slot(addr, slot));
        }
    }
    if (old_state == nullptr) return;
    for (const auto& [addr, acc] : old_state->accounts()) {
        if (new_state.find(addr) != nullptr) continue;
        batch.Delete(key_account(addr));
        for (const auto& [slot, value] : acc.storage)
            if (value.current) batch.Delete(key_slot(addr, slot));
    }
}

std::atomic<uint64_t> g_snapshot_counter{0};

// Copies the database files (not LOCK) of `from` into a new directory; returns its path.
Result<std::string, StorageError> copy_snapshot(const std::string& from) {
    std::error_code ec;
    if (!fs::is_directory(from, ec)) return fail(StorageError::kNotFound);
    const fs::path dir = fs::temp_directory_path(ec) / ("swarm-chainstore-ro-" + std::to_string(::getpid()) + "-" +
                                                        std::to_string(g_snapshot_counter.fetch_add(1)));
    if (ec) return fail(StorageError::kIo);
    // A compaction of the live database may delete a file between listing and copying: retry a few times.
    for (int attempt = 0; attempt < 5; ++attempt) {
        fs::remove_all(dir, ec);
        if (!fs::create_directories(dir, ec)) continue;
        // Explicit increment(ec): the range-for form throws, and this library builds without exceptions.
        bool ok = true;
        fs::directory_iterator it(from, ec);
        for (; ok && !ec && it != fs::directory_iterator(); it.increment(ec)) {
            const fs::path file = it->path();
            std::error_code type_ec;
            if (file.filename() == "LOCK" || !it->is_regular_file(type_ec)) continue;
            ok = fs::copy_file(file, dir / file.filename(), type_ec);
        }
        if (ok && !ec) return dir.string();
    }
    fs::remove_all(dir, ec);
    return fail(StorageError::kIo);
}

}  // namespace

Result<std::unique_ptr<ChainStore>, StorageError> ChainStore::open(const std::string& path,
                                                                   const StorageOptions& options) {
    std::unique_ptr<ChainStore> store(new ChainStore());
    store->read_only_ = options.read_only;
    store->sync_ = options.sync;
    std::string dir = path;
    leveldb::Options lo;
    lo.create_if_missing = options.create_if_missing;
    if (options.read_only) {
        auto copy = copy_snapshot(path);
        if (!copy) return fail(copy.error());
        store->snapshot_dir_ = *copy;
        dir = *copy;
        lo.create_if_missing = false;
    }
    leveldb::DB* raw = nullptr;
    const leveldb::Status s = leveldb::DB::Open(lo, dir, &raw);
    if (!s.ok()) {
        // A missing database without create_if_missing is reported as InvalidArgument by LevelDB.
        if (s.IsInvalidArgument()) return fail(StorageError::kNotFound);
        return fail(from_status(s));
    }
    store->db_.reset(raw);
    return store;
}

ChainStore::~ChainStore() {
    db_.reset();
    if (!snapshot_dir_.empty()) {
        std::error_code ec;
        fs::remove_all(snapshot_dir_, ec);
    }
}

Result<void, StorageError> ChainStore::commit(const BlockCommit& c) {
    if (read_only_) return fail(StorageError::kReadOnly);
    if (c.block == nullptr) return fail(StorageError::kInvalid);
    if (c.head && (c.head->new_state == nullptr || c.head->added.empty() || c.head->added.back() != c.block))
        return fail(StorageError::kInvalid);
    const Block& b = *c.block;
    const Hash hash = b.hash();
    const uint64_t number = b.header.number;
    leveldb::WriteBatch batch;
    batch.Put(key_num_hash('h', number, hash), slice(encode_header(b.header)));
    batch.Put(key_num_hash('b', number, hash), slice(encode_body(BlockBody{b.transactions})));
    batch.Put(key_num_hash('r', number, hash), slice(encode_receipts(c.receipts)));
    batch.Put(key_num_hash('t', number, hash), slice(rlp::encode_uint(c.total_difficulty)));
    std::string num_value;
    append_u64(num_value, number);
    batch.Put(key_hash('H', hash), num_value);
    if (c.head) {
        const HeadUpdate& u = *c.head;
        for (const Block* old : u.removed) {
            if (old->header.number > number) batch.Delete(key_num('c', old->header.number));
            for (const Transaction& tx : old->transactions) batch.Delete(key_hash('l', transaction_hash(tx)));
        }
        for (const Block* nb : u.added) {
            const Hash h = nb->hash();
            batch.Put(key_num('c', nb->header.number), leveldb::Slice(reinterpret_cast<const char*>(h.data()), 32));
            for (size_t i = 0; i < nb->transactions.size(); ++i) {
                rlp::Encoder e;
                e.begin_list().add_uint(nb->header.number).add_uint(uint64_t{i}).end_list();
                batch.Put(key_hash('l', transaction_hash(nb->transactions[i])), slice(std::move(e).finish()));
            }
        }
        write_state_diff(batch, u.old_state, *u.new_state);
        // The head pointer moves last, in the same atomic batch.
        batch.Put(std::string(kLastBlockKey), leveldb::Slice(reinterpret_cast<const char*>(hash.data()), 32));
    }
    leveldb::WriteOptions wo;
    wo.sync = sync_;
    const leveldb::Status s = db_->Write(wo, &batch);
    if (!s.ok()) return fail(from_status(s));
    return {};
}

Result<std::optional<std::string>, StorageError> ChainStore::get(const std::string& key) const {
    std::string value;
    const leveldb::Status s = db_->Get(leveldb::ReadOptions(), key, &value);
    if (s.IsNotFound()) return std::optional<std::string>{};
    if (!s.ok()) return fail(from_status(s));
    return std::optional<std::string>{std::move(value)};
}

Result<std::optional<Hash>, StorageError> ChainStore::head_hash() const {
    auto v = get(std::string(kLastBlockKey));
    if (!v) return fail(v.error());
    if (!*v) return std::optional<Hash>{};
    if ((*v)->size() != 32) return fail(StorageError::kCorruption);
    return std::optional<Hash>{Hash::from_view(view(**v))};
}

Result<std::optional<uint64_t>, StorageError> ChainStore::block_number(const Hash& hash) const {
    auto v = get(key_hash('H', hash));
    if (!v) return fail(v.error());
    if (!*v) return std::optional<uint64_t>{};
    if ((*v)->size() != 8) return fail(StorageError::kCorruption);
    uint64_t n = 0;
    for (char c : **v) n = (n << 8) | static_cast<uint8_t>(c);
    return std::optional<uint64_t>{n};
}

Result<std::optional<Hash>, StorageError> ChainStore::canonical_hash(uint64_t number) const {
    auto v = get(key_num('c', number));
    if (!v) return fail(v.error());
    if (!*v) return std::optional<Hash>{};
    if ((*v)->size() != 32) return fail(StorageError::kCorruption);
    return std::optional<Hash>{Hash::from_view(view(**v))};
}

Result<std::optional<Header>, StorageError> ChainStore::read_header(const Hash& hash) const {
    auto n = block_number(hash);
    if (!n) return fail(n.error());
    if (!*n) return std::optional<Header>{};
    auto v = get(key_num_hash('h', **n, hash));
    if (!v) return fail(v.error());
    if (!*v) return std::optional<Header>{};
    auto h = decode_header(view(**v));
    if (!h) return fail(StorageError::kCorruption);
    return std::optional<Header>{std::move(*h)};
}

Result<std::optional<Block>, StorageError> ChainStore::read_block(const Hash& hash) const {
    auto h = read_header(hash);
    if (!h) return fail(h.error());
    if (!*h) return std::optional<Block>{};
    auto v = get(key_num_hash('b', (*h)->number, hash));
    if (!v) return fail(v.error());
    if (!*v) return std::optional<Block>{};
    auto body = decode_body(view(**v));
    if (!body) return fail(StorageError::kCorruption);
    return std::optional<Block>{Block{std::move(**h), std::move(body->transactions)}};
}

Result<std::optional<std::vector<Receipt>>, StorageError> ChainStore::read_receipts(const Hash& hash) const {
    using R = std::optional<std::vector<Receipt>>;
    auto n = block_number(hash);
    if (!n) return fail(n.error());
    if (!*n) return R{};
    auto v = get(key_num_hash('r', **n, hash));
    if (!v) return fail(v.error());
    if (!*v) return R{};
    auto receipts = decode_receipts(view(**v));
    if (!receipts) return fail(StorageError::kCorruption);
    return R{std::move(*receipts)};
}

Result<std::optional<uint256>, StorageError> ChainStore::total_difficulty(const Hash& hash) const {
    auto n = block_number(hash);
    if (!n) return fail(n.error());
    if (!*n) return std::optional<uint256>{};
    auto v = get(key_num_hash('t', **n, hash));
    if (!v) return fail(v.error());
    if (!*v) return std::optional<uint256>{};
    auto item = rlp::decode_single(view(**v));
    if (!item || item->is_list) return fail(StorageError::kCorruption);
    auto td = rlp::parse_uint256(item->payload);
    if (!td) return fail(StorageError::kCorruption);
    return std::optional<uint256>{*td};
}

Result<std::optional<TxLocation>, StorageError> ChainStore::tx_location(const Hash& tx_hash) const {
    auto v = get(key_hash('l', tx_hash));
    if (!v) return fail(v.error());
    if (!*v) return std::optional<TxLocation>{};
    auto r = rlp::Reader::open_list(view(**v));
    if (!r) return fail(StorageError::kCorruption);
    auto number = r->read_uint64();
    auto index = r->read_uint64();
    if (!number || !index || !r->finish()) return fail(StorageError::kCorruption);
    return std::optional<TxLocation>{TxLocation{*number, *index}};
}

Result<State, StorageError> ChainStore::load_state() const {
    struct Flat {
        uint64_t nonce = 0;
        uint256 balance;
        Hash code_hash;
        std::map<uint256, uint256> storage;
    };
    std::map<Address, Flat> accounts;
    std::unique_ptr<leveldb::Iterator> it(db_->NewIterator(leveldb::ReadOptions()));
    for (it->Seek("a"); it->Valid() && it->key().starts_with("a"); it->Next()) {
        if (it->key().size() != 21) return fail(StorageError::kCorruption);
        const Address addr = Address::from_view(bytes_view{reinterpret_cast<const uint8_t*>(it->key().data()) + 1, 20});
        const bytes_view value{reinterpret_cast<const uint8_t*>(it->value().data()), it->value().size()};
        auto r = rlp::Reader::open_list(value);
        if (!r) return fail(StorageError::kCorruption);
        auto nonce = r->read_uint64();
        auto balance = r->read_uint256();
        auto code_hash = r->read_hash();
        if (!nonce || !balance || !code_hash || !r->finish()) return fail(StorageError::kCorruption);
        accounts[addr] = Flat{*nonce, *balance, *code_hash, {}};
    }
    for (it->Seek("s"); it->Valid() && it->key().starts_with("s"); it->Next()) {
        if (it->key().size() != 53) return fail(StorageError::kCorruption);
        const auto* k = reinterpret_cast<const uint8_t*>(it->key().data());
        const Address addr = Address::from_view(bytes_view{k + 1, 20});
        auto acc = accounts.find(addr);
        if (acc == accounts.end()) return fail(StorageError::kCorruption);
        auto item =
            rlp::decode_single(bytes_view{reinterpret_cast<const uint8_t*>(it->value().data()), it->value().size()});
        if (!item || item->is_list) return fail(StorageError::kCorruption);
        auto value = rlp::parse_uint256(item->payload);
        if (!value) return fail(StorageError::kCorruption);
        acc->second.storage[load_be32(k + 21)] = *value;
    }
    if (!it->status().ok()) return fail(from_status(it->status()));
    State state;
    for (const auto& [addr, flat] : accounts) {
        bytes code;
        if (flat.code_hash != kEmptyCodeHash) {
            auto v = get(key_hash('C', flat.code_hash));
            if (!v) return fail(v.error());
            if (!*v) return fail(StorageError::kCorruption);
            code = bytes(view(**v));
            if (keccak256(code) != flat.code_hash) return fail(StorageError::kCorruption);
        }
        state.put_account(addr, flat.nonce, flat.balance, std::move(code), flat.storage);
    }
    return state;
}

}  // namespace swarm::chain
