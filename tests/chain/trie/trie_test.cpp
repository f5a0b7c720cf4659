#include "chain/trie/trie.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

using namespace swarm;
using namespace swarm::chain;
using nlohmann::json;

namespace {

const std::string kTrieTests = std::string(SWARM_FIXTURES_DIR) + "/ethereum-tests/TrieTests";

json load(const std::string& name) {
    std::ifstream in(kTrieTests + "/" + name);
    EXPECT_TRUE(in.good()) << name;
    return json::parse(in);
}

/// Fixture convention: "0x..." is hex, anything else is the string's bytes; null is an empty value.
bytes fixture_bytes(const json& v) {
    if (v.is_null()) return {};
    const std::string s = v.get<std::string>();
    if (s.rfind("0x", 0) == 0) {
        auto b = from_hex(s);
        EXPECT_TRUE(b) << s;
        return b.value_or(bytes{});
    }
    return bytes(as_bytes(s));
}

Hash expected_root(const json& c) {
    return Hash::from_hex(c["root"].get<std::string>()).value();
}

// ---- An independent, slow reference: the Yellow Paper's c(J, i) evaluated directly on a sorted set. ----

using Entries = std::vector<std::pair<bytes, bytes>>;  // (nibbles, value), sorted, unique

bytes hp(bytes_view nibbles, bool leaf) {
    bytes out;
    const bool odd = nibbles.size() % 2 == 1;
    out.push_back(static_cast<uint8_t>(((leaf ? 2 : 0) + (odd ? 1 : 0)) << 4 | (odd ? nibbles[0] : 0)));
    for (size_t i = odd ? 1 : 0; i < nibbles.size(); i += 2)
        out.push_back(static_cast<uint8_t>(nibbles[i] << 4 | nibbles[i + 1]));
    return out;
}

bytes c(const Entries& j, size_t i);

/// n(J, i): how a node is embedded in its parent.
bytes n(const Entries& j, size_t i) {
    if (j.empty()) return rlp::encode_string({});
    const bytes node = c(j, i);
    if (node.size() < 32) return node;
    return rlp::encode_string(keccak256(node).view());
}

bytes c(const Entries& j, size_t i) {
    rlp::Encoder e;
    e.begin_list();
    if (j.size() == 1) {
        e.add_string(hp(bytes_view(j[0].first).substr(i), true)).add_string(j[0].second);
        return std::move(e.end_list()).finish();
    }
    size_t prefix = i;
    while (true) {
        bool all = true;
        for (const auto& [k, v] : j)
            if (k.size() <= prefix || k[prefix] != j[0].first[prefix]) all = false;
        if (!all) break;
        ++prefix;
    }
    if (prefix > i) {
        e.add_string(hp(bytes_view(j[0].first).substr(i, prefix - i), false)).add_raw(n(j, prefix));
        return std::move(e.end_list()).finish();
    }
    bytes value;
    for (uint8_t u = 0; u < 16; ++u) {
        Entries sub;
        for (const auto& kv : j)
            if (kv.first.size() > i && kv.first[i] == u) sub.push_back(kv);
        e.add_raw(n(sub, i + 1));
    }
    for (const auto& [k, v] : j)
        if (k.size() == i) value = v;
    e.add_string(value);
    return std::move(e.end_list()).finish();
}

Hash reference_root(const std::map<bytes, bytes>& m) {
    Entries j;
    for (const auto& [k, v] : m) {
        bytes nib;
        for (const uint8_t b : k) {
            nib.push_back(b >> 4);
            nib.push_back(b & 0x0f);
        }
        j.emplace_back(nib, v);
    }
    if (j.empty()) return keccak256(rlp::encode_string({}));
    return keccak256(c(j, 0));
}

}  // namespace

TEST(TrieTest, EmptyRoot) {
    Trie t;
    EXPECT_EQ(t.root(), kEmptyTrieRoot);
    EXPECT_EQ(kEmptyTrieRoot, keccak256(rlp::encode_string({})));
    EXPECT_EQ(SecureTrie{}.root(), kEmptyTrieRoot);
    EXPECT_EQ(ordered_trie_root({}), kEmptyTrieRoot);
}

// trietest.json: ordered updates, null values delete.
TEST(TrieFixtureTest, TrieTest) {
    const json cases = load("trietest.json");
    for (const auto& [name, c] : cases.items()) {
        Trie t;
        for (const auto& kv : c["in"]) t.insert(fixture_bytes(kv[0]), fixture_bytes(kv[1]));
        EXPECT_EQ(t.root(), expected_root(c)) << name;
    }
}

TEST(TrieFixtureTest, TrieTestSecure) {
    const json cases = load("trietest_secureTrie.json");
    for (const auto& [name, c] : cases.items()) {
        SecureTrie t;
        for (const auto& kv : c["in"]) t.insert(fixture_bytes(kv[0]), fixture_bytes(kv[1]));
        EXPECT_EQ(t.root(), expected_root(c)) << name;
    }
}

