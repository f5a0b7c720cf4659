#include "chain/types/transaction.hpp"

#include <limits>

#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

std::string_view to_string(TxError e) noexcept {
    switch (e) {
        case TxError::kEmptyInput:
            return "empty input";
        case TxError::kMalformedRlp:
            return "malformed RLP";
        case TxError::kNotAList:
            return "expected an RLP list";
        case TxError::kWrongFieldCount:
            return "wrong number of fields";
        case TxError::kFieldIsList:
            return "a scalar field is a list";
        case TxError::kLeadingZeros:
            return "integer with leading zeros";
        case TxError::kIntegerOverflow:
            return "integer out of range";
        case TxError::kBadAddress:
            return "recipient is not 20 bytes";
        case TxError::kBadAccessList:
            return "malformed access list";
        case TxError::kBadBlobHash:
            return "blob versioned hash is not 32 bytes";
        case TxError::kTrailingBytes:
            return "trailing bytes after the transaction";
        case TxError::kUnsupportedType:
            return "unsupported transaction type";
        case TxError::kInvalidV:
            return "invalid v / y-parity";
        case TxError::kInvalidSignature:
            return "invalid signature values";
        case TxError::kRecoveryFailed:
            return "signature recovery failed";
        case TxError::kWrongChainId:
            return "wrong chain id";
        case TxError::kIntrinsicGasTooLow:
            return "gas limit below intrinsic gas";
        case TxError::kInitcodeTooLarge:
            return "initcode too large";
        case TxError::kPriorityFeeAboveMaxFee:
            return "max priority fee above max fee";
        case TxError::kGasLimitPriceOverflow:
            return "gas limit * max fee overflows";
        case TxError::kNonceTooBig:
            return "nonce at or above 2^64 - 1";
    }
    return "unknown transaction error";
}

namespace {

TxError from_rlp(rlp::RlpError e) noexcept {
    switch (e) {
        case rlp::RlpError::kLeadingZeroInteger:
            return TxError::kLeadingZeros;
        case rlp::RlpError::kIntegerOverflow:
            return TxError::kIntegerOverflow;
        case rlp::RlpError::kExpectedString:
            return TxError::kFieldIsList;
        case rlp::RlpError::kExpectedList:
            return TxError::kNotAList;
        case rlp::RlpError::kEndOfList:
            return TxError::kWrongFieldCount;
        default:
            return TxError::kMalformedRlp;
    }
}

/// Reads the fields of one transaction list in order; the first failure sticks in error().
class FieldReader {
  public:
    explicit FieldReader(rlp::Reader reader) noexcept : r_(reader) {}

    TxError error() const noexcept { return error_; }

    bool u64(uint64_t& out) noexcept { return take(r_.read_uint64(), out); }
    bool u256(uint256& out) noexcept { return take(r_.read_uint256(), out); }
    bool string(bytes& out) noexcept {
        bytes_view v;
        if (!take(r_.read_string(), v)) return false;
        out.assign(v);
        return true;
    }
    bool to(std::optional<Address>& out, bool allow_create) noexcept {
        bytes_view v;
        if (!take(r_.read_string(), v)) return false;
        if (v.empty() && allow_create) {
            out.reset();
            return true;
        }
        if (v.size() != 20) return set(TxError::kBadAddress);
        out = Address::from_view(v);
        return true;
    }
    bool access_list(AccessList& out) noexcept {
        rlp::Reader list{{}};
        if (!take(r_.read_list(), list)) return false;
        while (!list.at_end()) {
            auto entry = list.read_list();
            if (!entry)
                return set(entry.error() == rlp::RlpError::kExpectedList ? TxError::kBadAccessList
                                                                         : from_rlp(entry.error()));
            AccessListEntry e;
            auto addr = entry->read_fixed(20);
            if (!addr) return set(bad_access_list(addr.error()));
            e.address = Address::from_view(*addr);
            auto keys = entry->read_list();
            if (!keys) return set(bad_access_list(keys.error()));
            while (!keys->at_end()) {
                auto key = keys->read_fixed(32);
                if (!key) return set(bad_access_list(key.error()));
                e.storage_keys.push_back(Hash::from_view(*key));
            }
            if (!entry->finish()) return set(TxError::kBadAccessList);
            out.push_back(std::move(e));
        }
        return true;
    }
    bool hashes(std::vector<Hash>& out) noexcept {
        rlp::Reader list{{}};
        if (!take(r_.read_list(), list)) return false;
        while (!list.at_end()) {
            auto h = list.read_fixed(32);
            if (!h)
                return set(h.error() == rlp::RlpError::kWrongSize || h.error() == rlp::RlpError::kExpectedString
                               ? TxError::kBadBlobHash
                               : from_rlp(h.error()));
            out.push_back(Hash::from_view(*h));
        }
        return true;
    }
    bool finish() noexcept {
        if (r_.finish()) return true;
        return set(TxError::kWrongFieldCount);
    }

