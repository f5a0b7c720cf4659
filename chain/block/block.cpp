#include "chain/block/block.hpp"

#include <cstring>

#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

std::string_view to_string(BlockCodecError e) noexcept {
    switch (e) {
        case BlockCodecError::kMalformedRlp:
            return "malformed RLP";
        case BlockCodecError::kWrongFieldCount:
            return "wrong field count";
        case BlockCodecError::kBadTransaction:
            return "bad transaction";
        case BlockCodecError::kBadReceipt:
            return "bad receipt";
        case BlockCodecError::kNonEmptyOmmers:
            return "ommers or withdrawals present";
    }
    return "unknown block codec error";
}

namespace {

void add_header(rlp::Encoder& e, const Header& h) {
    e.begin_list()
        .add_string(h.parent_hash)
        .add_string(h.ommers_hash)
        .add_string(h.coinbase)
        .add_string(h.state_root)
        .add_string(h.transactions_root)
        .add_string(h.receipts_root)
        .add_string(bytes_view{h.logs_bloom.bytes.data(), h.logs_bloom.bytes.size()})
        .add_uint(h.difficulty)
        .add_uint(h.number)
        .add_uint(h.gas_limit)
        .add_uint(h.gas_used)
        .add_uint(h.timestamp)
        .add_string(h.extra_data)
        .add_string(h.mix_hash)
        .add_string(bytes_view{h.nonce.data(), h.nonce.size()})
        .add_uint(h.base_fee_per_gas)
        .add_string(h.withdrawals_root)
        .add_uint(h.blob_gas_used)
        .add_uint(h.excess_blob_gas)
        .add_string(h.parent_beacon_block_root)
        .end_list();
}

// Maps any RLP failure to one codec error; the field that failed is not needed by callers.
#define SWARM_TRY_RLP(var, expr)                                                                                     \
    auto var##_r = (expr);                                                                                           \
    if (!var##_r) {                                                                                                  \
        return fail(var##_r.error() == rlp::RlpError::kEndOfList || var##_r.error() == rlp::RlpError::kTrailingBytes \
                        ? BlockCodecError::kWrongFieldCount                                                          \
                        : BlockCodecError::kMalformedRlp);                                                           \
    }                                                                                                                \
    auto var = *var##_r

Result<Header, BlockCodecError> read_header(rlp::Reader r) noexcept {
    Header h;
    SWARM_TRY_RLP(parent, r.read_hash());
    SWARM_TRY_RLP(ommers, r.read_hash());
    SWARM_TRY_RLP(coinbase, r.read_address());
    SWARM_TRY_RLP(state, r.read_hash());
    SWARM_TRY_RLP(txs, r.read_hash());
    SWARM_TRY_RLP(receipts, r.read_hash());
    SWARM_TRY_RLP(bloom, r.read_fixed(256));
    SWARM_TRY_RLP(difficulty, r.read_uint256());
    SWARM_TRY_RLP(number, r.read_uint64());
    SWARM_TRY_RLP(gas_limit, r.read_uint64());
    SWARM_TRY_RLP(gas_used, r.read_uint64());
    SWARM_TRY_RLP(timestamp, r.read_uint64());
    SWARM_TRY_RLP(extra, r.read_string());
    SWARM_TRY_RLP(mix, r.read_hash());
    SWARM_TRY_RLP(nonce, r.read_fixed(8));
    SWARM_TRY_RLP(base_fee, r.read_uint256());
    SWARM_TRY_RLP(withdrawals, r.read_hash());
    SWARM_TRY_RLP(blob_gas, r.read_uint64());
    SWARM_TRY_RLP(excess, r.read_uint64());
    SWARM_TRY_RLP(beacon, r.read_hash());
    if (!r.finish()) return fail(BlockCodecError::kWrongFieldCount);
    h.parent_hash = parent;
    h.ommers_hash = ommers;
    h.coinbase = coinbase;
    h.state_root = state;
    h.transactions_root = txs;
    h.receipts_root = receipts;
    std::memcpy(h.logs_bloom.bytes.data(), bloom.data(), 256);
    h.difficulty = difficulty;
    h.number = number;
    h.gas_limit = gas_limit;
    h.gas_used = gas_used;
    h.timestamp = timestamp;
    h.extra_data = bytes(extra);
    h.mix_hash = mix;
    std::memcpy(h.nonce.data(), nonce.data(), 8);
    h.base_fee_per_gas = base_fee;
    h.withdrawals_root = withdrawals;
    h.blob_gas_used = blob_gas;
    h.excess_blob_gas = excess;
    h.parent_beacon_block_root = beacon;
    return h;
}

Result<std::vector<Transaction>, BlockCodecError> read_transactions(rlp::Reader list) noexcept {
    std::vector<Transaction> txs;
    while (!list.at_end()) {
        SWARM_TRY_RLP(item, list.next());
        bytes_view encoded;
        if (item.is_list) {
            encoded = item.encoded;
        } else {
            // EIP-2718: a typed transaction is an RLP string whose first byte is the type (below 0x80).
            if (item.payload.empty() || item.payload[0] >= 0x80) return fail(BlockCodecError::kBadTransaction);
            encoded = item.payload;
        }
        auto tx = decode_transaction(encoded);
        if (!tx) return fail(BlockCodecError::kBadTransaction);
        txs.push_back(std::move(*tx));
    }
    return txs;
}

// Ommers and withdrawals: both must be present and empty.
Result<void, BlockCodecError> read_empty_tail(rlp::Reader& r) noexcept {
    for (int i = 0; i < 2; ++i) {
        SWARM_TRY_RLP(list, r.read_list());
        if (!list.at_end()) return fail(BlockCodecError::kNonEmptyOmmers);
    }
    if (!r.finish()) return fail(BlockCodecError::kWrongFieldCount);
    return {};
}

Result<Log, BlockCodecError> read_log(rlp::Reader r) noexcept {
    Log log;
    SWARM_TRY_RLP(address, r.read_address());
    SWARM_TRY_RLP(topics, r.read_list());
    while (!topics.at_end()) {
        SWARM_TRY_RLP(topic, topics.read_hash());
        log.topics.push_back(topic);
    }
    SWARM_TRY_RLP(data, r.read_string());
    if (!r.finish()) return fail(BlockCodecError::kWrongFieldCount);
    log.address = address;
    log.data = bytes(data);
    return log;
}

}  // namespace

