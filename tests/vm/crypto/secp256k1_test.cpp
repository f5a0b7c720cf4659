#include "vm/crypto/secp256k1.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

using namespace swarm;

namespace {

nlohmann::json load_fixture(const std::string& relative) {
    std::ifstream in(std::string(SWARM_FIXTURES_DIR) + "/ethereum-tests/" + relative);
    EXPECT_TRUE(in.good()) << relative;
    return nlohmann::json::parse(in);
}

uint256 u256(std::string_view s) {
    const auto v = parse_uint256(s);
    EXPECT_TRUE(v) << s;
    return v.value_or(uint256{});
}

Hash hash_of(std::string_view s) {
    return keccak256(as_bytes(s));
}

}  // namespace

TEST(Secp256k1Test, CurveConstants) {
    EXPECT_EQ(kSecp256k1HalfN + kSecp256k1HalfN + 1, kSecp256k1N);
    EXPECT_EQ(to_hex(to_be_bytes(kSecp256k1N)), "fffffffffffffffffffffffffffffffebaaedce6af48a03bbfd25e8cd0364141");
}

// ethereum/tests BasicTests/keyaddrtest.json: seed -> key (keccak256 of the seed) -> address.
TEST(Secp256k1Test, KeyAddrFixture) {
    const auto cases = load_fixture("BasicTests/keyaddrtest.json");
    ASSERT_FALSE(cases.empty());
    for (const auto& c : cases) {
        const std::string seed = c["seed"];
        const PrivateKey key = PrivateKey::from_seed(seed);
        EXPECT_EQ(to_hex({key.secret().data(), 32}), c["key"].get<std::string>()) << seed;
        EXPECT_EQ(key.address().hex(), "0x" + c["addr"].get<std::string>()) << seed;

        // The fixture's "sig_of_emptystring" is not checked: it does not verify against this key for
        // keccak256(""), sha256(""), the zero hash or keccak256(keccak256("")), so its message is unknown.
        // Signatures are checked against TransactionTests-style vectors in txtest.json instead.
        const Hash h = keccak256({});
        const auto ours = key.sign(h);
        ASSERT_TRUE(ours) << seed;
        const auto recovered = recover_address(h, *ours, LowS::kRequire);
        ASSERT_TRUE(recovered) << seed;
        EXPECT_EQ(*recovered, key.address());
    }
}

TEST(Secp256k1Test, FromBytesChecksRange) {
    EXPECT_EQ(PrivateKey::from_bytes(bytes(32, 0)).error(), CryptoError::kInvalidPrivateKey);
    EXPECT_EQ(PrivateKey::from_bytes(bytes(31, 1)).error(), CryptoError::kInvalidPrivateKey);
    EXPECT_EQ(PrivateKey::from_bytes(to_be_bytes(kSecp256k1N)).error(), CryptoError::kInvalidPrivateKey);
    const auto max_key = PrivateKey::from_bytes(to_be_bytes(kSecp256k1N - 1));
    ASSERT_TRUE(max_key);
    const auto one = PrivateKey::from_bytes(to_be_bytes(uint256{1}));
    ASSERT_TRUE(one);
    // 1 * G: the generator point.
    EXPECT_EQ(to_hex({one->public_key().xy().data(), 32}),
              "79be667ef9dcbbac55a06295ce870b07029bfcdb2dce28d959f2815b16f81798");
    EXPECT_EQ(one->address().hex(), "0x7e5f4552091a69125d5dfcb7b8c2659029395bdf");
}

TEST(Secp256k1Test, GenerateGivesDistinctValidKeys) {
    const auto a = PrivateKey::generate();
    const auto b = PrivateKey::generate();
    ASSERT_TRUE(a);
    ASSERT_TRUE(b);
    EXPECT_NE(a->secret(), b->secret());
    EXPECT_TRUE(PrivateKey::from_bytes({a->secret().data(), 32}));
}