// trieanyorder*.json: the root must not depend on insertion order, so every case runs in several orders.
template <class T>
void run_any_order(const std::string& file) {
    const json cases = load(file);
    ASSERT_FALSE(cases.empty());
    for (const auto& [name, c] : cases.items()) {
        std::vector<std::pair<bytes, bytes>> kvs;
        for (const auto& [k, v] : c["in"].items()) kvs.emplace_back(fixture_bytes(k), fixture_bytes(v));
        std::mt19937 rng(7);
        for (int order = 0; order < 6; ++order) {
            T t;
            for (const auto& [k, v] : kvs) t.insert(k, v);
            EXPECT_EQ(t.root(), expected_root(c)) << file << " " << name << " order " << order;
            std::shuffle(kvs.begin(), kvs.end(), rng);
        }
    }
}

TEST(TrieFixtureTest, AnyOrder) {
    run_any_order<Trie>("trieanyorder.json");
}
TEST(TrieFixtureTest, AnyOrderSecure) {
    run_any_order<SecureTrie>("trieanyorder_secureTrie.json");
}
TEST(TrieFixtureTest, HexEncodedSecure) {
    run_any_order<SecureTrie>("hex_encoded_securetrie_test.json");
}

// trietestnextprev.json is not run: it tests next/previous-key iteration over a trie, which this
// root-only builder does not offer (state iteration happens in the state layer's own ordered maps).

// BasicTests/hexencodetest.json: the hex-prefix encoding of appendix C.
TEST(TrieFixtureTest, HexPrefixEncoding) {
    std::ifstream in(std::string(SWARM_FIXTURES_DIR) + "/ethereum-tests/BasicTests/hexencodetest.json");
    ASSERT_TRUE(in.good());
    const json cases = json::parse(in);
    ASSERT_FALSE(cases.empty());
    for (const auto& [name, c] : cases.items()) {
        bytes nibbles;
        for (const auto& x : c["seq"]) nibbles.push_back(x.get<uint8_t>());
        EXPECT_EQ(to_hex(hex_prefix_encode(nibbles, c["term"].get<bool>())), c["out"].get<std::string>()) << name;
    }
}

TEST(TrieTest, GetEraseAndSize) {
    Trie t;
    t.insert(as_bytes("do"), as_bytes("verb"));
    t.insert(as_bytes("dog"), as_bytes("puppy"));
    t.insert(as_bytes("doge"), as_bytes("coin"));
    t.insert(as_bytes("horse"), as_bytes("stallion"));
    EXPECT_EQ(t.size(), 4u);
    EXPECT_EQ(t.root().hex(), "0x5991bb8c6514148a29db676a14ac506cd2cd5775ace63c30a4fe457715e9ac84");
    EXPECT_EQ(bytes(t.get(as_bytes("dog")).value()), bytes(as_bytes("puppy")));
    EXPECT_EQ(bytes(t.get(as_bytes("do")).value()), bytes(as_bytes("verb")));
    EXPECT_FALSE(t.get(as_bytes("d")));
    EXPECT_FALSE(t.get(as_bytes("dogs")));
    EXPECT_FALSE(t.get(as_bytes("cat")));
    const Hash before = t.root();
    EXPECT_FALSE(t.erase(as_bytes("cat")));
    EXPECT_FALSE(t.erase(as_bytes("d")));
    EXPECT_EQ(t.root(), before);
    t.insert(as_bytes("cat"), as_bytes("meow"));
    EXPECT_NE(t.root(), before);
    EXPECT_TRUE(t.erase(as_bytes("cat")));
    EXPECT_EQ(t.root(), before);
    t.insert(as_bytes("dog"), {});  // empty value erases
    EXPECT_FALSE(t.get(as_bytes("dog")));
    EXPECT_EQ(t.size(), 3u);
    Trie copy = t;
    t.insert(as_bytes("dog"), as_bytes("puppy"));
    EXPECT_EQ(t.root(), before);
    EXPECT_NE(copy.root(), before);
    EXPECT_EQ(copy.size(), 3u);
    t.clear();
    EXPECT_TRUE(t.empty());
    EXPECT_EQ(t.root(), kEmptyTrieRoot);
}

