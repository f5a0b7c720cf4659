#pragma once
/// Ethereum transactions as of Cancun: legacy (with or without EIP-155 replay protection), EIP-2930
/// access-list (type 1), EIP-1559 dynamic-fee (type 2) and EIP-4844 blob (type 3) transactions, in their
/// canonical encoding (a legacy RLP list, or `type || rlp(payload)` per EIP-2718).
///
/// Decoding is strict: every malformed input (truncated or oversized RLP, leading zeros, wrong field
/// counts or sizes, out-of-range integers, bad signature values) is a TxError, never a crash. Pure
/// functions, thread-safe.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::chain {

enum class TxType : uint8_t {
    kLegacy = 0,
    kAccessList = 1,  ///< EIP-2930
    kDynamicFee = 2,  ///< EIP-1559
    kBlob = 3,        ///< EIP-4844
};

/// Why bytes are not a valid transaction, or why a transaction fails the checks that need no state.
enum class [[nodiscard]] TxError : uint8_t{
    kEmptyInput,
    kMalformedRlp,            ///< not canonical RLP: truncated, oversized lengths, non-canonical headers
    kNotAList,                ///< the transaction (or a list field) is an RLP string
    kWrongFieldCount,         ///< too few or too many fields
    kFieldIsList,             ///< a scalar field is an RLP list
    kLeadingZeros,            ///< an integer field with leading zero bytes
    kIntegerOverflow,         ///< nonce, gas limit or chain id over 64 bits; another integer over 256 bits
    kBadAddress,              ///< `to` is neither empty (creation) nor 20 bytes; blob transactions need 20
    kBadAccessList,           ///< an access-list address not 20 bytes or a storage key not 32 bytes
    kBadBlobHash,             ///< a blob versioned hash that is not 32 bytes
    kTrailingBytes,           ///< bytes after the transaction
    kUnsupportedType,         ///< an EIP-2718 type other than 1, 2, 3
    kInvalidV,                ///< legacy v not 27, 28 or 35 + 2 * chain_id + {0, 1}; y-parity not 0 or 1
    kInvalidSignature,        ///< r or s zero or not below the group order, or s above n/2 (EIP-2)
    kRecoveryFailed,          ///< no public key matches the signature
    kWrongChainId,            ///< replay protection names another chain
    kIntrinsicGasTooLow,      ///< gas limit below the intrinsic gas
    kInitcodeTooLarge,        ///< EIP-3860: creation data over 49,152 bytes
    kPriorityFeeAboveMaxFee,  ///< EIP-1559: max_priority_fee_per_gas > max_fee_per_gas
    kGasLimitPriceOverflow,   ///< gas_limit * max_fee_per_gas does not fit in 256 bits
    kNonceTooBig,             ///< EIP-2681: the nonce must be below 2^64 - 1
};

/// A short English description.
std::string_view to_string(TxError e) noexcept;

/// One EIP-2930 access-list entry.
struct AccessListEntry {
    Address address;
    std::vector<Hash> storage_keys;
    friend bool operator==(const AccessListEntry&, const AccessListEntry&) = default;
};
using AccessList = std::vector<AccessListEntry>;

/// All transaction types in one struct; fields a type does not have are zero/empty. For legacy and
/// type-1 transactions the gas price is stored in both max_fee_per_gas and max_priority_fee_per_gas.
struct Transaction {
    TxType type = TxType::kLegacy;
    /// EIP-155 / typed chain id; nullopt only for unprotected legacy transactions (v = 27 or 28).
    std::optional<uint64_t> chain_id;
    uint64_t nonce = 0;
    uint256 max_priority_fee_per_gas;
    uint256 max_fee_per_gas;
    uint64_t gas_limit = 0;
    /// nullopt: contract creation.
    std::optional<Address> to;
    uint256 value;
    bytes data;
    AccessList access_list;
    uint256 max_fee_per_blob_gas;
    std::vector<Hash> blob_versioned_hashes;
    /// The signature: recovery id (y parity) 0 or 1, r and s.
    uint8_t y_parity = 0;
    uint256 r;
    uint256 s;

    /// The gas price of legacy and type-1 transactions.
    const uint256& gas_price() const noexcept { return max_fee_per_gas; }
    bool is_create() const noexcept { return !to.has_value(); }

    friend bool operator==(const Transaction&, const Transaction&) = default;
};

/// Decodes the canonical encoding: an RLP list (legacy) or a type byte 0x01..0x03 followed by the RLP
/// list of that type's fields. Checks encodings and value ranges, not the signature's validity.
Result<Transaction, TxError> decode_transaction(bytes_view encoded) noexcept;

/// The canonical encoding (inverse of decode_transaction).
bytes encode_transaction(const Transaction& tx);

/// The hash that is signed: keccak256 of the unsigned fields (with chain_id, 0, 0 for EIP-155 legacy).
Hash signing_hash(const Transaction& tx);

/// The transaction hash: keccak256 of the canonical encoding.
Hash transaction_hash(const Transaction& tx);

/// Recovers the sender from the signature, enforcing EIP-2 low-s. Fails with kInvalidSignature or
/// kRecoveryFailed.
Result<Address, TxError> recover_sender(const Transaction& tx) noexcept;

/// Signs `tx` in place (sets y_parity, r, s) with `key`. The chain_id and type must already be set.
Result<void, CryptoError> sign_transaction(Transaction& tx, const PrivateKey& key) noexcept;

/// Intrinsic gas (Cancun): 21,000; +32,000 for a creation; calldata 4 per zero and 16 per non-zero byte;
/// 2,400 per access-list address and 1,900 per storage key (EIP-2930); 2 per 32-byte word of initcode
/// (EIP-3860). Saturates at UINT64_MAX (no realistic transaction comes close).
uint64_t intrinsic_gas(const Transaction& tx) noexcept;

/// The checks that need no state: chain id (when `chain_id` is given and the transaction names one),
/// EIP-2681 nonce limit, fee-cap order, gas_limit * max fee overflow, intrinsic gas and EIP-3860 initcode
/// size.
Result<void, TxError> check_transaction(const Transaction& tx, std::optional<uint64_t> chain_id) noexcept;

}  // namespace swarm::chain
