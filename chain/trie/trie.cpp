#include "chain/trie/trie.hpp"

#include <array>
#include <cstring>

#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

// A node of the trie (Yellow Paper appendix D): a leaf (rest of the key, value), an extension (shared key
// nibbles, one child) or a branch (16 children by next nibble, plus the value of a key ending here).
// `ref` caches how the parent embeds this node: its RLP when that is shorter than 32 bytes, else the
// keccak256 of the RLP (ref_len == 32 means a hash, since inline encodings are at most 31 bytes).
struct Trie::Node {
    enum class Kind : uint8_t { kLeaf, kExtension, kBranch };

    Kind kind;
    bool dirty = true;
    uint8_t ref_len = 0;
    std::array<uint8_t, 32> ref{};
    bytes path;                                                       // nibbles; leaf and extension
    bytes value;                                                      // leaf and branch (empty: a branch with no value)
    std::shared_ptr<Node> child;                                      // extension
    std::unique_ptr<std::array<std::shared_ptr<Node>, 16>> children;  // branch

    explicit Node(Kind k) : kind(k) {
        if (k == Kind::kBranch) children = std::make_unique<std::array<std::shared_ptr<Node>, 16>>();
    }
    /// A shallow copy: the children are shared, not copied (path copying, see own()).
    Node(const Node& o)
        : kind(o.kind), dirty(o.dirty), ref_len(o.ref_len), ref(o.ref), path(o.path), value(o.value), child(o.child) {
        if (o.children) children = std::make_unique<std::array<std::shared_ptr<Node>, 16>>(*o.children);
    }
    Node& operator=(const Node&) = delete;
};