// Incremental updates (with cached hashes) agree with the reference evaluated from scratch, over random
// insert/overwrite/erase sequences with variable-length, prefix-sharing keys.
TEST(TrieTest, MatchesReferenceUnderRandomUpdates) {
    std::mt19937_64 rng(42);
    for (int run = 0; run < 6; ++run) {
        Trie t;
        std::map<bytes, bytes> model;
        for (int step = 0; step < 400; ++step) {
            bytes key(1 + rng() % (run < 3 ? 3 : 6), 0);
            for (auto& b : key) b = static_cast<uint8_t>(rng() % (run % 2 == 0 ? 4 : 256));
            if (rng() % 3 == 0) {
                EXPECT_EQ(t.erase(key), model.erase(key) == 1);
            } else {
                bytes value(rng() % 40 + 1, static_cast<uint8_t>(rng()));
                t.insert(key, value);
                model[key] = value;
            }
            ASSERT_EQ(t.size(), model.size());
            if (step % 25 == 0) {
                ASSERT_EQ(t.root(), reference_root(model)) << "run " << run << " step " << step;
            }
        }
        EXPECT_EQ(t.root(), reference_root(model));
        for (const auto& [k, v] : model) EXPECT_EQ(bytes(t.get(k).value()), v);
        // Erasing everything in random order returns to the empty root.
        std::vector<bytes> keys;
        for (const auto& kv : model) keys.push_back(kv.first);
        std::shuffle(keys.begin(), keys.end(), rng);
        for (const auto& k : keys) {
            EXPECT_TRUE(t.erase(k));
            model.erase(k);
            if (model.size() % 20 == 0) {
                ASSERT_EQ(t.root(), reference_root(model));
            }
        }
        EXPECT_EQ(t.root(), kEmptyTrieRoot);
    }
}

TEST(TrieTest, CopiesShareNodesButChangeIndependently) {
    // Copies share their nodes; each copy's inserts and erases must leave every other copy as it was.
    std::mt19937_64 rng(7);
    Trie base;
    std::map<bytes, bytes> base_model;
    auto random_key = [&rng] {
        bytes key(1 + rng() % 4, 0);
        for (auto& b : key) b = static_cast<uint8_t>(rng() % 6);
        return key;
    };
    for (int i = 0; i < 300; ++i) {
        const bytes key = random_key();
        const bytes value(rng() % 40 + 1, static_cast<uint8_t>(rng()));
        base.insert(key, value);
        base_model[key] = value;
    }
    std::vector<Trie> copies;
    std::vector<std::map<bytes, bytes>> models;
    for (int generation = 0; generation < 8; ++generation) {
        // Copy the latest trie (or the base), change the copy, and check every trie against its model.
        Trie next = copies.empty() ? base : copies.back();
        std::map<bytes, bytes> model = models.empty() ? base_model : models.back();
        for (int step = 0; step < 60; ++step) {
            const bytes key = random_key();
            if (rng() % 3 == 0) {
                EXPECT_EQ(next.erase(key), model.erase(key) == 1);
            } else {
                const bytes value(rng() % 40 + 1, static_cast<uint8_t>(rng()));
                next.insert(key, value);
                model[key] = value;
            }
        }
        copies.push_back(std::move(next));
        models.push_back(std::move(model));
        ASSERT_EQ(base.root(), reference_root(base_model));
        ASSERT_EQ(base.size(), base_model.size());
        for (size_t i = 0; i < copies.size(); ++i) {
            ASSERT_EQ(copies[i].root(), reference_root(models[i])) << "generation " << i;
            ASSERT_EQ(copies[i].size(), models[i].size());
            for (const auto& [k, v] : models[i]) ASSERT_EQ(bytes(copies[i].get(k).value()), v);
        }
    }
    // Emptying a copy leaves the original intact.
    Trie emptied = base;
    for (const auto& kv : base_model) EXPECT_TRUE(emptied.erase(kv.first));
    EXPECT_EQ(emptied.root(), kEmptyTrieRoot);
    EXPECT_EQ(base.root(), reference_root(base_model));
}

TEST(TrieTest, SecureTrieHashesKeys) {
    SecureTrie s;
    Trie plain;
    s.insert(as_bytes("key"), as_bytes("value"));
    plain.insert(keccak256(as_bytes("key")).view(), as_bytes("value"));
    EXPECT_EQ(s.root(), plain.root());
    EXPECT_EQ(bytes(s.get(as_bytes("key")).value()), bytes(as_bytes("value")));
    SecureTrie h;
    h.insert_hashed(keccak256(as_bytes("key")), as_bytes("value"));
    EXPECT_EQ(h.root(), s.root());
    EXPECT_TRUE(s.erase(as_bytes("key")));
    EXPECT_EQ(s.root(), kEmptyTrieRoot);
}

TEST(TrieTest, OrderedRootUsesRlpIndexKeys) {
    std::vector<bytes> items;
    for (int i = 0; i < 300; ++i) items.push_back(rlp::encode_string(bytes(static_cast<size_t>(i % 50 + 1), 'x')));
    Trie t;
    std::map<bytes, bytes> model;
    for (size_t i = 0; i < items.size(); ++i) {
        t.insert(rlp::encode_uint(uint64_t{i}), items[i]);
        model[rlp::encode_uint(uint64_t{i})] = items[i];
    }
    EXPECT_EQ(ordered_trie_root(items), t.root());
    EXPECT_EQ(ordered_trie_root(items), reference_root(model));
    std::vector<std::pair<bytes, bytes>> entries(model.begin(), model.end());
    EXPECT_EQ(trie_root(entries), t.root());
}
