// Golden vectors: ethereum/tests ABITests, and encodings, selectors, event logs, calls and revert data made
// with ethers v6 and solc (tests/vm/abi/gen_ethers_vectors.js wrote ethers_vectors.json and
// solc_vectors.json; the test needs no npm).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/vm/abi/abi_test_util.hpp"
#include "vm/abi/codec.hpp"
#include "vm/abi/event.hpp"
#include "vm/abi/revert.hpp"
#include "vm/abi/signature.hpp"

using namespace swarm;
using namespace swarm::vm;
using nlohmann::json;
using swarm::vm::test::hex;
using swarm::vm::test::type;
using swarm::vm::test::value_from_json;

namespace {

std::vector<AbiValue> values_of(const std::vector<AbiType>& types, const json& values) {
    std::vector<AbiValue> out;
    for (size_t i = 0; i < types.size(); ++i) out.push_back(value_from_json(types[i], values.at(i)));
    return out;
}

std::vector<AbiValue> values_of(const std::vector<AbiParam>& params, const json& values) {
    return values_of(types_of(params), values);
}

std::string selector_hex(const Selector& s) { return to_hex_0x(bytes_view{s.data(), s.size()}); }

}  // namespace

TEST(AbiVectorsTest, EthereumTestsAbiTests) {
    const json cases = json::parse(swarm::vm::test::read_file(std::string(SWARM_FIXTURES_DIR) +
                                                              "/ethereum-tests/ABITests/basic_abi_tests.json"));
    ASSERT_GE(cases.size(), 3u);
    for (const auto& [name, c] : cases.items()) {
        std::vector<AbiType> types;
        for (const auto& t : c["types"]) types.push_back(type(t.get<std::string>()));
        const auto values = values_of(types, c["args"]);
        const auto enc = abi_encode(types, values);
        ASSERT_TRUE(enc) << name;
        EXPECT_EQ(to_hex(*enc), c["result"].get<std::string>()) << name;
        const auto dec = abi_decode(types, *enc, {.canonical = true});
        ASSERT_TRUE(dec) << name;
        EXPECT_EQ(*dec, values) << name;
    }
}

TEST(AbiVectorsTest, EthersEncodingsEncodeAndDecodeIdentically) {
    const json v = swarm::vm::test::vectors("ethers_vectors.json");
    ASSERT_GE(v["encodings"].size(), 15u);
    for (const auto& c : v["encodings"]) {
        const std::string name = c["name"];
        std::vector<AbiType> types;
        for (const auto& t : c["types"]) types.push_back(type(t.get<std::string>()));
        const auto values = values_of(types, c["values"]);
        const auto enc = abi_encode(types, values);
        ASSERT_TRUE(enc) << name << ": " << to_string(enc.error());
        EXPECT_EQ(to_hex_0x(*enc), c["encoded"].get<std::string>()) << name;
        const auto dec = abi_decode(types, hex(c["encoded"].get<std::string>()), {.canonical = true});
        ASSERT_TRUE(dec) << name << ": " << to_string(dec.error());
        EXPECT_EQ(*dec, values) << name;
    }
}

TEST(AbiVectorsTest, SelectorsAndTopicsMatchEthers) {
    const json v = swarm::vm::test::vectors("ethers_vectors.json");
    for (const auto& s : v["selectors"]) {
        const std::string sig = s["signature"];
        EXPECT_EQ(selector_hex(selector(sig)), s["selector"].get<std::string>()) << sig;
        EXPECT_EQ(event_topic(sig).hex(), s["hash"].get<std::string>()) << sig;
        const auto f = parse_function_signature(sig);
        ASSERT_TRUE(f) << sig;
        EXPECT_EQ(f->canonical(), sig);
        EXPECT_EQ(selector_hex(f->selector()), s["selector"].get<std::string>()) << sig;
    }
    EXPECT_EQ(selector_word(selector("transfer(address,uint256)")), 0xa9059cbbu);
}