namespace {

using Node = Trie::Node;
using Kind = Trie::Node::Kind;
using NodePtr = std::shared_ptr<Node>;

/// Copies of a trie share their nodes (copying is O(1)). A node reachable from more than one trie is never
/// written: every trie's root() has hashed it before the copy (so update_refs skips it), and insert and erase
/// first replace each shared node on their path by a private shallow copy. A node whose only owner is this
/// trie's path has use_count 1.
void own(NodePtr& slot) {
    if (slot && slot.use_count() > 1) slot = std::make_shared<Node>(*slot);
}

bytes to_nibbles(bytes_view key) {
    bytes n(key.size() * 2, 0);
    for (size_t i = 0; i < key.size(); ++i) {
        n[2 * i] = key[i] >> 4;
        n[2 * i + 1] = key[i] & 0x0f;
    }
    return n;
}

size_t common_prefix(bytes_view a, bytes_view b) noexcept {
    const size_t n = a.size() < b.size() ? a.size() : b.size();
    size_t i = 0;
    while (i < n && a[i] == b[i]) ++i;
    return i;
}

/// An owning copy; an empty view may carry a null pointer, which the string constructor must not see.
bytes copy_of(bytes_view v) {
    return v.empty() ? bytes{} : bytes(v);
}

NodePtr make_leaf(bytes_view path, bytes_view value) {
    auto n = std::make_shared<Node>(Kind::kLeaf);
    n->path = copy_of(path);
    n->value = copy_of(value);
    return n;
}

NodePtr make_extension(bytes_view path, NodePtr child) {
    auto n = std::make_shared<Node>(Kind::kExtension);
    n->path = copy_of(path);
    n->child = std::move(child);
    return n;
}

/// Inserts (key, value), value non-empty. Every node on the path is marked dirty. Returns true when the key
/// is new.
bool insert_at(NodePtr& slot, bytes_view key, bytes_view value) {
    if (!slot) {
        slot = make_leaf(key, value);
        return true;
    }
    own(slot);
    Node& n = *slot;
    n.dirty = true;
    switch (n.kind) {
        case Kind::kBranch:
            if (key.empty()) {
                const bool added = n.value.empty();
                n.value = bytes(value);
                return added;
            }
            return insert_at((*n.children)[key[0]], key.substr(1), value);

        case Kind::kLeaf: {
            const size_t p = common_prefix(n.path, key);
            if (p == n.path.size() && p == key.size()) {
                n.value = bytes(value);
                return false;
            }
            // Split into a branch at the first differing nibble, under an extension for the shared part.
            NodePtr old = std::move(slot);
            auto branch = std::make_shared<Node>(Kind::kBranch);
            if (p == old->path.size()) {
                branch->value = std::move(old->value);
            } else {
                const uint8_t idx = old->path[p];
                old->path.erase(0, p + 1);
                (*branch->children)[idx] = std::move(old);
            }
            if (p == key.size())
                branch->value = bytes(value);
            else
                (*branch->children)[key[p]] = make_leaf(key.substr(p + 1), value);
            slot = p > 0 ? make_extension(key.substr(0, p), std::move(branch)) : std::move(branch);
            return true;
        }

        case Kind::kExtension: {
            const size_t p = common_prefix(n.path, key);
            if (p == n.path.size()) return insert_at(n.child, key.substr(p), value);
            NodePtr old = std::move(slot);
            auto branch = std::make_shared<Node>(Kind::kBranch);
            const uint8_t idx = old->path[p];
            if (old->path.size() == p + 1) {
                (*branch->children)[idx] = std::move(old->child);
            } else {
                old->path.erase(0, p + 1);
                (*branch->children)[idx] = std::move(old);
            }
            if (p == key.size())
                branch->value = bytes(value);
            else
                (*branch->children)[key[p]] = make_leaf(key.substr(p + 1), value);
            slot = p > 0 ? make_extension(key.substr(0, p), std::move(branch)) : std::move(branch);
            return true;
        }
    }
    return false;
}

/// Restores the canonical shape of an extension whose child changed: an extension never points at a leaf
/// or another extension (their paths merge).
void normalize_extension(NodePtr& slot) {
    Node& n = *slot;
    if (!n.child) {
        slot.reset();
        return;
    }
    if (n.child->kind == Kind::kBranch) return;
    NodePtr c = std::move(n.child);
    own(c);
    c->path.insert(0, n.path);
    c->dirty = true;
    slot = std::move(c);
}

/// Restores the canonical shape of a branch after an erase: a branch keeps at least two entries (children
/// or value); otherwise it collapses into a leaf or an extension.
void normalize_branch(NodePtr& slot) {
    Node& n = *slot;
    int count = 0;
    int last = -1;
    for (int i = 0; i < 16; ++i) {
        if ((*n.children)[i]) {
            ++count;
            last = i;
        }
    }
    if (count == 0) {
        if (n.value.empty()) {
            slot.reset();
        } else {
            slot = make_leaf({}, n.value);
        }
        return;
    }
    if (count > 1 || !n.value.empty()) return;
    NodePtr c = std::move((*n.children)[last]);
    const uint8_t nibble = static_cast<uint8_t>(last);
    if (c->kind == Kind::kBranch) {
        slot = make_extension({&nibble, 1}, std::move(c));
        return;
    }
    own(c);
    c->path.insert(c->path.begin(), nibble);
    c->dirty = true;
    slot = std::move(c);
}

/// Erases key. Marks the path dirty only when something was removed.
bool erase_at(NodePtr& slot, bytes_view key) {
    if (!slot) return false;
    if (slot->kind == Kind::kLeaf) {
        if (bytes_view(slot->path) != key) return false;
        slot.reset();
        return true;
    }
    own(slot);
    Node& n = *slot;
    switch (n.kind) {
        case Kind::kLeaf:
            return false;
        case Kind::kExtension:
            if (key.substr(0, n.path.size()) != bytes_view(n.path)) return false;
            if (!erase_at(n.child, key.substr(n.path.size()))) return false;
            n.dirty = true;
            normalize_extension(slot);
            return true;
        case Kind::kBranch:
            if (key.empty()) {
                if (n.value.empty()) return false;
                n.value.clear();
            } else if (!erase_at((*n.children)[key[0]], key.substr(1))) {
                return false;
            }
            n.dirty = true;
            normalize_branch(slot);
            return true;
    }
    return false;
}

/// Appends the hex-prefix encoded path as an RLP string.
void append_path(bytes& out, bytes_view nibbles, bool leaf) {
    uint8_t small[64];
    const size_t len = nibbles.size() / 2 + 1;
    bytes large;
    uint8_t* hp = small;
    if (len > sizeof(small)) {
        large.resize(len);
        hp = large.data();
    }
    const bool odd = (nibbles.size() & 1) != 0;
    const uint8_t flag = static_cast<uint8_t>((leaf ? 2 : 0) + (odd ? 1 : 0));
    size_t i = 0;
    if (odd) {
        hp[0] = static_cast<uint8_t>((flag << 4) | nibbles[0]);
        i = 1;
    } else {
        hp[0] = static_cast<uint8_t>(flag << 4);
    }
    for (size_t k = 1; k < len; ++k, i += 2) hp[k] = static_cast<uint8_t>((nibbles[i] << 4) | nibbles[i + 1]);
    rlp::append_string(out, {hp, len});
}

/// Appends how a parent embeds `n`: the empty string for no node, the inline RLP, or the 32-byte hash.
void append_ref(bytes& out, const Node* n) {
    if (n == nullptr) {
        out.push_back(0x80);
    } else if (n->ref_len == 32) {
        out.push_back(0xa0);
        out.append(n->ref.data(), 32);
    } else {
        out.append(n->ref.data(), n->ref_len);
    }
}

constexpr size_t kHeaderRoom = 9;  // the longest RLP list header

/// Recomputes the cached references of every dirty node below and including `n`, children first, so one
/// scratch buffer serves every node's encoding.
void update_refs(Node& n, bytes& scratch) {
    if (!n.dirty) return;
    if (n.kind == Kind::kExtension) {
        update_refs(*n.child, scratch);
    } else if (n.kind == Kind::kBranch) {
        for (auto& c : *n.children)
            if (c) update_refs(*c, scratch);
    }
    scratch.assign(kHeaderRoom, 0);
    switch (n.kind) {
        case Kind::kLeaf:
            append_path(scratch, n.path, true);
            rlp::append_string(scratch, n.value);
            break;
        case Kind::kExtension:
            append_path(scratch, n.path, false);
            append_ref(scratch, n.child.get());
            break;
        case Kind::kBranch:
            for (const auto& c : *n.children) append_ref(scratch, c.get());
            rlp::append_string(scratch, n.value);
            break;
    }
    // Write the list header (Yellow Paper appendix B) right before the payload, in the room left for it.
    const size_t payload = scratch.size() - kHeaderRoom;
    size_t start = kHeaderRoom;
    if (payload < 56) {
        scratch[--start] = static_cast<uint8_t>(0xc0 + payload);
    } else {
        uint8_t length_bytes = 0;
        for (size_t v = payload; v != 0; v >>= 8) {
            scratch[--start] = static_cast<uint8_t>(v);
            ++length_bytes;
        }
        scratch[--start] = static_cast<uint8_t>(0xf7 + length_bytes);
    }
    const bytes_view encoded = bytes_view(scratch).substr(start);
    if (encoded.size() < 32) {
        std::memcpy(n.ref.data(), encoded.data(), encoded.size());
        n.ref_len = static_cast<uint8_t>(encoded.size());
    } else {
        n.ref = keccak256(encoded).bytes;
        n.ref_len = 32;
    }
    n.dirty = false;
}

}  // namespace

