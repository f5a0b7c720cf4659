#include "vm/precompiles/modexp.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tests/vm/precompiles/test_util.hpp"

namespace swarm::vm {
namespace {

using test::hex;
using test::run;

// A 32-byte big-endian length word.
bytes word(uint64_t v) {
    bytes w(32, 0);
    for (int i = 0; i < 8; ++i) w[31 - i] = static_cast<uint8_t>(v >> (8 * i));
    return w;
}

bytes header(uint64_t base_len, uint64_t exp_len, uint64_t mod_len) {
    return word(base_len) + word(exp_len) + word(mod_len);
}

TEST(ModexpTest, Eip198AndNagydaniVectors) {
    test::check_vectors(5, "modexp.json");
}

TEST(ModexpTest, Eip2565GasDependsOnLengthsAndExponentHead) {
    // The go-ethereum modexp_eip2565 prices of the nagydani-3..5 vectors, rebuilt from their lengths and
    // exponents (the price never looks at the base or the modulus values).
    struct Case {
        uint64_t len;
        bytes exp;
        uint64_t gas;
    };
    const Case cases[] = {
        {256, hex("02"), 341},   {256, hex("03"), 341},   {256, hex("010001"), 5461},
        {512, hex("02"), 1365},  {512, hex("03"), 1365},  {512, hex("010001"), 21845},
        {1024, hex("02"), 5461}, {1024, hex("03"), 5461}, {1024, hex("010001"), 87381},
    };
    for (const auto& c : cases) {
        const bytes input = header(c.len, c.exp.size(), c.len) + bytes(c.len, 0x11) + c.exp + bytes(c.len, 0x33);
        EXPECT_EQ(modexp_gas(input), c.gas) << c.len << " " << to_hex(c.exp);
    }
}

TEST(ModexpTest, GasOfLongExponentsCountsTheTail) {
    // exp_len 64 with head 1: iteration_count = 8 * (64 - 32) + 0; words = 4 -> 16 * 256 / 3.
    bytes exp(64, 0);
    exp[31] = 1;
    EXPECT_EQ(modexp_gas(header(32, 64, 32) + bytes(32, 7) + exp + bytes(32, 9)), 16u * 256 / 3);
    // Head 0x80 in the first byte: bit length 256, so 255 more.
    exp[0] = 0x80;
    EXPECT_EQ(modexp_gas(header(32, 64, 32) + bytes(32, 7) + exp + bytes(32, 9)), 16u * (256 + 255) / 3);
    // An exponent head past the end of the input reads as zero: iteration_count = max(8 * 32, 1).
    EXPECT_EQ(modexp_gas(header(32, 64, 32)), 16u * 256 / 3);
    // A short head is shifted left by its missing bytes: 0x01 followed by 31 implicit zero bytes.
    EXPECT_EQ(modexp_gas(header(0, 32, 32) + hex("01")), 16u * 248 / 3);
}

TEST(ModexpTest, MinimumGasIs200) {
    EXPECT_EQ(modexp_gas(bytes{}), 200u);
    EXPECT_EQ(modexp_gas(header(1, 1, 1) + hex("020305")), 200u);
    // Zero base and modulus lengths cost the minimum whatever the exponent length, and return nothing.
    bytes huge_exp = word(0) + bytes(32, 0xff) + word(0);
    EXPECT_EQ(modexp_gas(huge_exp), 200u);
    const ExecResult r = run(5, huge_exp, 200);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_TRUE(r.output.empty());
}

TEST(ModexpTest, HugeLengthsAreOutOfGasWithoutAllocating) {
    const bytes all_ones(32, 0xff);
    const std::vector<bytes> inputs = {
        all_ones + word(1) + word(1),                   // base_len 2^256 - 1
        word(1) + word(1) + all_ones,                   // mod_len 2^256 - 1
        word(1) + all_ones + word(1),                   // exp_len 2^256 - 1
        word(uint64_t{1} << 40) + word(1) + word(1),    // 1 TiB base
        word(32) + word(uint64_t{1} << 62) + word(32),  // iteration count beyond 2^64
    };
    for (const auto& in : inputs) {
        SCOPED_TRACE(to_hex(in));
        EXPECT_EQ(modexp_gas(in), UINT64_MAX);
        const ExecResult r = run(5, in, INT64_MAX);
        EXPECT_EQ(r.status, StatusCode::out_of_gas);
        EXPECT_EQ(r.gas_left, 0);
    }
    // A 4 GiB modulus is priced at about 9.6e16 gas: payable only in theory, and refused as out of gas.
    const bytes four_gib = header(1, 1, uint64_t{1} << 32);
    EXPECT_EQ(modexp_gas(four_gib), (uint64_t{1} << 58) / 3);
    EXPECT_EQ(run(5, four_gib, INT64_MAX - 1).status, StatusCode::out_of_gas);
    // Large but priced: 2^24 + 1 bytes of modulus is payable in principle, but is refused as out of gas.
    const bytes over = header(0, 0, kMaxModexpModulusLength + 1);
    EXPECT_LT(modexp_gas(over), UINT64_MAX);
    EXPECT_EQ(modexp(over).error(), ModexpError::kTooLarge);
    EXPECT_EQ(run(5, over, INT64_MAX - 1).status, StatusCode::out_of_gas);
}

TEST(ModexpTest, ZeroModulusGivesZerosOfModulusLength) {
    ExecResult r = run(5, header(1, 1, 4) + hex("03") + hex("05") + hex("00000000"), 1000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 800);
    EXPECT_EQ(to_hex(r.output), "00000000");
    // Modulus entirely past the end of the input.
    r = run(5, header(1, 1, 3) + hex("03") + hex("05"), 1000);
    EXPECT_EQ(to_hex(r.output), "000000");
    // Empty input: all lengths zero, empty output.
    r = run(5, bytes{}, 200);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_TRUE(r.output.empty());
}

TEST(ModexpTest, ZeroExponentAndTrivialModuli) {
    // x^0 mod m = 1, also for x = 0 (EIP-198 takes 0^0 = 1); anything mod 1 is 0.
    EXPECT_EQ(to_hex(run(5, header(1, 1, 1) + hex("07") + hex("00") + hex("05"), 200).output), "01");
    EXPECT_EQ(to_hex(run(5, header(1, 1, 2) + hex("00") + hex("00") + hex("0005"), 200).output), "0001");
    EXPECT_EQ(to_hex(run(5, header(0, 0, 1) + hex("05"), 200).output), "01");
    EXPECT_EQ(to_hex(run(5, header(1, 1, 1) + hex("07") + hex("00") + hex("01"), 200).output), "00");
    EXPECT_EQ(to_hex(run(5, header(1, 1, 1) + hex("00") + hex("05") + hex("07"), 200).output), "00");
    // Base larger than the modulus, even modulus.
    EXPECT_EQ(to_hex(run(5, header(2, 1, 1) + hex("0107") + hex("02") + hex("0a"), 200).output), "09");
}

TEST(ModexpTest, ShortModulusIsRightPaddedWithZeros) {
    // mod_len 2 but one byte present: the modulus is 0x0100 = 256, and 3^5 mod 256 = 243.
    const ExecResult r = run(5, header(1, 1, 2) + hex("03") + hex("05") + hex("01"), 200);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(to_hex(r.output), "00f3");
    // Leading zero length bytes in the lengths and base are fine; trailing input is ignored.
    EXPECT_EQ(to_hex(run(5, header(3, 1, 1) + hex("000002") + hex("0a") + hex("0d") + hex("ffff"), 200).output),
              "0a");  // 2^10 mod 13 = 1024 mod 13 = 10
}

// Square and multiply on 64-bit values through 128-bit products: an independent reference for small cases.
uint64_t reference_modexp(uint64_t b, uint64_t e, uint64_t m) {
    if (m == 0) return 0;
    unsigned __int128 r = 1 % m, x = b % m;
    for (; e != 0; e >>= 1) {
        if (e & 1) r = r * x % m;
        x = x * x % m;
    }
    return static_cast<uint64_t>(r);
}

bytes be_bytes(uint64_t v, size_t len) {
    bytes b(len, 0);
    for (size_t i = 0; i < len && i < 8; ++i) b[len - 1 - i] = static_cast<uint8_t>(v >> (8 * i));
    return b;
}

TEST(ModexpTest, MatchesReferenceOnRandomSmallInputs) {
    std::mt19937_64 rng(20240611);
    for (int i = 0; i < 500; ++i) {
        const size_t bl = rng() % 9, el = rng() % 9, ml = 1 + rng() % 8;
        const auto draw = [&](size_t len) { return len == 0 ? 0 : rng() >> (64 - 8 * len); };
        const uint64_t b = draw(bl), e = draw(el), m = draw(ml);
        const bytes input = header(bl, el, ml) + be_bytes(b, bl) + be_bytes(e, el) + be_bytes(m, ml);
        const auto out = modexp(input);
        ASSERT_TRUE(out.has_value());
        EXPECT_EQ(*out, be_bytes(reference_modexp(b, e, m), ml)) << b << "^" << e << " mod " << m;
    }
}

TEST(ModexpTest, LargeModulusRoundTripsThroughFermat) {
    // For the prime p = 2^521 - 1 (66 bytes), a^(p-1) = 1 and a^p = a.
    bytes p(66, 0xff);
    p[0] = 0x01;
    bytes p_minus_1 = p;
    p_minus_1.back() = 0xfe;
    const bytes a = hex("0123456789abcdef0123456789abcdef");
    auto out = modexp(header(a.size(), 66, 66) + a + p_minus_1 + p);
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(*out, bytes(65, 0) + bytes(1, 1));
    out = modexp(header(a.size(), 66, 66) + a + p + p);
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(*out, bytes(66 - a.size(), 0) + a);
}

}  // namespace
}  // namespace swarm::vm
