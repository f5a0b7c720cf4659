#include "vm/precompiles/blake2f.hpp"

#include <gtest/gtest.h>

#include "tests/vm/precompiles/test_util.hpp"

namespace swarm::vm {
namespace {

using test::hex;
using test::run;

// EIP-152 test vectors 4-8 share h (the BLAKE2b-512 IV xor the parameter block), m = "abc", t = 3; they differ
// in the round count (4 bytes, big-endian) and the final-block flag.
bytes eip152_input(std::string_view rounds_hex, std::string_view flag_hex) {
    std::string h;
    h += rounds_hex;
    h += "48c9bdf267e6096a3ba7ca8485ae67bb2bf894fe72f36e3cf1361d5f3af54fa5"
         "d182e6ad7f520e511f6c3e2b8c68059b6bbd41fbabd9831f79217e1319cde05b";
    h += "616263" + std::string(250, '0');
    h += "0300000000000000"
         "0000000000000000";
    h += flag_hex;
    bytes b = hex(h);
    EXPECT_EQ(b.size(), kBlake2fInputSize);
    return b;
}

struct Eip152Case {
    const char* name;
    const char* rounds;
    const char* flag;
    const char* expected;
    int64_t gas;
};

TEST(Blake2fTest, Eip152Vectors) {
    const Eip152Case cases[] = {
        {"vector 4", "00000000", "01",
         "08c9bcf367e6096a3ba7ca8485ae67bb2bf894fe72f36e3cf1361d5f3af54fa5d282e6ad7f520e511f6c3e2b8c68059b9442be0454"
         "267ce079217e1319cde05b",
         0},
        {"vector 5", "0000000c", "01",
         "ba80a53f981c4d0d6a2797b69f12f6e94c212f14685ac4b74b12bb6fdbffa2d17d87c5392aab792dc252d5de4533cc9518d38aa8db"
         "f1925ab92386edd4009923",
         12},
        {"vector 6", "0000000c", "00",
         "75ab69d3190a562c51aef8d88f1c2775876944407270c42c9844252c26d2875298743e7f6d5ea2f2d3e8d226039cd31b4e426ac4f2"
         "d3d666a610c2116fde4735",
         12},
        {"vector 7", "00000001", "01",
         "b63a380cb2897d521994a85234ee2c181b5f844d2c624c002677e9703449d2fba551b3a8333bcdf5f2f7e08993d53923de3d64fcc6"
         "8c034e717b9293fed7a421",
         1},
        {"vector 8", "007a1200", "01",
         "6d2ce9e534d50e18ff866ae92d70cceba79bbcd14c63819fe48752c8aca87a4bb7dcc230d22a4047f0486cfcfb50a17b24b2899eb8"
         "fca370f22240adb5170189",
         8000000},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const bytes input = eip152_input(c.rounds, c.flag);
        const ExecResult r = run(9, input, c.gas + 7);
        EXPECT_EQ(r.status, StatusCode::success);
        EXPECT_EQ(r.gas_left, 7);
        EXPECT_EQ(to_hex(r.output), c.expected);
        EXPECT_EQ(precompile_gas_cost(test::precompile_address(9), input), c.gas);
        if (c.gas > 0) {
            EXPECT_EQ(run(9, input, c.gas - 1).status, StatusCode::out_of_gas);
        }
    }
}

TEST(Blake2fTest, TwelveRoundsOfAbcIsBlake2b512) {
    // RFC 7693 appendix A: BLAKE2b-512("abc") is one final compression of the IV-derived state.
    const auto out = blake2f(eip152_input("0000000c", "01"));
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(to_hex(bytes_view(out->data(), out->size())).substr(0, 16), "ba80a53f981c4d0d");
}

TEST(Blake2fTest, WrongLengthFails) {
    const bytes good = eip152_input("0000000c", "01");
    const std::vector<bytes> bad = {bytes{}, good.substr(1), good + bytes(1, 0), bytes(4, 0xff)};
    for (const auto& input : bad) {
        SCOPED_TRACE(input.size());
        // A malformed length is priced at 0 (the round count is not read), so it fails even without gas.
        EXPECT_EQ(precompile_gas_cost(test::precompile_address(9), input), 0);
        const ExecResult r = run(9, input, 0);
        EXPECT_EQ(r.status, StatusCode::precompile_failure);
        EXPECT_EQ(r.gas_left, 0);
        EXPECT_TRUE(r.output.empty());
        EXPECT_EQ(blake2f(input).error(), Blake2fError::kBadLength);
    }
}

TEST(Blake2fTest, FinalFlagMustBeZeroOrOne) {
    for (const char* flag : {"02", "ff", "10"}) {
        SCOPED_TRACE(flag);
        const bytes input = eip152_input("0000000c", flag);
        const ExecResult r = run(9, input, 1000);
        EXPECT_EQ(r.status, StatusCode::precompile_failure);
        EXPECT_EQ(r.gas_left, 0);
        EXPECT_EQ(blake2f(input).error(), Blake2fError::kBadFinalFlag);
    }
}

TEST(Blake2fTest, RoundCountIsTheBigEndianPrefix) {
    EXPECT_EQ(blake2f_rounds(hex("ffffffff")), 0xffffffffu);
    EXPECT_EQ(blake2f_rounds(hex("00000102")), 258u);
    EXPECT_EQ(blake2f_rounds(hex("0001")), 0u);
    // The maximum round count is priced (4.29e9 gas) and simply out of gas below that.
    EXPECT_EQ(run(9, eip152_input("ffffffff", "01"), 1'000'000).status, StatusCode::out_of_gas);
}

}  // namespace
}  // namespace swarm::vm