TEST(AbiVectorsTest, EventLogsMatchEthers) {
    const json v = swarm::vm::test::vectors("ethers_vectors.json");
    ASSERT_GE(v["events"].size(), 4u);
    for (const auto& c : v["events"]) {
        const std::string sig = c["signature"];
        const auto e = parse_event_signature(sig);
        ASSERT_TRUE(e) << sig;
        const auto args = values_of(e->inputs, c["values"]);
        const auto log = encode_event(*e, args);
        ASSERT_TRUE(log) << sig << ": " << to_string(log.error());
        std::vector<Hash> topics;
        for (const auto& t : c["topics"]) topics.push_back(*Hash::from_hex(t.get<std::string>()));
        EXPECT_EQ(log->topics, topics) << sig;
        EXPECT_EQ(to_hex_0x(log->data), c["data"].get<std::string>()) << sig;
        const auto back = decode_event(*e, topics, hex(c["data"].get<std::string>()));
        ASSERT_TRUE(back) << sig;
        for (size_t i = 0; i < args.size(); ++i) {
            const bool hashed = e->inputs[i].indexed && e->inputs[i].type.is_dynamic();
            if (hashed) {
                EXPECT_EQ((*back)[i], AbiValue::of_bytes(*encode_topic(e->inputs[i].type, args[i])))
                    << sig << " arg " << i;
            } else {
                EXPECT_EQ((*back)[i], args[i]) << sig << " arg " << i;
            }
        }
    }
}

TEST(AbiVectorsTest, CallAndReturnDataMatchEthers) {
    const json c = swarm::vm::test::vectors("ethers_vectors.json")["call"];
    const auto f = parse_function_signature(c["signature"].get<std::string>());
    ASSERT_TRUE(f);
    EXPECT_EQ(f->canonical(), "submitReport(int256,int256,uint8)");
    ASSERT_EQ(f->outputs.size(), 1u);
    const auto args = values_of(f->inputs, c["args"]);
    const auto calldata = encode_call(*f, args);
    ASSERT_TRUE(calldata);
    EXPECT_EQ(to_hex_0x(*calldata), c["calldata"].get<std::string>());
    EXPECT_EQ(*decode_call(*f, *calldata), args);
    const auto rets = values_of(f->outputs, c["returns"]);
    EXPECT_EQ(to_hex_0x(*encode_return(*f, rets)), c["returndata"].get<std::string>());
    EXPECT_EQ(*decode_return(*f, hex(c["returndata"].get<std::string>())), rets);
}

TEST(AbiVectorsTest, RevertDataMatchesEthers) {
    const json r = swarm::vm::test::vectors("ethers_vectors.json")["reverts"];
    for (const auto& e : r["error_string"]) {
        const std::string msg = e["message"];
        EXPECT_EQ(to_hex_0x(encode_error_string(msg)), e["data"].get<std::string>());
        EXPECT_EQ(*decode_error_string(hex(e["data"].get<std::string>())), msg);
    }
    for (const auto& p : r["panic"]) {
        const uint256 code = swarm::vm::test::integer(p["code"]);
        EXPECT_EQ(to_hex_0x(encode_panic(code)), p["data"].get<std::string>());
        EXPECT_EQ(*decode_panic(hex(p["data"].get<std::string>())), code);
    }
    EXPECT_EQ(to_hex_0x(encode_panic(PanicCode::arithmetic)), r["panic"][1]["data"].get<std::string>());
    const auto bad = parse_error_signature(r["custom"]["signature"].get<std::string>());
    ASSERT_TRUE(bad);
    const auto args = values_of(bad->inputs, r["custom"]["args"]);
    EXPECT_EQ(to_hex_0x(*encode_custom_error(*bad, args)), r["custom"]["data"].get<std::string>());
    EXPECT_EQ(*decode_custom_error(*bad, hex(r["custom"]["data"].get<std::string>())), args);
}

TEST(AbiVectorsTest, SolcMethodIdentifiers) {
    const json s = swarm::vm::test::vectors("solc_vectors.json");
    ASSERT_GE(s["methodIdentifiers"].size(), 5u);
    for (const auto& [sig, id] : s["methodIdentifiers"].items()) {
        const auto f = parse_function_signature(sig);
        ASSERT_TRUE(f) << sig;
        EXPECT_EQ(f->canonical(), sig);
        EXPECT_EQ(selector_hex(f->selector()), "0x" + id.get<std::string>()) << sig;
    }
    for (const auto& [sig, topic] : s["eventTopics"].items()) {
        const auto e = parse_event_signature(sig);
        ASSERT_TRUE(e) << sig;
        EXPECT_EQ(e->topic0().hex(), topic.get<std::string>()) << sig;
    }
}
