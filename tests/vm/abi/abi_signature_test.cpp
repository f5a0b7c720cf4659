// Signatures, selectors, events (including hashed indexed values) and revert payloads.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/vm/abi/abi_test_util.hpp"
#include "vm/abi/event.hpp"
#include "vm/abi/revert.hpp"
#include "vm/abi/signature.hpp"
#include "vm/crypto/keccak.hpp"

using namespace swarm;
using namespace swarm::vm;
using swarm::vm::test::hex;
using swarm::vm::test::type;

TEST(AbiSignatureTest, ParsesCanonicalAndHumanReadableFunctions) {
    const auto f = parse_function_signature("submitReport(int256,int256,uint8)");
    ASSERT_TRUE(f);
    EXPECT_EQ(f->name, "submitReport");
    EXPECT_EQ(f->inputs.size(), 3u);
    EXPECT_EQ(f->state_mutability, StateMutability::nonpayable);

    const auto g = parse_function_signature(
        "function transfer(address to, uint amount) external payable returns (bool ok)");
    ASSERT_TRUE(g);
    EXPECT_EQ(g->canonical(), "transfer(address,uint256)");
    EXPECT_EQ(g->inputs[0].name, "to");
    EXPECT_EQ(g->inputs[1].name, "amount");
    EXPECT_EQ(g->state_mutability, StateMutability::payable);
    ASSERT_EQ(g->outputs.size(), 1u);
    EXPECT_EQ(g->outputs[0].name, "ok");
    EXPECT_EQ(selector_word(g->selector()), 0xa9059cbbu);

    const auto h = parse_function_signature(
        "function pts(tuple(int256 x, int256 y, string tag)[] calldata ps, (int256,int256,string) memory q) "
        "public view returns ((int256,int256,string)[2] memory)");
    ASSERT_TRUE(h);
    EXPECT_EQ(h->canonical(), "pts((int256,int256,string)[],(int256,int256,string))");
    EXPECT_EQ(selector_word(h->selector()), 0xaacea2abu);  // solc 0.8.26 methodIdentifiers
    EXPECT_EQ(h->state_mutability, StateMutability::view);
    EXPECT_EQ(h->inputs[0].type.element().components()[2].name, "tag");

    const auto empty = parse_function_signature("f()");
    ASSERT_TRUE(empty);
    EXPECT_TRUE(empty->inputs.empty());
    EXPECT_EQ(parse_function_signature("function g(address payable to) view")->canonical(), "g(address)");
}

TEST(AbiSignatureTest, RejectsMalformedSignatures) {
    for (const char* bad : {"", "f", "f(", "f(uint256", "f(uint256,)", "(uint256)", "f(uint7)", "f() view view",
                            "f() returns", "f() returns (uint256", "f() bogus", "f(uint256 a b)", "f(uint256) x()",
                            "f(uint256 indexed a)", "1f()"}) {
        EXPECT_FALSE(parse_function_signature(bad)) << bad;
    }
    EXPECT_EQ(parse_function_signature("f(uint7)").error(), AbiError::bad_signature);
    std::string deep = "f(";
    for (int i = 0; i < 50; ++i) deep += "(";
    deep += "uint8";
    for (int i = 0; i < 50; ++i) deep += ")";
    EXPECT_EQ(parse_function_signature(deep + ")").error(), AbiError::type_too_deep);
}

TEST(AbiSignatureTest, ParsesEvents) {
    const auto e = parse_event_signature("Reward(uint256 indexed reportId,address indexed robot,int256 amount)");
    ASSERT_TRUE(e);
    EXPECT_EQ(e->canonical(), "Reward(uint256,address,int256)");
    EXPECT_TRUE(e->inputs[0].indexed);
    EXPECT_TRUE(e->inputs[1].indexed);
    EXPECT_FALSE(e->inputs[2].indexed);
    EXPECT_EQ(e->inputs[2].name, "amount");
    EXPECT_FALSE(e->anonymous);
    EXPECT_EQ(e->topic0(), keccak256(as_bytes("Reward(uint256,address,int256)")));

    const auto a = parse_event_signature("event A(uint8 indexed a, uint8 indexed b, uint8 indexed c, uint8 indexed d) anonymous");
    ASSERT_TRUE(a);
    EXPECT_TRUE(a->anonymous);
    EXPECT_EQ(parse_event_signature("A(uint8 indexed a, uint8 indexed b, uint8 indexed c, uint8 indexed d)").error(),
              AbiError::too_many_indexed);
    EXPECT_FALSE(parse_event_signature("A(uint8 a indexed)"));
    EXPECT_FALSE(parse_event_signature("A(uint8 indexed indexed)"));
    // "indexed" alone names nothing: a parameter may be called anything else.
    EXPECT_EQ(parse_event_signature("A(uint8 indexed value)")->inputs[0].name, "value");
}

