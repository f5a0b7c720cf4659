#include "vm/crypto/keccak.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace swarm;

namespace {

/// The test message of length n: byte i is (7i + 3) mod 256.
bytes pattern(size_t n) {
    bytes b(n, 0);
    for (size_t i = 0; i < n; ++i) b[i] = static_cast<uint8_t>(i * 7 + 3);
    return b;
}

struct Vector {
    size_t length;
    const char* digest;
};

// Generated with an independent straight-from-the-spec Keccak in Python (itself checked against
// hashlib.sha3_256 with the SHA-3 domain byte), for lengths around the 136-byte rate boundaries.
constexpr Vector kKeccakVectors[] = {
    {0, "c5d2460186f7233c927e7db2dcc703c0e500b653ca82273b7bfad8045d85a470"},
    {1, "69c322e3248a5dfc29d73c5b0553b0185a35cd5bb6386747517ef7e53b15e287"},
    {2, "3b8194e0262a1713bd119866e92437201534cd3894e1b8ac6695c3735cbda009"},
    {31, "8522dc30be01c01348c0591309ac2948c9ae4ce02facbb745f85a5297286d3dd"},
    {32, "04d1b47ed3b04c5ff6a0280293cb2ab55bd297c9c2e0c3449831b419285d7df2"},
    {33, "6aa134a68136f6d487895406a25cc734a9b20cb805cd09b7c1dcb29bcd490fe6"},
    {55, "152cc5298108a3ec3a26e0c5aead9c2770c184a6bdf87eb087716b185c8e2238"},
    {56, "515efa1a7d43f655443dff20ec3f7e75e2af9ec2415ca813d21d0918a0e70fa2"},
    {64, "0251cf13aa5b18f1cbda7cddbe85f3dc536fc93df590c2d20ca9b28af1ed2c39"},
    {127, "fa3cd4a949bae0f7690ff5c8cbc6dc0332d192d790ab4d80dc97ba37b6569deb"},
    {134, "0c00ddc2482876f8fa8cc91ed55deedf61049892967f383560faf8a5787f86c5"},
    {135, "00ef96af9cf4b24c7f269d922294444a197d0a33638c2e56634c57e892103a8f"},
    {136, "742061bcad767ed4c4f5883b1dcb1aad11afdcc140dc469d953759b127b9f9ed"},
    {137, "e3371f61e770abf254c34239c3b0099ad90594507415bc81dd0a10b9692bbf2a"},
    {200, "66d2cdf3ab4c5bd3c75add9b60b14ac5b7789534fa2da3f348853b847359a3a0"},
    {271, "4401c4afbe16ff911bdbf2d38e556e5b861f3fdf0f9d4306b1c46f6ae4f73584"},
    {272, "ac141fd7b0a0ffcd2e967254d508da3ec616596493c36fa304425647d90e6de5"},
    {273, "16192ea86793083e47731cb3c970600f04768414d92bc0540e54ce8607a0fce0"},
    {407, "1164f64ea38b522d5e20b774066d1649241b675f5692186bc85d064454318c9f"},
    {408, "e2e4d43589211efebc5d5470122a6c4089d989bbc8e03bf72217226dc90696cc"},
    {409, "9ae9ac74fbbcdffdbef67825dfadedfcef4d0b2d3dde7a763d61fb5f96219419"},
    {1000, "80cdc8dd52cbb3dbaea8f383209893fa2bb52efbd5aedbb4b26dcfe307fcdc9b"},
    {4096, "76295a231bfe3ebd9c161d54151579ec47d822a168c11d53ed0471b01ce83520"},
};

// hashlib.sha3_256 of the same messages: FIPS-202 SHA3-256 differs from Keccak-256 only in the domain
// byte (0x06), so this checks keccak_f1600 against an independent implementation.
constexpr Vector kSha3Vectors[] = {
    {0, "a7ffc6f8bf1ed76651c14756a061d662f580ff4de43b49fa82d80a4b80f8434a"},
    {1, "e3ed56bd086d8958483a12734fa0ae7f5c8bb160ef9092c67e82ed9b19e4c7b2"},
    {135, "d9dcf1f98e49a79b0643a9e68fef48079ff8777c5e7e7f93469ded65f192ac71"},
    {136, "743bd32e775ac7387a57d4d574c89ddef5ebcb08bb5cc6b88c55a27b5035cc45"},
    {137, "01d47e8d6dce6e3dcbf1baa6f845b6ace4ef74bd17da8176ecc49bc35dbe5d21"},
    {1000, "bd8b4d76041e0135e53fab1aaf425c7b1c129d8878ffb64cc31230ccafd7dc7c"},
};

Hash sha3_256_via_permutation(bytes_view m) {
    uint64_t s[25]{};
    bytes padded(m);
    padded.push_back(0x06);
    while (padded.size() % Keccak256::kRate != 0) padded.push_back(0);
    padded.back() ^= 0x80;
    for (size_t off = 0; off < padded.size(); off += Keccak256::kRate) {
        for (size_t i = 0; i < Keccak256::kRate / 8; ++i) {
            uint64_t lane = 0;
            for (int j = 7; j >= 0; --j) lane = (lane << 8) | padded[off + 8 * i + static_cast<size_t>(j)];
            s[i] ^= lane;
        }
        keccak_f1600(s);
    }
    Hash h;
    for (size_t i = 0; i < 32; ++i) h.bytes[i] = static_cast<uint8_t>(s[i / 8] >> (8 * (i % 8)));
    return h;
}

}  // namespace

