#include "vm/precompiles/precompiles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tests/vm/precompiles/test_util.hpp"
#include "vm/base/uint256.hpp"
#include "vm/crypto/keccak.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::vm {
namespace {

using test::hex;
using test::precompile_address;
using test::run;

TEST(PrecompilesTest, AddressesOneToTenArePrecompiles) {
    for (int id = 1; id <= 10; ++id) EXPECT_TRUE(is_precompile(precompile_address(static_cast<uint8_t>(id)))) << id;
    EXPECT_FALSE(is_precompile(precompile_address(0)));
    EXPECT_FALSE(is_precompile(precompile_address(0x0b)));  // EIP-2537's BLS12-381 operations come after Cancun
    EXPECT_FALSE(is_precompile(precompile_address(0xff)));
    Address high = precompile_address(1);
    high.bytes[0] = 1;
    EXPECT_FALSE(is_precompile(high));
    high = precompile_address(1);
    high.bytes[18] = 1;  // 0x...0101
    EXPECT_FALSE(is_precompile(high));
}

TEST(PrecompilesTest, NonPrecompileAddressIsInternalError) {
    const ExecResult r = run(0x0b, bytes{}, 100000);
    EXPECT_EQ(r.status, StatusCode::internal_error);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_EQ(precompile_gas_cost(precompile_address(0x0b), bytes{}), 0);
}

TEST(PrecompilesTest, Sha256KnownAnswersAndGas) {
    ExecResult r = run(2, bytes{}, 60);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_EQ(to_hex(r.output), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    r = run(2, as_bytes("abc"), 1000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 1000 - 72);
    EXPECT_EQ(to_hex(r.output), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    // 60 + 12 per started 32-byte word.
    EXPECT_EQ(precompile_gas_cost(precompile_address(2), bytes(32, 0)), 72);
    EXPECT_EQ(precompile_gas_cost(precompile_address(2), bytes(33, 0)), 84);
    EXPECT_EQ(precompile_gas_cost(precompile_address(2), bytes(1000, 0)), 60 + 12 * 32);
}

TEST(PrecompilesTest, Sha256OutOfGasLeavesNothing) {
    const ExecResult r = run(2, as_bytes("abc"), 71);
    EXPECT_EQ(r.status, StatusCode::out_of_gas);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_TRUE(r.output.empty());
    EXPECT_EQ(run(2, bytes{}, 0).status, StatusCode::out_of_gas);
    EXPECT_EQ(run(2, bytes{}, -5).status, StatusCode::out_of_gas);
}

TEST(PrecompilesTest, Ripemd160IsLeftPaddedToAWord) {
    ExecResult r = run(3, bytes{}, 600);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_EQ(to_hex(r.output), "0000000000000000000000009c1185a5c5e9fc54612808977ee8f548b2258d31");
    r = run(3, as_bytes("abc"), 720);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_EQ(to_hex(r.output), "0000000000000000000000008eb208f7e05d987a9b044a8e98c6b087f15a0bfc");
    // ethereum/tests CallRipemd160_4_gas719: 719 gas is one short for a one-word input.
    EXPECT_EQ(run(3, bytes(32, 0xff), 719).status, StatusCode::out_of_gas);
    EXPECT_EQ(precompile_gas_cost(precompile_address(3), bytes(65, 0)), 600 + 120 * 3);
}

TEST(PrecompilesTest, IdentityCopiesInput) {
    const bytes input = hex("f34578907f");
    ExecResult r = run(4, input, 18);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_EQ(r.output, input);
    // ethereum/tests CallIdentity_4_gas17: 17 gas is one short.
    EXPECT_EQ(run(4, input, 17).status, StatusCode::out_of_gas);
    r = run(4, bytes{}, 20);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 5);
    EXPECT_TRUE(r.output.empty());
    const bytes big(1000, 0x5a);
    r = run(4, big, 1'000'000);
    EXPECT_EQ(r.output, big);
    EXPECT_EQ(r.gas_left, 1'000'000 - (15 + 3 * 32));
}

TEST(PrecompilesTest, EcrecoverVectors) {
    test::check_vectors(1, "ecrecover.json");
}

// Builds hash || v || r || s.
bytes ecrecover_input(const Hash& h, uint8_t v, const uint256& r, const uint256& s) {
    bytes in(h.view());
    bytes word(32, 0);
    word[31] = v;
    in += word;
    uint8_t buf[32];
    for (const uint256* x : {&r, &s}) {
        for (int i = 0; i < 32; ++i) buf[i] = static_cast<uint8_t>((*x)[(31 - i) / 8] >> (8 * ((31 - i) % 8)));
        in.append(buf, 32);
    }
    return in;
}

TEST(PrecompilesTest, EcrecoverRecoversTheSigner) {
    const PrivateKey key = PrivateKey::from_seed("precompiles");
    const Hash h = keccak256(as_bytes("swarm report"));
    const auto sig = key.sign(h);
    ASSERT_TRUE(sig.has_value());
    bytes expected(12, 0);
    expected += key.address().view();

    ExecResult r = run(1, ecrecover_input(h, static_cast<uint8_t>(27 + sig->recovery_id), sig->r, sig->s), 5000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 2000);
    EXPECT_EQ(r.output, expected);

    // ecrecover does not apply EIP-2: the high-s twin (n - s, other parity) recovers the same key.
    const uint256 high_s = kSecp256k1N - sig->s;
    r = run(1, ecrecover_input(h, static_cast<uint8_t>(28 - sig->recovery_id), sig->r, high_s), 3000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, expected);

    // Trailing bytes beyond 128 are ignored.
    bytes longer = ecrecover_input(h, static_cast<uint8_t>(27 + sig->recovery_id), sig->r, sig->s);
    longer += bytes(40, 0xee);
    EXPECT_EQ(run(1, longer, 3000).output, expected);
}

TEST(PrecompilesTest, EcrecoverRejectsBadSignaturesWithEmptyOutput) {
    const PrivateKey key = PrivateKey::from_seed("precompiles");
    const Hash h = keccak256(as_bytes("swarm report"));
    const auto sig = key.sign(h);
    ASSERT_TRUE(sig.has_value());
    const uint8_t v = static_cast<uint8_t>(27 + sig->recovery_id);
    const std::vector<bytes> bad = {
        ecrecover_input(h, 0, sig->r, sig->s),
        ecrecover_input(h, 1, sig->r, sig->s),
        ecrecover_input(h, 29, sig->r, sig->s),
        ecrecover_input(h, v, 0, sig->s),
        ecrecover_input(h, v, sig->r, 0),
        ecrecover_input(h, v, kSecp256k1N, sig->s),
        ecrecover_input(h, v, sig->r, kSecp256k1N),
        ecrecover_input(h, v, sig->r, uint256::max()),
        bytes{},
        bytes(h.view()),
    };
    for (size_t i = 0; i < bad.size(); ++i) {
        const ExecResult r = run(1, bad[i], 3000);
        EXPECT_EQ(r.status, StatusCode::success) << i;
        EXPECT_EQ(r.gas_left, 0) << i;
        EXPECT_TRUE(r.output.empty()) << i;
    }
    EXPECT_EQ(run(1, bytes{}, 2999).status, StatusCode::out_of_gas);
}

TEST(PrecompilesTest, GasCostsFollowCancunPrices) {
    const bytes empty;
    EXPECT_EQ(precompile_gas_cost(precompile_address(1), empty), 3000);
    EXPECT_EQ(precompile_gas_cost(precompile_address(2), empty), 60);
    EXPECT_EQ(precompile_gas_cost(precompile_address(3), empty), 600);
    EXPECT_EQ(precompile_gas_cost(precompile_address(4), empty), 15);
    EXPECT_EQ(precompile_gas_cost(precompile_address(5), empty), 200);
    EXPECT_EQ(precompile_gas_cost(precompile_address(6), empty), 150);
    EXPECT_EQ(precompile_gas_cost(precompile_address(7), empty), 6000);
    EXPECT_EQ(precompile_gas_cost(precompile_address(8), empty), 45000);
    EXPECT_EQ(precompile_gas_cost(precompile_address(8), bytes(192 * 3, 0)), 45000 + 3 * 34000);
    // The pair count rounds down; the bad length is a failure after the charge.
    EXPECT_EQ(precompile_gas_cost(precompile_address(8), bytes(191, 0)), 45000);
    EXPECT_EQ(precompile_gas_cost(precompile_address(9), empty), 0);
    EXPECT_EQ(precompile_gas_cost(precompile_address(10), empty), 50000);
}

TEST(PrecompilesTest, RandomInputsNeverCrash) {
    // Every precompile either succeeds within its gas or fails cleanly with nothing left, on random bytes of
    // random lengths (including modexp headers with small random lengths, which random bytes would not give).
    std::mt19937_64 rng(4844);
    for (int iter = 0; iter < 300; ++iter) {
        const size_t len = rng() % 400;
        bytes input(len, 0);
        for (auto& b : input) b = static_cast<uint8_t>(rng());
        const uint8_t id = static_cast<uint8_t>(1 + iter % 10);
        if (id == 5 && len >= 96) {
            for (size_t w = 0; w < 3; ++w) {
                std::fill_n(input.begin() + static_cast<std::ptrdiff_t>(32 * w), 31, 0);
                input[32 * w + 31] = static_cast<uint8_t>(rng() % 120);
            }
        }
        const int64_t gas = static_cast<int64_t>(rng() % 2'000'000);
        const ExecResult r = run(id, input, gas);
        SCOPED_TRACE(testing::Message() << int{id} << " " << to_hex(input));
        const int64_t cost = precompile_gas_cost(precompile_address(id), input);
        if (r.status == StatusCode::success) {
            EXPECT_EQ(r.gas_left, gas - cost);
        } else {
            EXPECT_TRUE(r.status == StatusCode::out_of_gas || r.status == StatusCode::precompile_failure);
            EXPECT_EQ(r.gas_left, 0);
            EXPECT_EQ(r.status == StatusCode::out_of_gas, cost > gas);
        }
    }
}

}  // namespace
}  // namespace swarm::vm