bytes hex_prefix_encode(bytes_view nibbles, bool leaf) {
    bytes rlp_string;
    append_path(rlp_string, nibbles, leaf);
    // Strip the RLP string header that append_path adds.
    auto item = rlp::decode_single(rlp_string);
    return item ? bytes(item->payload) : bytes{};
}

Trie::Trie() noexcept = default;
Trie::~Trie() = default;
Trie::Trie(Trie&&) noexcept = default;
Trie& Trie::operator=(Trie&&) noexcept = default;
Trie::Trie(const Trie& other) : size_(other.size_) {
    // Hash the source first: the nodes the copies share are then clean and never written again.
    (void)other.root();
    root_ = other.root_;
}
Trie& Trie::operator=(const Trie& other) {
    if (this != &other) {
        (void)other.root();
        root_ = other.root_;
        size_ = other.size_;
    }
    return *this;
}

void Trie::insert(bytes_view key, bytes_view value) {
    if (value.empty()) {
        (void)erase(key);
        return;
    }
    if (insert_at(root_, to_nibbles(key), value)) ++size_;
}

bool Trie::erase(bytes_view key) {
    if (!erase_at(root_, to_nibbles(key))) return false;
    --size_;
    return true;
}

std::optional<bytes_view> Trie::get(bytes_view key) const noexcept {
    // Walk nibble by nibble without allocating the nibble string.
    const Node* n = root_.get();
    size_t pos = 0;  // in nibbles
    const size_t total = key.size() * 2;
    auto nibble = [&](size_t i) -> uint8_t { return (i & 1) ? (key[i / 2] & 0x0f) : (key[i / 2] >> 4); };
    auto match = [&](const bytes& path) {
        if (total - pos < path.size()) return false;
        for (size_t i = 0; i < path.size(); ++i)
            if (nibble(pos + i) != path[i]) return false;
        return true;
    };
    while (n != nullptr) {
        switch (n->kind) {
            case Node::Kind::kLeaf:
                if (total - pos == n->path.size() && match(n->path)) return bytes_view(n->value);
                return std::nullopt;
            case Node::Kind::kExtension:
                if (!match(n->path)) return std::nullopt;
                pos += n->path.size();
                n = n->child.get();
                break;
            case Node::Kind::kBranch:
                if (pos == total) {
                    if (n->value.empty()) return std::nullopt;
                    return bytes_view(n->value);
                }
                n = (*n->children)[nibble(pos)].get();
                ++pos;
                break;
        }
    }
    return std::nullopt;
}

Hash Trie::root() const {
    if (!root_) return kEmptyTrieRoot;
    bytes scratch;
    scratch.reserve(600);  // a full branch: 16 hashes of 33 bytes plus headers
    update_refs(*root_, scratch);
    // The root is always hashed, even when its encoding is short enough to be inlined elsewhere.
    if (root_->ref_len == 32) return Hash::from_view({root_->ref.data(), 32});
    return keccak256({root_->ref.data(), root_->ref_len});
}

void Trie::clear() noexcept {
    root_.reset();
    size_ = 0;
}

void SecureTrie::insert(bytes_view key, bytes_view value) {
    trie_.insert(keccak256(key).view(), value);
}

bool SecureTrie::erase(bytes_view key) {
    return trie_.erase(keccak256(key).view());
}

std::optional<bytes_view> SecureTrie::get(bytes_view key) const noexcept {
    return trie_.get(keccak256(key).view());
}

Hash ordered_trie_root(std::span<const bytes> items) {
    Trie t;
    for (size_t i = 0; i < items.size(); ++i) t.insert(rlp::encode_uint(uint64_t{i}), items[i]);
    return t.root();
}

Hash trie_root(std::span<const std::pair<bytes, bytes>> entries) {
    Trie t;
    for (const auto& [k, v] : entries) t.insert(k, v);
    return t.root();
}

}  // namespace swarm::chain
