#pragma once
/// Block headers (Cancun shape), blocks and block bodies in their Ethereum RLP encoding, the transactions and
/// receipts roots, the block's logs bloom, and the receipt decoder that storage and RPC need.
///
/// Decoding is strict: the field count, integer canonicality, fixed sizes (hashes, addresses, 256-byte bloom,
/// 8-byte nonce) and trailing bytes are all checked; malformed input gets a BlockError, never a crash.
/// Pure functions, thread-safe.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "chain/trie/trie.hpp"
#include "chain/types/log.hpp"
#include "chain/types/receipt.hpp"
#include "chain/types/transaction.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

/// keccak256(rlp([])) = keccak256(0xc0): the ommers hash of every post-merge-shaped header.
inline constexpr Hash kEmptyOmmersHash = [] {
    Hash h;
    h.bytes = {0x1d, 0xcc, 0x4d, 0xe8, 0xde, 0xc7, 0x5d, 0x7a, 0xab, 0x85, 0xb5, 0x67, 0xb6, 0xcc, 0xd4, 0x1a,
               0xd3, 0x12, 0x45, 0x1b, 0x94, 0x8a, 0x74, 0x13, 0xf0, 0xa1, 0x42, 0xfd, 0x40, 0xd4, 0x93, 0x47};
    return h;
}();

/// Why bytes are not a valid header, body, block or receipt list.
enum class [[nodiscard]] BlockCodecError : uint8_t{
    kMalformedRlp,     ///< not canonical RLP, or a field of the wrong kind/size
    kWrongFieldCount,  ///< a header with other than 20 fields, a block/body with other than 3/4 parts
    kBadTransaction,   ///< a transaction inside the block does not decode (TxError)
    kBadReceipt,       ///< a receipt does not decode
    kNonEmptyOmmers,   ///< ommers or withdrawals present: a swarm chain has none
};

/// A short English description.
std::string_view to_string(BlockCodecError e) noexcept;

/// A block header in the Ethereum Cancun shape (20 fields, in encoding order).
struct Header {
    Hash parent_hash;
    Hash ommers_hash = kEmptyOmmersHash;
    Address coinbase;
    Hash state_root = kEmptyTrieRoot;
    Hash transactions_root = kEmptyTrieRoot;
    Hash receipts_root = kEmptyTrieRoot;
    Bloom logs_bloom;
    uint256 difficulty;
    uint64_t number = 0;
    uint64_t gas_limit = 0;
    uint64_t gas_used = 0;
    uint64_t timestamp = 0;
    /// Clique: 32 bytes vanity || (checkpoint: signer addresses) || 65-byte seal.
    bytes extra_data;
    Hash mix_hash;
    std::array<uint8_t, 8> nonce{};
    uint256 base_fee_per_gas;
    Hash withdrawals_root = kEmptyTrieRoot;
    uint64_t blob_gas_used = 0;
    uint64_t excess_blob_gas = 0;
    Hash parent_beacon_block_root;

    /// keccak256(rlp(header)): the block hash.
    Hash hash() const;

    friend bool operator==(const Header&, const Header&) = default;
};

/// rlp([parent_hash, ..., parent_beacon_block_root]) with all 20 fields.
bytes encode_header(const Header& header);
/// Strict inverse of encode_header.
Result<Header, BlockCodecError> decode_header(bytes_view encoded) noexcept;

/// The transactions of a block (ommers and withdrawals are always empty on a swarm chain).
struct BlockBody {
    std::vector<Transaction> transactions;
    friend bool operator==(const BlockBody&, const BlockBody&) = default;
};

/// A block: its header and transactions (ommers and withdrawals are always empty).
struct Block {
    Header header;
    std::vector<Transaction> transactions;

    /// header.hash().
    Hash hash() const { return header.hash(); }
    friend bool operator==(const Block&, const Block&) = default;
};

/// Appends a transaction as a block/body list element: a legacy transaction as its RLP list, a typed one as
/// an RLP string holding `type || payload` (EIP-2718).
void append_transaction_item(rlp::Encoder& e, const Transaction& tx);

/// rlp([transactions, ommers = [], withdrawals = []]).
bytes encode_body(const BlockBody& body);
/// Strict inverse of encode_body (ommers and withdrawals must be empty lists).
Result<BlockBody, BlockCodecError> decode_body(bytes_view encoded) noexcept;

/// rlp([header, transactions, ommers = [], withdrawals = []]).
bytes encode_block(const Block& block);
/// Strict inverse of encode_block.
Result<Block, BlockCodecError> decode_block(bytes_view encoded) noexcept;

/// rlp([receipt...]) with each receipt as its consensus encoding (typed ones wrapped as RLP strings).
bytes encode_receipts(std::span<const Receipt> receipts);
/// Decodes one receipt's consensus encoding (rlp([status, cumulative_gas, bloom, logs]), optionally prefixed
/// by a type byte 1..3).
Result<Receipt, BlockCodecError> decode_receipt(bytes_view encoded) noexcept;
/// Strict inverse of encode_receipts.
Result<std::vector<Receipt>, BlockCodecError> decode_receipts(bytes_view encoded) noexcept;

/// The transactions root: ordered trie of the canonical transaction encodings.
Hash transactions_root(std::span<const Transaction> transactions);
/// The receipts root: ordered trie of the receipt consensus encodings.
Hash receipts_root(std::span<const Receipt> receipts);
/// The block's logs bloom: the OR of every receipt's bloom.
Bloom block_bloom(std::span<const Receipt> receipts) noexcept;

}  // namespace swarm::chain