Hash Header::hash() const {
    return keccak256(encode_header(*this));
}

bytes encode_header(const Header& header) {
    rlp::Encoder e;
    add_header(e, header);
    return std::move(e).finish();
}

Result<Header, BlockCodecError> decode_header(bytes_view encoded) noexcept {
    auto r = rlp::Reader::open_list(encoded);
    if (!r) return fail(BlockCodecError::kMalformedRlp);
    return read_header(*r);
}

void append_transaction_item(rlp::Encoder& e, const Transaction& tx) {
    const bytes enc = encode_transaction(tx);
    if (tx.type == TxType::kLegacy)
        e.add_raw(enc);
    else
        e.add_string(enc);
}

bytes encode_body(const BlockBody& body) {
    rlp::Encoder e;
    e.begin_list().begin_list();
    for (const Transaction& tx : body.transactions) append_transaction_item(e, tx);
    e.end_list().begin_list().end_list().begin_list().end_list().end_list();
    return std::move(e).finish();
}

Result<BlockBody, BlockCodecError> decode_body(bytes_view encoded) noexcept {
    auto r = rlp::Reader::open_list(encoded);
    if (!r) return fail(BlockCodecError::kMalformedRlp);
    SWARM_TRY_RLP(list, r->read_list());
    auto txs = read_transactions(list);
    if (!txs) return fail(txs.error());
    if (auto t = read_empty_tail(*r); !t) return fail(t.error());
    return BlockBody{std::move(*txs)};
}

bytes encode_block(const Block& block) {
    rlp::Encoder e;
    e.begin_list();
    add_header(e, block.header);
    e.begin_list();
    for (const Transaction& tx : block.transactions) append_transaction_item(e, tx);
    e.end_list().begin_list().end_list().begin_list().end_list().end_list();
    return std::move(e).finish();
}