TEST(Secp256k1Test, SignRecoverRoundTripsAndIsLowS) {
    std::set<int> ids_seen;
    for (int i = 0; i < 40; ++i) {
        const PrivateKey key = PrivateKey::from_seed("key" + std::to_string(i));
        const Hash h = hash_of("message " + std::to_string(i));
        const auto sig = key.sign(h);
        ASSERT_TRUE(sig);
        EXPECT_LE(sig->s, kSecp256k1HalfN);
        EXPECT_LE(sig->recovery_id, 1);
        ids_seen.insert(sig->recovery_id);
        EXPECT_EQ(key.sign(h).value(), *sig) << "RFC 6979 signing is deterministic";
        const auto pk = recover_public_key(h, *sig, LowS::kRequire);
        ASSERT_TRUE(pk);
        EXPECT_EQ(*pk, key.public_key());
        EXPECT_TRUE(verify(key.public_key(), h, *sig, LowS::kRequire));
        EXPECT_FALSE(verify(key.public_key(), hash_of("other"), *sig, LowS::kRequire));
        // A signature over another hash recovers some other key.
        const auto other = recover_address(hash_of("other"), *sig, LowS::kRequire);
        if (other) {
            EXPECT_NE(*other, key.address());
        }
    }
    EXPECT_EQ(ids_seen.size(), 2u) << "both parities occur in 40 signatures";
}

TEST(Secp256k1Test, HighSAcceptedOnlyWhenAllowed) {
    const PrivateKey key = PrivateKey::from_seed("high-s");
    const Hash h = hash_of("payload");
    const Signature low = key.sign(h).value();
    // (r, n - s) with the other parity is the same signature mirrored: valid ECDSA, rejected by EIP-2.
    Signature high = low;
    high.s = kSecp256k1N - low.s;
    high.recovery_id = static_cast<uint8_t>(low.recovery_id ^ 1);
    EXPECT_EQ(recover_address(h, high, LowS::kRequire).error(), CryptoError::kHighS);
    const auto addr = recover_address(h, high, LowS::kAllowHigh);
    ASSERT_TRUE(addr);
    EXPECT_EQ(*addr, key.address());
    EXPECT_TRUE(verify(key.public_key(), h, high, LowS::kAllowHigh));
    EXPECT_FALSE(verify(key.public_key(), h, high, LowS::kRequire));
    // s = n/2 exactly is still low.
    Signature edge = low;
    edge.s = kSecp256k1HalfN;
    const auto r = recover_address(h, edge, LowS::kRequire);
    EXPECT_TRUE(r || r.error() == CryptoError::kRecoveryFailed) << "s = n/2 passes the EIP-2 check";
    edge.s = kSecp256k1HalfN + 1;
    EXPECT_EQ(recover_address(h, edge, LowS::kRequire).error(), CryptoError::kHighS);
}

TEST(Secp256k1Test, RecoveryRejectsOutOfRangeValues) {
    const PrivateKey key = PrivateKey::from_seed("ranges");
    const Hash h = hash_of("x");
    const Signature good = key.sign(h).value();
    auto with = [&](uint256 r, uint256 s, uint8_t id) {
        Signature sig{r, s, id};
        return recover_address(h, sig, LowS::kAllowHigh);
    };
    EXPECT_EQ(with(0, good.s, good.recovery_id).error(), CryptoError::kInvalidSignatureR);
    EXPECT_EQ(with(kSecp256k1N, good.s, good.recovery_id).error(), CryptoError::kInvalidSignatureR);
    EXPECT_EQ(with(uint256::max(), good.s, good.recovery_id).error(), CryptoError::kInvalidSignatureR);
    EXPECT_EQ(with(good.r, 0, good.recovery_id).error(), CryptoError::kInvalidSignatureS);
    EXPECT_EQ(with(good.r, kSecp256k1N, good.recovery_id).error(), CryptoError::kInvalidSignatureS);
    EXPECT_EQ(with(good.r, good.s, 2).error(), CryptoError::kInvalidRecoveryId);
    EXPECT_EQ(with(good.r, good.s, 27).error(), CryptoError::kInvalidRecoveryId);
    // x = 5 is not the x coordinate of a curve point (5^3 + 7 = 132 is not a square mod p).
    EXPECT_EQ(with(5, good.s, 0).error(), CryptoError::kRecoveryFailed);
    EXPECT_TRUE(with(good.r, good.s, good.recovery_id));
    EXPECT_FALSE(to_string(CryptoError::kHighS).empty());
}

