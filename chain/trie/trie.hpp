#pragma once
/// The Merkle-Patricia trie of the Yellow Paper (appendix D), held in memory, for state, storage,
/// transaction and receipt roots.
///
/// The trie keeps its nodes and caches each node's reference (its RLP when shorter than 32 bytes, else the
/// keccak256 of its RLP). insert() and erase() mark only the nodes on the changed path dirty, so root()
/// after k updates rehashes O(k * depth) nodes, not the whole trie: a state trie of thousands of accounts
/// with a few dozen changed per block costs a few dozen paths per block.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"

namespace swarm::chain {

/// keccak256(RLP("")) = keccak256(0x80): the root of a trie with no entries.
inline constexpr Hash kEmptyTrieRoot = [] {
    Hash h;
    h.bytes = {0x56, 0xe8, 0x1f, 0x17, 0x1b, 0xcc, 0x55, 0xa6, 0xff, 0x83, 0x45, 0xe6, 0x92, 0xc0, 0xf8, 0x6e,
               0x5b, 0x48, 0xe0, 0x1b, 0x99, 0x6c, 0xad, 0xc0, 0x01, 0x62, 0x2f, 0xb5, 0xe3, 0x63, 0xb4, 0x21};
    return h;
}();

/// Hex-prefix encoding (Yellow Paper appendix C) of a nibble sequence (each element 0..15): the flag nibble
/// (2 for a leaf, 0 for an extension, +1 when the length is odd) is packed in front of the nibbles.
bytes hex_prefix_encode(bytes_view nibbles, bool leaf);

/// An in-memory Merkle-Patricia trie over byte-string keys and values.
/// Keys are used as given (for the secure variant see SecureTrie). An empty value means "absent": inserting
/// it erases the key, as in Ethereum's trie update.
/// Not thread-safe: even root() and get() read the node caches, so one object is used by one thread at a
/// time. Copying is O(1): the copies share their (hashed, hence immutable) nodes and each insert or erase
/// copies only the nodes on its path (path copying), so distinct copies may be used by distinct threads.
class Trie {
  public:
    Trie() noexcept;
    ~Trie();
    Trie(Trie&&) noexcept;
    Trie& operator=(Trie&&) noexcept;
    Trie(const Trie& other);
    Trie& operator=(const Trie& other);

    /// Sets key -> value; an empty value erases the key.
    void insert(bytes_view key, bytes_view value);
    /// Removes the key. Returns true when it was present.
    bool erase(bytes_view key);
    /// The value stored under the key, or nullopt. The view is valid until the next insert/erase.
    std::optional<bytes_view> get(bytes_view key) const noexcept;

    /// The root hash; kEmptyTrieRoot when empty. Rehashes only the nodes changed since the last call.
    Hash root() const;

    /// Number of keys stored.
    size_t size() const noexcept { return size_; }
    bool empty() const noexcept { return size_ == 0; }
    /// Removes every entry.
    void clear() noexcept;

    /// Internal node type, defined in trie.cpp (public only so the implementation's helpers can name it).
    struct Node;

  private:
    std::shared_ptr<Node> root_;
    size_t size_ = 0;
};

/// The "secure" trie used for state and storage: the trie key is keccak256(key). Same contract as Trie.
class SecureTrie {
  public:
    void insert(bytes_view key, bytes_view value);
    bool erase(bytes_view key);
    std::optional<bytes_view> get(bytes_view key) const noexcept;
    Hash root() const { return trie_.root(); }
    size_t size() const noexcept { return trie_.size(); }
    bool empty() const noexcept { return trie_.empty(); }
    void clear() noexcept { trie_.clear(); }

    /// Sets an entry whose key is already hashed (keccak256 of the original key), e.g. an account reloaded
    /// from storage by its hashed address.
    void insert_hashed(const Hash& hashed_key, bytes_view value) { trie_.insert(hashed_key.view(), value); }

  private:
    Trie trie_;
};

/// Root of the trie mapping RLP(i) -> items[i] for i = 0..n-1: transactionsRoot, receiptsRoot and
/// withdrawalsRoot of a block header (Yellow Paper 4.3). `items` are the already-encoded values.
Hash ordered_trie_root(std::span<const bytes> items);

/// Root of a trie built from the given (key, value) pairs in one go (later duplicates win; empty values
/// are absent).
Hash trie_root(std::span<const std::pair<bytes, bytes>> entries);

}  // namespace swarm::chain