TEST(KeccakTest, KnownDigests) {
    EXPECT_EQ(keccak256({}).hex(), "0xc5d2460186f7233c927e7db2dcc703c0e500b653ca82273b7bfad8045d85a470");
    EXPECT_EQ(keccak256(as_bytes("abc")).hex(), "0x4e03657aea45a94fc7d47ba826c8d667c0d1e6e33a64a036ec44f58fa12d6c45");
    // RLP of the empty string (0x80): the root of the empty trie.
    const uint8_t empty_rlp[] = {0x80};
    EXPECT_EQ(keccak256({empty_rlp, 1}).hex(), "0x56e81f171bcc55a6ff8345e692c0f86e5b48e01b996cadc001622fb5e363b421");
}

TEST(KeccakTest, MatchesReferenceAcrossRateBoundaries) {
    for (const auto& v : kKeccakVectors) {
        EXPECT_EQ(to_hex(keccak256(pattern(v.length)).view()), v.digest) << "length " << v.length;
    }
}

TEST(KeccakTest, PermutationMatchesSha3) {
    for (const auto& v : kSha3Vectors) {
        EXPECT_EQ(to_hex(sha3_256_via_permutation(pattern(v.length)).view()), v.digest) << "length " << v.length;
    }
}

TEST(KeccakTest, IncrementalEqualsOneShotForEverySplit) {
    for (const size_t n : {0u, 1u, 135u, 136u, 137u, 300u, 700u}) {
        const bytes m = pattern(n);
        const Hash expected = keccak256(m);
        for (size_t cut1 = 0; cut1 <= n; cut1 += (n / 13) + 1) {
            for (size_t cut2 = cut1; cut2 <= n; cut2 += (n / 7) + 1) {
                Keccak256 h;
                const bytes_view v(m);
                h.update(v.substr(0, cut1)).update(v.substr(cut1, cut2 - cut1)).update(v.substr(cut2));
                EXPECT_EQ(h.finalize(), expected) << n << " " << cut1 << " " << cut2;
            }
        }
    }
}

TEST(KeccakTest, ByteAtATimeAndResetAndCopy) {
    const bytes m = pattern(500);
    Keccak256 h;
    for (uint8_t b : m) h.update({&b, 1});
    EXPECT_EQ(h.finalize(), keccak256(m));
    h.reset();
    h.update(as_bytes("ab"));
    Keccak256 copy = h;
    h.update(as_bytes("c"));
    copy.update(as_bytes("d"));
    EXPECT_EQ(h.finalize(), keccak256(as_bytes("abc")));
    EXPECT_EQ(copy.finalize(), keccak256(as_bytes("abd")));
}