// The classic ecrecover vector of the precompile at address 0x01 (as used across Ethereum clients' tests).
TEST(Secp256k1Test, EcrecoverKnownVector) {
    const Hash h = Hash::from_hex("0x456e9aea5e197a1f1af7a3e85a3212fa4049a3ba34c2289b4c860fc0b0c64ef3").value();
    const Signature sig{u256("0x9242685bf161793cc25603c231bc2f568eb630ea16aa137d2664ac8038825608"),
                        u256("0x4f8ae3bd7535248d0bd448298cc2e2071e56992d0774dc340c368ae950852ada"), 28 - 27};
    const auto addr = recover_address(h, sig, LowS::kAllowHigh);
    ASSERT_TRUE(addr);
    EXPECT_EQ(addr->hex(), "0x7156526fbd7a3c72969b54f64e42c10fbb768c8a");
}

TEST(Secp256k1Test, PublicKeyParsing) {
    const PrivateKey key = PrivateKey::from_seed("parse");
    const PublicKey pk = key.public_key();
    const auto u = pk.uncompressed();
    EXPECT_EQ(u[0], 0x04);
    EXPECT_EQ(PublicKey::from_bytes({u.data(), 65}).value(), pk);
    EXPECT_EQ(PublicKey::from_bytes({pk.xy().data(), 64}).value(), pk);
    // The compressed form: 0x02 | 0x03 by y's parity, then x.
    bytes compressed(1, static_cast<uint8_t>(0x02 | (pk.xy()[63] & 1)));
    compressed.append(pk.xy().data(), 32);
    EXPECT_EQ(PublicKey::from_bytes(compressed).value(), pk);
    EXPECT_EQ(PublicKey::from_bytes(bytes(65, 0)).error(), CryptoError::kInvalidPublicKey);
    EXPECT_EQ(PublicKey::from_bytes(bytes(10, 4)).error(), CryptoError::kInvalidPublicKey);
    bytes off_curve(u.data(), 65);
    off_curve[64] ^= 1;
    EXPECT_EQ(PublicKey::from_bytes(off_curve).error(), CryptoError::kInvalidPublicKey);
    bytes hybrid(u.data(), 65);
    hybrid[0] = 0x06 | (pk.xy()[63] & 1);
    EXPECT_EQ(PublicKey::from_bytes(hybrid).error(), CryptoError::kInvalidPublicKey);
    EXPECT_EQ(pk.address(), key.address());
}

// BasicTests/txtest.json: legacy (pre-EIP-155) transactions signed by known keys. The signing hash is
// keccak256 of the RLP of the first six fields; RFC 6979 reproduces r exactly. Where the fixture's s is
// above n/2 (signed before EIP-2), ours is its low-s mirror n - s with the other recovery id.
TEST(Secp256k1Test, TxTestSignatures) {
    const auto cases = load_fixture("BasicTests/txtest.json");
    ASSERT_FALSE(cases.empty());
    for (const auto& c : cases) {
        const auto key = PrivateKey::from_bytes(from_hex(c["key"].get<std::string>()).value());
        ASSERT_TRUE(key);
        const bytes signed_tx = from_hex(c["signed"].get<std::string>()).value();
        auto fields = rlp::Reader::open_list(signed_tx);
        ASSERT_TRUE(fields);
        rlp::Encoder unsigned_tx;
        unsigned_tx.begin_list();
        for (int i = 0; i < 6; ++i) unsigned_tx.add_raw(fields->next().value().encoded);
        unsigned_tx.end_list();
        const Hash h = keccak256(unsigned_tx.data());
        const uint64_t v = fields->read_uint64().value();
        const Signature theirs{fields->read_uint256().value(), fields->read_uint256().value(),
                               static_cast<uint8_t>(v - 27)};
        ASSERT_TRUE(fields->finish());

        const Signature ours = key->sign(h).value();
        EXPECT_EQ(ours.r, theirs.r);
        if (theirs.s > kSecp256k1HalfN) {
            EXPECT_EQ(ours.s, kSecp256k1N - theirs.s);
            EXPECT_EQ(ours.recovery_id, theirs.recovery_id ^ 1);
            EXPECT_EQ(recover_address(h, theirs, LowS::kRequire).error(), CryptoError::kHighS);
        } else {
            EXPECT_EQ(ours, theirs);
        }
        EXPECT_EQ(recover_address(h, theirs, LowS::kAllowHigh).value(), key->address());
        EXPECT_EQ(recover_address(h, ours, LowS::kRequire).value(), key->address());
    }
}