  private:
    static TxError bad_access_list(rlp::RlpError e) noexcept {
        switch (e) {
            case rlp::RlpError::kWrongSize:
            case rlp::RlpError::kExpectedString:
            case rlp::RlpError::kExpectedList:
            case rlp::RlpError::kEndOfList:
                return TxError::kBadAccessList;
            default:
                return from_rlp(e);
        }
    }
    template <class T, class U>
    bool take(Result<T, rlp::RlpError>&& r, U& out) noexcept {
        if (!r) return set(from_rlp(r.error()));
        out = std::move(*r);
        return true;
    }
    bool set(TxError e) noexcept {
        error_ = e;
        return false;
    }

    rlp::Reader r_;
    TxError error_ = TxError::kMalformedRlp;
};

/// Legacy v: 27/28 (unprotected) or 35 + 2 * chain_id + y (EIP-155).
bool split_legacy_v(const uint256& v, Transaction& tx) noexcept {
    if (v == 27 || v == 28) {
        tx.chain_id.reset();
        tx.y_parity = static_cast<uint8_t>(v.low64() - 27);
        return true;
    }
    if (v < 35) return false;
    const uint256 rest = v - 35;
    const uint256 chain = rest >> 1;
    if (!chain.fits64()) return false;
    tx.chain_id = chain.low64();
    tx.y_parity = static_cast<uint8_t>(rest.low64() & 1);
    return true;
}

uint256 legacy_v(const Transaction& tx) noexcept {
    if (!tx.chain_id) return uint256{27 + uint64_t{tx.y_parity}};
    return uint256{*tx.chain_id} * 2 + 35 + tx.y_parity;
}

Result<Transaction, TxError> decode_legacy(bytes_view encoded) noexcept {
    auto reader = rlp::Reader::open_list(encoded);
    if (!reader) {
        if (reader.error() == rlp::RlpError::kTrailingBytes) return fail(TxError::kTrailingBytes);
        return fail(from_rlp(reader.error()));
    }
    Transaction tx;
    tx.type = TxType::kLegacy;
    FieldReader f{*reader};
    uint256 v;
    if (!(f.u64(tx.nonce) && f.u256(tx.max_fee_per_gas) && f.u64(tx.gas_limit) && f.to(tx.to, true) &&
          f.u256(tx.value) && f.string(tx.data) && f.u256(v) && f.u256(tx.r) && f.u256(tx.s) && f.finish()))
        return fail(f.error());
    tx.max_priority_fee_per_gas = tx.max_fee_per_gas;
    if (!split_legacy_v(v, tx)) return fail(TxError::kInvalidV);
    return tx;
}

Result<Transaction, TxError> decode_typed(TxType type, bytes_view payload) noexcept {
    auto reader = rlp::Reader::open_list(payload);
    if (!reader) {
        if (reader.error() == rlp::RlpError::kTrailingBytes) return fail(TxError::kTrailingBytes);
        return fail(from_rlp(reader.error()));
    }
    Transaction tx;
    tx.type = type;
    FieldReader f{*reader};
    uint64_t chain_id = 0;
    uint64_t y_parity = 0;
    bool ok = f.u64(chain_id) && f.u64(tx.nonce);
    if (type == TxType::kAccessList) {
        ok = ok && f.u256(tx.max_fee_per_gas);
        tx.max_priority_fee_per_gas = tx.max_fee_per_gas;
    } else {
        ok = ok && f.u256(tx.max_priority_fee_per_gas) && f.u256(tx.max_fee_per_gas);
    }
    ok = ok && f.u64(tx.gas_limit) && f.to(tx.to, type != TxType::kBlob) && f.u256(tx.value) && f.string(tx.data) &&
         f.access_list(tx.access_list);
    if (type == TxType::kBlob) ok = ok && f.u256(tx.max_fee_per_blob_gas) && f.hashes(tx.blob_versioned_hashes);
    ok = ok && f.u64(y_parity) && f.u256(tx.r) && f.u256(tx.s) && f.finish();
    if (!ok) return fail(f.error());
    if (y_parity > 1) return fail(TxError::kInvalidV);
    tx.chain_id = chain_id;
    tx.y_parity = static_cast<uint8_t>(y_parity);
    return tx;
}

void add_access_list(rlp::Encoder& e, const AccessList& list) {
    e.begin_list();
    for (const auto& entry : list) {
        e.begin_list().add_string(entry.address.view()).begin_list();
        for (const auto& key : entry.storage_keys) e.add_string(key.view());
        e.end_list().end_list();
    }
    e.end_list();
}

/// The fields shared by encoding and signing; `signed_form` appends the signature.
bytes encode_fields(const Transaction& tx, bool signed_form) {
    rlp::Encoder e;
    const bytes_view to = tx.to ? tx.to->view() : bytes_view{};
    e.begin_list();
    if (tx.type == TxType::kLegacy) {
        e.add_uint(tx.nonce).add_uint(tx.max_fee_per_gas).add_uint(tx.gas_limit).add_string(to).add_uint(tx.value);
        e.add_string(tx.data);
        if (signed_form) {
            e.add_uint(legacy_v(tx)).add_uint(tx.r).add_uint(tx.s);
        } else if (tx.chain_id) {
            // EIP-155: the signing hash commits to (chain_id, 0, 0).
            e.add_uint(*tx.chain_id).add_uint(uint64_t{0}).add_uint(uint64_t{0});
        }
        e.end_list();
        return std::move(e).finish();
    }
    e.add_uint(tx.chain_id.value_or(0)).add_uint(tx.nonce);
    if (tx.type == TxType::kAccessList)
        e.add_uint(tx.max_fee_per_gas);
    else
        e.add_uint(tx.max_priority_fee_per_gas).add_uint(tx.max_fee_per_gas);
    e.add_uint(tx.gas_limit).add_string(to).add_uint(tx.value).add_string(tx.data);
    add_access_list(e, tx.access_list);
    if (tx.type == TxType::kBlob) {
        e.add_uint(tx.max_fee_per_blob_gas).begin_list();
        for (const auto& h : tx.blob_versioned_hashes) e.add_string(h.view());
        e.end_list();
    }
    if (signed_form) e.add_uint(uint64_t{tx.y_parity}).add_uint(tx.r).add_uint(tx.s);
    e.end_list();
    bytes out;
    out.push_back(static_cast<uint8_t>(tx.type));
    out += std::move(e).finish();
    return out;
}

}  // namespace

