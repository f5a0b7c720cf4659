#include "vm/crypto/hashes.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace swarm;

namespace {
std::string hex20(const std::array<uint8_t, 20>& a) {
    return to_hex({a.data(), a.size()});
}
}  // namespace

// FIPS 180-4 examples and the empty message.
TEST(HashesTest, Sha256KnownDigests) {
    EXPECT_EQ(to_hex(sha256({}).view()), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(to_hex(sha256(as_bytes("abc")).view()),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(to_hex(sha256(as_bytes("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")).view()),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

// The RIPEMD-160 authors' test vectors (Dobbertin, Bosselaers, Preneel).
TEST(HashesTest, Ripemd160KnownDigests) {
    EXPECT_EQ(hex20(ripemd160({})), "9c1185a5c5e9fc54612808977ee8f548b2258d31");
    EXPECT_EQ(hex20(ripemd160(as_bytes("a"))), "0bdc9d2d256b3ee9daae347be6f4dc835a467ffe");
    EXPECT_EQ(hex20(ripemd160(as_bytes("abc"))), "8eb208f7e05d987a9b044a8e98c6b087f15a0bfc");
    EXPECT_EQ(hex20(ripemd160(as_bytes("message digest"))), "5d0689ef49d2fae572b881b123a85ffa21595f36");
    EXPECT_EQ(hex20(ripemd160(bytes(1000000, 'a'))), "52783243c1697bdbe16d37f97f68f08325dc1528");
}