TEST(AbiSignatureTest, IndexedDynamicValuesAreHashed) {
    const auto e = parse_event_signature(
        "E(string indexed s, uint256[] indexed a, (uint8,string) indexed t, bool flag)");
    ASSERT_TRUE(e);
    const std::vector<AbiValue> args{
        AbiValue::of_string("landmark"),
        AbiValue::of_list({AbiValue::of_uint(1), AbiValue::of_uint(2)}),
        AbiValue::of_list({AbiValue::of_uint(7), AbiValue::of_string("a")}),
        AbiValue::of_bool(true),
    };
    const auto log = encode_event(*e, args);
    ASSERT_TRUE(log);
    ASSERT_EQ(log->topics.size(), 4u);
    EXPECT_EQ(log->topics[0], keccak256(as_bytes("E(string,uint256[],(uint8,string),bool)")));
    // Solidity docs, "Encoding of Indexed Event Parameters": a string is hashed unpadded...
    EXPECT_EQ(log->topics[1], keccak256(as_bytes("landmark")));
    // ...arrays and structs are the concatenation of their elements' encodings, each padded, no lengths.
    EXPECT_EQ(log->topics[2], keccak256(to_be_bytes(1) + to_be_bytes(2)));
    bytes padded_a(as_bytes("a"));
    padded_a.resize(32, 0);
    EXPECT_EQ(log->topics[3], keccak256(to_be_bytes(7) + padded_a));
    EXPECT_EQ(log->data, to_be_bytes(1));

    const auto back = decode_event(*e, log->topics, log->data);
    ASSERT_TRUE(back);
    EXPECT_EQ((*back)[0], AbiValue::of_bytes(log->topics[1].view()));
    EXPECT_EQ((*back)[2], AbiValue::of_bytes(log->topics[3].view()));
    EXPECT_EQ((*back)[3], AbiValue::of_bool(true));

    std::vector<Hash> fewer(log->topics.begin(), log->topics.end() - 1);
    EXPECT_EQ(decode_event(*e, fewer, log->data).error(), AbiError::bad_topics);
    std::vector<Hash> wrong0 = log->topics;
    wrong0[0] = Hash{};
    EXPECT_EQ(decode_event(*e, wrong0, log->data).error(), AbiError::bad_topics);
    EXPECT_EQ(encode_event(*e, std::vector<AbiValue>(args.begin(), args.end() - 1)).error(), AbiError::too_many_values);
}

TEST(AbiSignatureTest, IndexedValueTopicsAreDecodedStrictly) {
    const auto e = parse_event_signature("T(address indexed from, int8 indexed d)");
    ASSERT_TRUE(e);
    const std::vector<AbiValue> args{AbiValue::of_address(*Address::from_hex("0x000000000000000000000000000000000000dead")),
                                     AbiValue::of_int(-3)};
    const auto log = encode_event(*e, args);
    ASSERT_TRUE(log);
    EXPECT_EQ(*decode_event(*e, log->topics, log->data), args);
    auto dirty = log->topics;
    dirty[1].bytes[0] = 1;  // address with a high byte set
    EXPECT_EQ(decode_event(*e, dirty, log->data).error(), AbiError::dirty_bits);
    AbiEvent over = *e;
    for (int i = 0; i < 2; ++i) over.inputs.push_back(AbiParam{"x", AbiType::boolean(), true, {}});
    EXPECT_EQ(encode_event(over, std::vector<AbiValue>(4, AbiValue::of_bool(true))).error(), AbiError::too_many_indexed);
}

TEST(AbiSignatureTest, RevertPayloads) {
    const bytes err = encode_error_string("not enough deposit");
    EXPECT_EQ(to_hex(err.substr(0, 4)), "08c379a0");
    EXPECT_EQ(*decode_error_string(err), "not enough deposit");
    const bytes panic = encode_panic(PanicCode::division_by_zero);
    EXPECT_EQ(to_hex(panic),
              "4e487b71"
              "0000000000000000000000000000000000000000000000000000000000000012");
    EXPECT_EQ(*decode_panic(panic), uint256{0x12});
    EXPECT_EQ(decode_error_string(panic).error(), AbiError::bad_selector);
    EXPECT_EQ(decode_panic(err).error(), AbiError::bad_selector);
    EXPECT_EQ(decode_panic(hex("0x4e48")).error(), AbiError::bad_selector);
    EXPECT_EQ(decode_error_string(hex("0x08c379a0")).error(), AbiError::truncated);
    bytes cut = err;
    cut.resize(4 + 64 + 5);
    EXPECT_EQ(decode_error_string(cut).error(), AbiError::length_too_large);
    EXPECT_EQ(selector("Error(string)"), kErrorStringSelector);
    EXPECT_EQ(selector("Panic(uint256)"), kPanicSelector);
}

TEST(AbiSignatureTest, ContractAbiLookups) {
    ContractAbi abi;
    abi.functions.push_back(*parse_function_signature("submitReport(int256,int256,uint8)"));
    abi.functions.push_back(*parse_function_signature("balanceOf(address)"));
    abi.events.push_back(*parse_event_signature("Reward(uint256 indexed reportId,address indexed robot,int256 amount)"));
    EXPECT_EQ(abi.find_function(selector("balanceOf(address)"))->name, "balanceOf");
    EXPECT_EQ(abi.find_function("submitReport")->inputs.size(), 3u);
    EXPECT_EQ(abi.find_function(Selector{0, 0, 0, 0}), nullptr);
    EXPECT_EQ(abi.find_event(event_topic("Reward(uint256,address,int256)"))->name, "Reward");
    EXPECT_EQ(abi.find_event(Hash{}), nullptr);
    const auto call = encode_call(*abi.find_function("balanceOf"), std::vector<AbiValue>{AbiValue::of_address({})});
    ASSERT_TRUE(call);
    EXPECT_EQ(decode_call(*abi.find_function("submitReport"), *call).error(), AbiError::bad_selector);
    EXPECT_EQ(call_selector(hex("0x0102")).error(), AbiError::bad_selector);
}