Result<Transaction, TxError> decode_transaction(bytes_view encoded) noexcept {
    if (encoded.empty()) return fail(TxError::kEmptyInput);
    const uint8_t first = encoded[0];
    // EIP-2718: a first byte >= 0xc0 is an RLP list (legacy); 0x00..0x7f is a type byte.
    if (first >= 0xc0) return decode_legacy(encoded);
    if (first >= 0x80) return fail(TxError::kNotAList);
    if (first == 0 || first > static_cast<uint8_t>(TxType::kBlob)) return fail(TxError::kUnsupportedType);
    return decode_typed(static_cast<TxType>(first), encoded.substr(1));
}

bytes encode_transaction(const Transaction& tx) {
    return encode_fields(tx, true);
}

Hash signing_hash(const Transaction& tx) {
    return keccak256(encode_fields(tx, false));
}

Hash transaction_hash(const Transaction& tx) {
    return keccak256(encode_fields(tx, true));
}

Result<Address, TxError> recover_sender(const Transaction& tx) noexcept {
    // EIP-2: transaction signatures need s <= n/2.
    if (!tx.r || tx.r >= kSecp256k1N || !tx.s || tx.s > kSecp256k1HalfN) return fail(TxError::kInvalidSignature);
    const Signature sig{tx.r, tx.s, tx.y_parity};
    auto addr = recover_address(signing_hash(tx), sig, LowS::kRequire);
    if (!addr) {
        switch (addr.error()) {
            case CryptoError::kRecoveryFailed:
                return fail(TxError::kRecoveryFailed);
            default:
                return fail(TxError::kInvalidSignature);
        }
    }
    return *addr;
}

Result<void, CryptoError> sign_transaction(Transaction& tx, const PrivateKey& key) noexcept {
    auto sig = key.sign(signing_hash(tx));
    if (!sig) return fail(sig.error());
    tx.r = sig->r;
    tx.s = sig->s;
    tx.y_parity = sig->recovery_id;
    return {};
}

uint64_t intrinsic_gas(const Transaction& tx) noexcept {
    // Every term is far below 2^64 for any transaction that fits in memory; sums are still checked.
    constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
    uint64_t gas = 21000;
    if (tx.is_create()) gas += 32000;
    uint64_t zeros = 0;
    for (uint8_t b : tx.data) zeros += b == 0 ? 1 : 0;
    const uint64_t nonzeros = tx.data.size() - zeros;
    gas += zeros * 4 + nonzeros * 16;  // EIP-2028
    uint64_t keys = 0;
    for (const auto& entry : tx.access_list) keys += entry.storage_keys.size();
    gas += tx.access_list.size() * 2400 + keys * 1900;            // EIP-2930
    if (tx.is_create()) gas += 2 * ((tx.data.size() + 31) / 32);  // EIP-3860
    return gas < 21000 ? kMax : gas;
}

Result<void, TxError> check_transaction(const Transaction& tx, std::optional<uint64_t> chain_id) noexcept {
    if (chain_id && tx.chain_id && *tx.chain_id != *chain_id) return fail(TxError::kWrongChainId);
    if (tx.nonce == std::numeric_limits<uint64_t>::max()) return fail(TxError::kNonceTooBig);
    if (tx.max_priority_fee_per_gas > tx.max_fee_per_gas) return fail(TxError::kPriorityFeeAboveMaxFee);
    const uint512 product = mul_full(uint256{tx.gas_limit}, tx.max_fee_per_gas);
    if (product.w[4] | product.w[5] | product.w[6] | product.w[7]) return fail(TxError::kGasLimitPriceOverflow);
    if (intrinsic_gas(tx) > tx.gas_limit) return fail(TxError::kIntrinsicGasTooLow);
    // EIP-3860: initcode is at most 2 * 24,576 bytes.
    if (tx.is_create() && tx.data.size() > 49152) return fail(TxError::kInitcodeTooLarge);
    return {};
}

}  // namespace swarm::chain