Result<Block, BlockCodecError> decode_block(bytes_view encoded) noexcept {
    auto r = rlp::Reader::open_list(encoded);
    if (!r) return fail(BlockCodecError::kMalformedRlp);
    SWARM_TRY_RLP(hdr_list, r->read_list());
    auto header = read_header(hdr_list);
    if (!header) return fail(header.error());
    SWARM_TRY_RLP(list, r->read_list());
    auto txs = read_transactions(list);
    if (!txs) return fail(txs.error());
    if (auto t = read_empty_tail(*r); !t) return fail(t.error());
    return Block{std::move(*header), std::move(*txs)};
}

bytes encode_receipts(std::span<const Receipt> receipts) {
    rlp::Encoder e;
    e.begin_list();
    for (const Receipt& receipt : receipts) {
        const bytes enc = encode_receipt(receipt);
        if (receipt.type == TxType::kLegacy)
            e.add_raw(enc);
        else
            e.add_string(enc);
    }
    e.end_list();
    return std::move(e).finish();
}

Result<Receipt, BlockCodecError> decode_receipt(bytes_view encoded) noexcept {
    Receipt receipt;
    if (!encoded.empty() && encoded[0] < 0x80) {
        if (encoded[0] < 1 || encoded[0] > 3) return fail(BlockCodecError::kBadReceipt);
        receipt.type = static_cast<TxType>(encoded[0]);
        encoded.remove_prefix(1);
    }
    auto r = rlp::Reader::open_list(encoded);
    if (!r) return fail(BlockCodecError::kBadReceipt);
    SWARM_TRY_RLP(status, r->read_uint64());
    if (status > 1) return fail(BlockCodecError::kBadReceipt);
    SWARM_TRY_RLP(cumulative, r->read_uint64());
    SWARM_TRY_RLP(bloom, r->read_fixed(256));
    SWARM_TRY_RLP(logs, r->read_list());
    while (!logs.at_end()) {
        SWARM_TRY_RLP(log_list, logs.read_list());
        auto log = read_log(log_list);
        if (!log) return fail(log.error());
        receipt.logs.push_back(std::move(*log));
    }
    if (!r->finish()) return fail(BlockCodecError::kWrongFieldCount);
    receipt.success = status == 1;
    receipt.cumulative_gas_used = cumulative;
    std::memcpy(receipt.bloom.bytes.data(), bloom.data(), 256);
    return receipt;
}

Result<std::vector<Receipt>, BlockCodecError> decode_receipts(bytes_view encoded) noexcept {
    auto r = rlp::Reader::open_list(encoded);
    if (!r) return fail(BlockCodecError::kMalformedRlp);
    std::vector<Receipt> out;
    while (!r->at_end()) {
        SWARM_TRY_RLP(item, r->next());
        bytes_view enc = item.encoded;
        if (!item.is_list) {
            if (item.payload.empty() || item.payload[0] >= 0x80) return fail(BlockCodecError::kBadReceipt);
            enc = item.payload;
        }
        auto receipt = decode_receipt(enc);
        if (!receipt) return fail(receipt.error());
        out.push_back(std::move(*receipt));
    }
    return out;
}

#undef SWARM_TRY_RLP

Hash transactions_root(std::span<const Transaction> transactions) {
    std::vector<bytes> items;
    items.reserve(transactions.size());
    for (const Transaction& tx : transactions) items.push_back(encode_transaction(tx));
    return ordered_trie_root(items);
}

Hash receipts_root(std::span<const Receipt> receipts) {
    std::vector<bytes> items;
    items.reserve(receipts.size());
    for (const Receipt& receipt : receipts) items.push_back(encode_receipt(receipt));
    return ordered_trie_root(items);
}

Bloom block_bloom(std::span<const Receipt> receipts) noexcept {
    Bloom bloom;
    for (const Receipt& receipt : receipts) bloom |= receipt.bloom;
    return bloom;
}

}  // namespace swarm::chain
