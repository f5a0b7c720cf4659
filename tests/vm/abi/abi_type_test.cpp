// Type strings: parsing, canonical forms, static/dynamic classification and the limits on hostile types.

#include <gtest/gtest.h>

#include <string>

#include "tests/vm/abi/abi_test_util.hpp"
#include "vm/abi/abi_type.hpp"

using namespace swarm::vm;

namespace {

std::string canon(std::string_view s) {
    auto t = parse_abi_type(s);
    return t ? t->canonical() : "error: " + std::string(to_string(t.error()));
}

AbiError error_of(std::string_view s) {
    auto t = parse_abi_type(s);
    EXPECT_FALSE(t) << s;
    return t ? AbiError::bad_type : t.error();
}

}  // namespace

TEST(AbiTypeTest, ParsesEveryElementaryType) {
    for (unsigned bits = 8; bits <= 256; bits += 8) {
        EXPECT_EQ(canon("uint" + std::to_string(bits)), "uint" + std::to_string(bits));
        EXPECT_EQ(canon("int" + std::to_string(bits)), "int" + std::to_string(bits));
    }
    for (unsigned n = 1; n <= 32; ++n) EXPECT_EQ(canon("bytes" + std::to_string(n)), "bytes" + std::to_string(n));
    EXPECT_EQ(canon("uint"), "uint256");
    EXPECT_EQ(canon("int"), "int256");
    EXPECT_EQ(canon("address"), "address");
    EXPECT_EQ(canon("bool"), "bool");
    EXPECT_EQ(canon("bytes"), "bytes");
    EXPECT_EQ(canon("string"), "string");
    const auto t = swarm::vm::test::type("int24");
    EXPECT_EQ(t.kind(), AbiKind::signed_int);
    EXPECT_EQ(t.size(), 24u);
    EXPECT_FALSE(t.is_dynamic());
    EXPECT_EQ(t.head_size(), 32u);
}

TEST(AbiTypeTest, ParsesArraysAndTuples) {
    EXPECT_EQ(canon("address[]"), "address[]");
    EXPECT_EQ(canon("(uint256,string)[3]"), "(uint256,string)[3]");
    EXPECT_EQ(canon(" tuple( uint a , string  b )[ 3 ] [] "), "(uint256,string)[3][]");
    EXPECT_EQ(canon("((uint8,bytes32)[2],bool)"), "((uint8,bytes32)[2],bool)");
    EXPECT_EQ(canon("uint8[][2][]"), "uint8[][2][]");

    const auto a = swarm::vm::test::type("uint256[2][3]");
    EXPECT_EQ(a.kind(), AbiKind::fixed_array);
    EXPECT_EQ(a.length(), 3u);  // the outermost dimension is the last one written
    EXPECT_EQ(a.element().length(), 2u);
    EXPECT_EQ(a.head_size(), 6u * 32);
    EXPECT_FALSE(a.is_dynamic());

    const auto s = swarm::vm::test::type("(uint256 id,string tag)");
    ASSERT_EQ(s.components().size(), 2u);
    EXPECT_EQ(s.components()[0].name, "id");
    EXPECT_EQ(s.components()[1].name, "tag");
    EXPECT_TRUE(s.is_dynamic());
    EXPECT_EQ(s.head_size(), 32u);

    EXPECT_TRUE(swarm::vm::test::type("string[2]").is_dynamic());
    EXPECT_FALSE(swarm::vm::test::type("(uint256,bool)[4]").is_dynamic());
    EXPECT_EQ(swarm::vm::test::type("(uint256,bool)[4]").head_size(), 8u * 32);
    EXPECT_TRUE(swarm::vm::test::type("uint256[]").is_dynamic());
}

TEST(AbiTypeTest, RejectsMalformedAndUnsupportedTypes) {
    for (const char* bad : {"", "uint7", "uint0", "uint264", "uint08", "int1", "bytes0", "bytes33", "bytes01",
                            "Uint256", "uint256 ", "address payable x", "uint256[", "uint256]", "uint256[-1]",
                            "uint256[0]", "uint256[01]", "uint256[1a]", "()", "(uint256", "(uint256,)", "(,uint256)",
                            "tuple", "tuple[]", "fixed128x18", "ufixed", "function", "mapping(uint=>uint)",
                            "uint256 uint256", "(uint256 1x)", "string[]x"}) {
        if (std::string_view(bad) == "uint256 ") {
            EXPECT_TRUE(parse_abi_type(bad)) << "trailing space is allowed";
            continue;
        }
        EXPECT_FALSE(parse_abi_type(bad)) << bad;
    }
}

TEST(AbiTypeTest, BoundsHostileTypes) {
    std::string deep;
    for (int i = 0; i < 100; ++i) deep += "(";
    deep += "uint256";
    for (int i = 0; i < 100; ++i) deep += ")";
    EXPECT_EQ(error_of(deep), AbiError::type_too_deep);

    std::string many_dims = "uint8";
    for (int i = 0; i < 40; ++i) many_dims += "[]";
    EXPECT_EQ(error_of(many_dims), AbiError::type_too_deep);

    // Within the limit: 31 levels.
    std::string ok = "uint8";
    for (int i = 0; i < 31; ++i) ok += "[]";
    EXPECT_TRUE(parse_abi_type(ok));

    EXPECT_EQ(error_of("uint256[4294967296][4294967296]"), AbiError::type_too_large);
    EXPECT_EQ(error_of("uint256[99999999999999999999]"), AbiError::bad_type);
    EXPECT_EQ(error_of("uint256[134217729]"), AbiError::type_too_large);  // 2^32 + 32 bytes
    EXPECT_TRUE(parse_abi_type("uint256[134217728]"));                   // exactly 2^32 bytes
}

TEST(AbiTypeTest, StructuralEqualityIgnoresNames) {
    EXPECT_EQ(swarm::vm::test::type("(uint256 a,string b)"), swarm::vm::test::type("(uint,string)"));
    EXPECT_NE(swarm::vm::test::type("(uint256,string)"), swarm::vm::test::type("(uint256,bytes)"));
    EXPECT_NE(swarm::vm::test::type("uint256[2]"), swarm::vm::test::type("uint256[3]"));
    EXPECT_NE(swarm::vm::test::type("uint256[]"), swarm::vm::test::type("uint256[1]"));
    EXPECT_EQ(AbiType::tuple_of({AbiType::unsigned_int(), AbiType::string()}), swarm::vm::test::type("(uint256,string)"));
    EXPECT_EQ(AbiType::array(AbiType::dynamic_array(AbiType::address()), 2), swarm::vm::test::type("address[][2]"));
}
