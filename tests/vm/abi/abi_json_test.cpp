// The JSON ABI: solc's output read and written back byte for byte, native interfaces written in solc's shape,
// and malformed JSON turned into errors.

#include <gtest/gtest.h>

#include <string>

#include "tests/vm/abi/abi_test_util.hpp"
#include "vm/abi/json/abi_json.hpp"

using namespace swarm;
using namespace swarm::vm;

TEST(AbiJsonTest, SolcOutputRoundTripsByteForByte) {
    const auto s = swarm::vm::test::vectors("solc_vectors.json");
    const std::string solc_abi = s["abi"];
    const auto abi = parse_abi_json(solc_abi);
    ASSERT_TRUE(abi) << abi.error().message;
    EXPECT_EQ(to_json(*abi), solc_abi);
    ASSERT_TRUE(abi->constructor);
    EXPECT_EQ(abi->constructor->state_mutability, StateMutability::payable);
    EXPECT_EQ(abi->fallback, StateMutability::payable);
    EXPECT_TRUE(abi->receive);
    EXPECT_EQ(abi->errors.size(), 2u);
    EXPECT_EQ(abi->events.size(), 3u);
    for (const auto& [sig, id] : s["methodIdentifiers"].items()) {
        const AbiFunction* f = nullptr;
        for (const auto& fn : abi->functions)
            if (fn.canonical() == sig) f = &fn;
        ASSERT_NE(f, nullptr) << sig;
        EXPECT_EQ(to_hex(bytes_view{f->selector().data(), 4}), id.get<std::string>());
    }
    const AbiFunction* cluster = abi->find_function("cluster");
    ASSERT_NE(cluster, nullptr);
    EXPECT_EQ(cluster->outputs[0].internal_type, "struct Probe.Cluster");
    EXPECT_EQ(cluster->outputs[0].type.canonical(), "((int256,int256,uint8,string)[],bytes32,uint64[3])");
}

TEST(AbiJsonTest, NativeInterfaceIsWrittenInSolcShape) {
    ContractAbi abi;
    abi.functions.push_back(*parse_function_signature("function submitReport(int256 x, int256 y, uint8 kind) returns (uint256 reportId)"));
    abi.events.push_back(*parse_event_signature("Reward(uint256 indexed reportId,address indexed robot,int256 amount)"));
    EXPECT_EQ(to_json(abi),
              R"([{"anonymous":false,"inputs":[{"indexed":true,"internalType":"uint256","name":"reportId","type":"uint256"},)"
              R"({"indexed":true,"internalType":"address","name":"robot","type":"address"},)"
              R"({"indexed":false,"internalType":"int256","name":"amount","type":"int256"}],"name":"Reward","type":"event"},)"
              R"({"inputs":[{"internalType":"int256","name":"x","type":"int256"},{"internalType":"int256","name":"y","type":"int256"},)"
              R"({"internalType":"uint8","name":"kind","type":"uint8"}],"name":"submitReport","outputs":)"
              R"([{"internalType":"uint256","name":"reportId","type":"uint256"}],"stateMutability":"nonpayable","type":"function"}])");
    const auto back = parse_abi_json(to_json(abi));
    ASSERT_TRUE(back);
    EXPECT_EQ(back->functions[0].canonical(), abi.functions[0].canonical());
    EXPECT_EQ(back->events[0].topic0(), abi.events[0].topic0());
}

TEST(AbiJsonTest, ReadsLegacyAndArtifactForms) {
    const auto legacy = parse_abi_json(
        R"([{"constant":true,"inputs":[],"name":"get","outputs":[{"name":"","type":"uint256"}]},)"
        R"({"payable":true,"inputs":[],"name":"pay","outputs":[],"type":"function"}])");
    ASSERT_TRUE(legacy) << legacy.error().message;
    EXPECT_EQ(legacy->functions[0].state_mutability, StateMutability::view);
    EXPECT_EQ(legacy->functions[1].state_mutability, StateMutability::payable);
    const auto artifact = parse_abi_json(R"({"contractName":"X","abi":[{"type":"receive","stateMutability":"payable"}]})");
    ASSERT_TRUE(artifact);
    EXPECT_TRUE(artifact->receive);
    const auto nested = parse_abi_json(
        R"([{"type":"function","name":"f","inputs":[{"name":"a","type":"tuple[2][]","components":[)"
        R"({"name":"b","type":"tuple","components":[{"name":"c","type":"string"}]},{"name":"d","type":"uint8[3]"}]}]}])");
    ASSERT_TRUE(nested) << nested.error().message;
    EXPECT_EQ(nested->functions[0].canonical(), "f(((string),uint8[3])[2][])");
}

TEST(AbiJsonTest, MalformedInputIsAnErrorNotAThrow) {
    for (const char* bad : {
             "", "{", "[1]", "{}", R"({"abi":3})", "[{\"type\":\"function\"}]",
             R"([{"type":"function","name":"f","inputs":[{"name":"a"}]}])",
             R"([{"type":"function","name":"f","inputs":[{"name":"a","type":"uint7"}]}])",
             R"([{"type":"function","name":"f","inputs":[{"name":"a","type":"tuple"}]}])",
             R"([{"type":"function","name":"f","inputs":[{"name":"a","type":"tuple","components":[]}]}])",
             R"([{"type":"function","name":"f","inputs":[{"name":"a","type":"tuple[x]","components":[{"type":"bool"}]}]}])",
             R"([{"type":"function","name":"f","inputs":[{"name":"a","type":"tuple[0]","components":[{"type":"bool"}]}]}])",
             R"([{"type":"function","name":7}])", R"([{"type":"function","name":"f","inputs":{}}])",
             R"([{"type":"function","name":"f","stateMutability":"cheap"}])", R"([{"type":"nonsense"}])",
             R"([{"type":"event","name":"E","anonymous":"no"}])",
             R"([{"type":"event","name":"E","inputs":[{"type":"bool","indexed":true},{"type":"bool","indexed":true},)"
             R"({"type":"bool","indexed":true},{"type":"bool","indexed":true}]}])",
             R"([{"type":"constructor"},{"type":"constructor"}])"}) {
        const auto r = parse_abi_json(bad);
        EXPECT_FALSE(r) << bad;
    }
    std::string deep = R"([{"type":"function","name":"f","inputs":[)";
    for (int i = 0; i < 40; ++i) deep += R"({"type":"tuple","components":[)";
    deep += R"({"type":"bool"})";
    for (int i = 0; i < 40; ++i) deep += "]}";
    deep += "]}]";
    const auto r = parse_abi_json(deep);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("deep"), std::string::npos) << r.error().message;
}
