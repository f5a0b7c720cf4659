#include "vm/native/execute.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "tests/vm/native/test_host.hpp"
#include "vm/abi/json/abi_json.hpp"
#include "vm/abi/revert.hpp"
#include "vm/native/registry.hpp"

namespace swarm::vm::native {
namespace {

using testing::addr;
using testing::TestHost;

const Event<Address, uint256, std::string> kPing{"event Ping(address indexed from, uint256 indexed n, string note)"};
const ErrorDef<uint256, uint256> kTooBig{"error TooBig(uint256 x, uint256 max)"};

/// A contract exercising every SDK feature; its state is one uint256 at slot 0.
class Sample final : public NativeContract {
  public:
    Sample() : NativeContract("test:sample") {
        method("function set(uint256 v)", &Sample::set);
        method("function get() view returns (uint256)", &Sample::get);
        method("function sneakyWrite() view", &Sample::sneaky_write);
        method("function fail(string why)", &Sample::fail_with_reason);
        method("function setThenFail(uint256 v)", &Sample::set_then_fail);
        method("function divide(uint256 a, uint256 b) pure returns (uint256 q)", &Sample::divide);
        method("function deposit() payable returns (uint256)", &Sample::deposit);
        method("function ping(uint256 n, string note)", &Sample::ping);
        method("function whoami() view returns (address sender, address self, uint256 blockNumber, uint256 time)",
               &Sample::whoami);
        method("function forward(address other, uint256 v)", &Sample::forward);
        method("function forwardFail(address other)", &Sample::forward_fail);
        method("function viewForward(address other, uint256 v) view", &Sample::forward);
        method("function readOther(address other) view returns (uint256)", &Sample::read_other);
        method("function customFail(uint256 x)", &Sample::custom_fail);
        method("function sum(uint256[] xs) pure returns (uint256)", &Sample::sum);
        method("function spend(uint256 units) pure", &Sample::spend);
        method("submitReport(int256,int256,uint8)",
               [](CallContext&, Int256 x, Int256, uint8_t kind) -> std::tuple<Int256, uint8_t> {
                   return {x, kind};
               });
        event(kPing);
        error(kTooBig);
    }

  private:
    static Value<uint256> slot0(CallContext& ctx) { return Value<uint256>(ctx, 0); }

    void set(CallContext& ctx, uint256 v) const { slot0(ctx).set(v); }
    uint256 get(CallContext& ctx) const { return slot0(ctx).get(); }
    void sneaky_write(CallContext& ctx) const { slot0(ctx).set(1); }
    Outcome<void> fail_with_reason(CallContext& ctx, const std::string& why) const { return ctx.revert(why); }
    Outcome<void> set_then_fail(CallContext& ctx, uint256 v) const {
        slot0(ctx).set(v);
        return ctx.revert("after write");
    }
    Outcome<uint256> divide(CallContext& ctx, uint256 a, uint256 b) const {
        if (!b) return ctx.panic(0x12);
        return a / b;
    }
    uint256 deposit(CallContext& ctx) const { return ctx.value(); }
    void ping(CallContext& ctx, uint256 n, const std::string& note) const { ctx.emit(kPing, ctx.sender(), n, note); }
    std::tuple<Address, Address, uint256, uint256> whoami(CallContext& ctx) const {
        return {ctx.sender(), ctx.self(), uint256{static_cast<uint64_t>(ctx.block_number())},
                uint256{static_cast<uint64_t>(ctx.timestamp())}};
    }
    Outcome<void> forward(CallContext& ctx, Address other, uint256 v) const {
        auto r = ctx.call_method(other, "set(uint256)", v);
        if (!r) return ctx.revert_data(r.error().output);
        return {};
    }
    Outcome<void> forward_fail(CallContext& ctx, Address other) const {
        auto r = ctx.call_method(other, "fail(string)", std::string("inner"));
        if (!r) return ctx.revert_data(r.error().output);
        return {};
    }
    Outcome<uint256> read_other(CallContext& ctx, Address other) const {
        const bytes input = abi_encode_call("get()");
        CallResult r = ctx.static_call(other, input);
        if (!r.ok()) return ctx.revert_data(r.output);
        std::tuple<uint256> v;
        if (!abi_decode(r.output, v)) return ctx.revert_data({});
        return std::get<0>(v);
    }
    Outcome<void> custom_fail(CallContext& ctx, uint256 x) const {
        if (x > uint256{10}) return ctx.revert_error(kTooBig, x, uint256{10});
        return {};
    }
    uint256 sum(CallContext&, const std::vector<uint256>& xs) const {
        uint256 s;
        for (const auto& x : xs) s += x;
        return s;
    }
    void spend(CallContext& ctx, uint256 units) const {
        (void)ctx.charge(units.fits64() && units.w[0] < (uint64_t{1} << 62) ? static_cast<int64_t>(units.w[0])
                                                                            : INT64_MAX);
    }
};

/// A contract with only receive and a payable fallback that echoes its calldata.
class Echo final : public NativeContract {
  public:
    Echo() : NativeContract("test:echo") {
        receive([](CallContext& ctx) -> Outcome<void> {
            Value<uint256>(ctx, 1).set(ctx.value());
            return {};
        });
        fallback(StateMutability::payable, [](CallContext&, bytes_view in) -> Outcome<bytes> { return bytes(in); });
    }
};

class NativeExecuteTest : public ::testing::Test {
  protected:
    NativeExecuteTest() : host(registry) {
        (void)registry.add(std::make_unique<Sample>());
        (void)registry.add(std::make_unique<Echo>());
        host.set_code(kSample, native_code("test:sample"));
        host.set_code(kOther, native_code("test:sample"));
        host.set_code(kEcho, native_code("test:echo"));
        host.account(kUser).balance = 1'000'000;
        host.tx.block_number = 77;
        host.tx.timestamp = 1'700'000'000;
    }

    template <class... A>
    ExecResult call(std::string_view sig, const A&... args) {
        const bytes in = abi_encode_call(sig, args...);
        return host.transact(kUser, kSample, in);
    }

    static std::string reason(const ExecResult& r) {
        auto s = decode_error_string(r.output);
        return s ? *s : "<not Error(string)>";
    }

    const Address kUser = addr(0x1000);
    const Address kSample = addr(0xa1);
    const Address kOther = addr(0xa2);
    const Address kEcho = addr(0xa3);
    NativeRegistry registry;
    TestHost host;
};

TEST_F(NativeExecuteTest, DispatchesBySelectorAndRoundTripsStorage) {
    ASSERT_EQ(call("set(uint256)", uint256{42}).status, StatusCode::success);
    EXPECT_EQ(host.storage_raw(kSample, 0), uint256{42});
    const ExecResult r = call("get()");
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(uint256{42}));
    const ExecResult t = call("submitReport(int256,int256,uint8)", Int256::from_int64(-3), Int256{}, uint8_t{2});
    ASSERT_EQ(t.status, StatusCode::success);
    EXPECT_EQ(t.output, abi_encode(Int256::from_int64(-3), uint8_t{2}));
}

TEST_F(NativeExecuteTest, UnknownSelectorAndShortCalldataRevertWithEmptyData) {
    for (const bytes& in : {bytes{}, bytes{0xa9}, bytes{0xde, 0xad, 0xbe, 0xef}, bytes{0x60, 0xfe, 0x47}}) {
        const ExecResult r = host.transact(kUser, kSample, in);
        EXPECT_EQ(r.status, StatusCode::revert);
        EXPECT_TRUE(r.output.empty());
        EXPECT_GT(r.gas_left, 0);
    }
}

TEST_F(NativeExecuteTest, FallbackAndReceive) {
    const ExecResult recv = host.transact(kUser, kEcho, {}, uint256{5});
    ASSERT_EQ(recv.status, StatusCode::success);
    EXPECT_EQ(host.storage_raw(kEcho, 1), uint256{5});
    EXPECT_EQ(host.get_balance(kEcho), uint256{5});
    const bytes junk{1, 2, 3, 4, 5};
    const ExecResult fb = host.transact(kUser, kEcho, junk);
    ASSERT_EQ(fb.status, StatusCode::success);
    EXPECT_EQ(fb.output, junk);
}

TEST_F(NativeExecuteTest, ValueToANonPayableMethodReverts) {
    const bytes in = abi_encode_call("set(uint256)", uint256{1});
    const ExecResult r = host.transact(kUser, kSample, in, uint256{1});
    EXPECT_EQ(r.status, StatusCode::revert);
    EXPECT_TRUE(r.output.empty());
    EXPECT_EQ(host.get_balance(kUser), uint256{1'000'000});  // the transfer was rolled back
    const bytes dep = abi_encode_call("deposit()");
    const ExecResult p = host.transact(kUser, kSample, dep, uint256{250});
    ASSERT_EQ(p.status, StatusCode::success);
    EXPECT_EQ(p.output, abi_encode(uint256{250}));
    EXPECT_EQ(host.get_balance(kSample), uint256{250});
}

TEST_F(NativeExecuteTest, RevertReasonsDecodeAsErrorString) {
    const ExecResult r = call("fail(string)", std::string("not allowed"));
    ASSERT_EQ(r.status, StatusCode::revert);
    EXPECT_EQ(r.output.substr(0, 4), (bytes{0x08, 0xc3, 0x79, 0xa0}));
    EXPECT_EQ(reason(r), "not allowed");
    EXPECT_EQ(r.gas_refund, 0);
}

TEST_F(NativeExecuteTest, WritesOfARevertedFrameAreRolledBack) {
    ASSERT_EQ(call("set(uint256)", uint256{7}).status, StatusCode::success);
    const ExecResult r = call("setThenFail(uint256)", uint256{8});
    EXPECT_EQ(r.status, StatusCode::revert);
    EXPECT_EQ(reason(r), "after write");
    EXPECT_EQ(host.storage_raw(kSample, 0), uint256{7});
}

TEST_F(NativeExecuteTest, PanicAndCustomErrorPayloads) {
    const ExecResult d = call("divide(uint256,uint256)", uint256{1}, uint256{0});
    ASSERT_EQ(d.status, StatusCode::revert);
    EXPECT_EQ(d.output, encode_panic(PanicCode::division_by_zero));
    EXPECT_EQ(call("divide(uint256,uint256)", uint256{9}, uint256{2}).output, abi_encode(uint256{4}));
    const ExecResult c = call("customFail(uint256)", uint256{11});
    ASSERT_EQ(c.status, StatusCode::revert);
    EXPECT_EQ(c.output, abi_encode_call("TooBig(uint256,uint256)", uint256{11}, uint256{10}));
    EXPECT_EQ(call("customFail(uint256)", uint256{3}).status, StatusCode::success);
}

TEST_F(NativeExecuteTest, StaticCallForbidsWrites) {
    const bytes in = abi_encode_call("set(uint256)", uint256{5});
    const ExecResult r = host.transact(kUser, kSample, in, {}, 100'000, /*is_static=*/true);
    EXPECT_EQ(r.status, StatusCode::static_mode_violation);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_EQ(host.storage_raw(kSample, 0), uint256{});
    // Logs are writes too.
    const bytes ping = abi_encode_call("ping(uint256,string)", uint256{1}, std::string("x"));
    EXPECT_EQ(host.transact(kUser, kSample, ping, {}, 100'000, true).status, StatusCode::static_mode_violation);
    EXPECT_TRUE(host.logs().empty());
    // Reads are fine.
    const bytes get = abi_encode_call("get()");
    EXPECT_EQ(host.transact(kUser, kSample, get, {}, 100'000, true).status, StatusCode::success);
    // A view method may not write even in an ordinary call.
    EXPECT_EQ(call("sneakyWrite()").status, StatusCode::static_mode_violation);
    // Staticness propagates into nested calls: forward() -> other.set() inside a static frame fails.
    const bytes fwd = abi_encode_call("forward(address,uint256)", kOther, uint256{3});
    EXPECT_NE(host.transact(kUser, kSample, fwd, {}, 200'000, true).status, StatusCode::success);
    EXPECT_EQ(host.storage_raw(kOther, 0), uint256{});
    // A view method's calls are STATICCALLs, as solc compiles them: the nested write fails.
    EXPECT_EQ(call("viewForward(address,uint256)", kOther, uint256{3}).status, StatusCode::revert);
    EXPECT_EQ(host.storage_raw(kOther, 0), uint256{});
    EXPECT_EQ(call("forward(address,uint256)", kOther, uint256{3}).status, StatusCode::success);
}

TEST_F(NativeExecuteTest, EventsHaveSolidityTopicsAndData) {
    ASSERT_EQ(call("ping(uint256,string)", uint256{9}, std::string("hello")).status, StatusCode::success);
    ASSERT_EQ(host.logs().size(), 1u);
    const auto& log = host.logs()[0];
    EXPECT_EQ(log.address, kSample);
    ASSERT_EQ(log.topics.size(), 3u);
    EXPECT_EQ(log.topics[0], keccak256(as_bytes("Ping(address,uint256,string)")));
    EXPECT_EQ(log.topics[1], Hash::from_view(abi_encode(kUser)));
    EXPECT_EQ(log.topics[2], Hash::from_view(abi_encode(uint256{9})));
    EXPECT_EQ(log.data, abi_encode(std::string("hello")));
}

TEST_F(NativeExecuteTest, EnvironmentIsTheMessageAndBlock) {
    const ExecResult r = call("whoami()");
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(kUser, kSample, uint256{77}, uint256{1'700'000'000}));
}

TEST_F(NativeExecuteTest, StorageGasIsEvmPriced) {
    constexpr int64_t kGas = 1'000'000;
    constexpr int64_t kFrame = gas::kCallBase + gas::kDecodeWord;  // dispatch + one argument word
    // Fresh slot: cold (2100) + SSTORE_SET (20000).
    ExecResult r = call("set(uint256)", uint256{1});
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(kGas - r.gas_left, kFrame + 2100 + 20000);
    EXPECT_EQ(r.gas_refund, 0);
    // Non-zero to non-zero in a new transaction: cold + 2900.
    r = call("set(uint256)", uint256{2});
    EXPECT_EQ(kGas - r.gas_left, kFrame + 2100 + 2900);
    // Same value: cold + warm read (100).
    r = call("set(uint256)", uint256{2});
    EXPECT_EQ(kGas - r.gas_left, kFrame + 2100 + 100);
    // Clearing: cold + 2900 and a 4800 refund (EIP-3529).
    r = call("set(uint256)", uint256{0});
    EXPECT_EQ(kGas - r.gas_left, kFrame + 2100 + 2900);
    EXPECT_EQ(r.gas_refund, 4800);
    // SLOAD: cold 2100, plus one word of return data.
    r = call("get()");
    EXPECT_EQ(kGas - r.gas_left, gas::kCallBase + 2100 + gas::kEncodeWord);
}

TEST_F(NativeExecuteTest, RefundsFollowNetMeteringWithinOneFrame) {
    // 0 -> 1 -> 0 inside one transaction (forward writes kOther twice through two calls is not one frame,
    // so use the host directly on one frame): added then added_deleted refunds 19900.
    host.begin_transaction(kUser, kSample);
    Message m;
    m.gas = 100'000;
    m.recipient = m.code_address = kSample;
    m.sender = kUser;
    const bytes one = abi_encode_call("set(uint256)", uint256{1});
    const bytes zero = abi_encode_call("set(uint256)", uint256{0});
    m.input = one;
    ExecResult a = host.call(m);
    m.input = zero;
    ExecResult b = host.call(m);
    ASSERT_EQ(a.status, StatusCode::success);
    ASSERT_EQ(b.status, StatusCode::success);
    EXPECT_EQ(100'000 - b.gas_left, gas::kCallBase + gas::kDecodeWord + 100);  // warm now
    EXPECT_EQ(b.gas_refund, 19900);
}

TEST_F(NativeExecuteTest, OutOfGasConsumesAllGas) {
    const bytes in = abi_encode_call("spend(uint256)", uint256{500'000});
    ExecResult r = host.transact(kUser, kSample, in, {}, 100'000);
    EXPECT_EQ(r.status, StatusCode::out_of_gas);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_TRUE(r.output.empty());
    // An SSTORE with no more than the 2300 stipend left fails (EIP-2200).
    const bytes set = abi_encode_call("set(uint256)", uint256{1});
    r = host.transact(kUser, kSample, set, {}, gas::kCallBase + gas::kDecodeWord + 2300);
    EXPECT_EQ(r.status, StatusCode::out_of_gas);
    // Less than the base cost.
    r = host.transact(kUser, kSample, set, {}, 10);
    EXPECT_EQ(r.status, StatusCode::out_of_gas);
    // Enough for the write but not the cold surcharge.
    r = host.transact(kUser, kSample, set, {}, gas::kCallBase + gas::kDecodeWord + 21000);
    EXPECT_EQ(r.status, StatusCode::out_of_gas);
    EXPECT_EQ(host.storage_raw(kSample, 0), uint256{});
}

TEST_F(NativeExecuteTest, NativeContractsCallEachOtherThroughTheHost) {
    ASSERT_EQ(call("forward(address,uint256)", kOther, uint256{99}).status, StatusCode::success);
    EXPECT_EQ(host.storage_raw(kOther, 0), uint256{99});
    EXPECT_EQ(host.storage_raw(kSample, 0), uint256{});
    const ExecResult read = call("readOther(address)", kOther);
    ASSERT_EQ(read.status, StatusCode::success);
    EXPECT_EQ(read.output, abi_encode(uint256{99}));
    // A revert deep down bubbles up with its reason.
    const ExecResult f = call("forwardFail(address)", kOther);
    ASSERT_EQ(f.status, StatusCode::revert);
    EXPECT_EQ(reason(f), "inner");
}

TEST_F(NativeExecuteTest, CallsBeyondDepth1024DoNotHappen) {
    host.begin_transaction(kUser, kSample);
    const bytes fwd = abi_encode_call("forward(address,uint256)", kOther, uint256{3});
    Message m;
    m.depth = gas::kMaxCallDepth;
    m.gas = 200'000;
    m.recipient = m.code_address = kSample;
    m.sender = kUser;
    m.input = fwd;
    const int before = host.calls();
    const ExecResult r = host.call(m);
    EXPECT_EQ(r.status, StatusCode::revert);  // forward() bubbles the failed call
    EXPECT_EQ(host.calls(), before + 1);      // only the outer frame ran
    EXPECT_EQ(host.storage_raw(kOther, 0), uint256{});
}

TEST_F(NativeExecuteTest, MalformedCalldataNeverCrashes) {
    std::mt19937_64 rng(1);
    std::vector<uint32_t> selectors;
    for (const Method& m : registry.find("test:sample")->methods()) selectors.push_back(m.selector);
    int reverted = 0;
    for (int i = 0; i < 4000; ++i) {
        const uint32_t sel = selectors[rng() % selectors.size()];
        bytes in{static_cast<uint8_t>(sel >> 24), static_cast<uint8_t>(sel >> 16), static_cast<uint8_t>(sel >> 8),
                 static_cast<uint8_t>(sel)};
        const size_t n = rng() % 200;
        for (size_t j = 0; j < n; ++j) in.push_back(static_cast<uint8_t>(rng() % 5 == 0 ? rng() : rng() % 3));
        const ExecResult r = host.transact(kUser, kSample, in, {}, 300'000);
        EXPECT_TRUE(r.status == StatusCode::success || r.status == StatusCode::revert ||
                    r.status == StatusCode::out_of_gas || r.status == StatusCode::static_mode_violation)
            << static_cast<int>(r.status);
        EXPECT_GE(r.gas_left, 0);
        reverted += r.status == StatusCode::revert ? 1 : 0;
    }
    EXPECT_GT(reverted, 100);
    // Specific malformed inputs revert with empty data, as solc's decoder does.
    const bytes short_args = abi_encode_call("divide(uint256,uint256)", uint256{1}).substr(0, 4 + 32);
    ExecResult r = host.transact(kUser, kSample, short_args);
    EXPECT_EQ(r.status, StatusCode::revert);
    EXPECT_TRUE(r.output.empty());
    bytes dirty = abi_encode_call("forward(address,uint256)", kOther, uint256{1});
    dirty[4] = 0x01;  // a high byte of the address word
    r = host.transact(kUser, kSample, dirty);
    EXPECT_EQ(r.status, StatusCode::revert);
    EXPECT_TRUE(r.output.empty());
    bytes bad_uint8 = abi_encode_call("submitReport(int256,int256,uint8)", Int256{}, Int256{}, uint256{256});
    EXPECT_EQ(host.transact(kUser, kSample, bad_uint8).status, StatusCode::revert);
}

TEST_F(NativeExecuteTest, DynamicArgumentsDecode) {
    const ExecResult r = call("sum(uint256[])", std::vector<uint256>{1, 2, 3, 4});
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(uint256{10}));
}

TEST_F(NativeExecuteTest, CreateMessagesAreRefused) {
    Message m;
    m.kind = CallKind::create;
    m.gas = 1000;
    EXPECT_EQ(execute_native(*registry.find("test:sample"), host, m).status, StatusCode::internal_error);
}

TEST_F(NativeExecuteTest, AbiJsonHasSolcShape) {
    const auto abi = nlohmann::json::parse(to_json(registry.find("test:sample")->abi()));
    ASSERT_TRUE(abi.is_array());
    // Sorted by (type, name): the error, then the event, then functions alphabetically.
    EXPECT_EQ(abi[0]["type"], "error");
    EXPECT_EQ(abi[1]["type"], "event");
    EXPECT_EQ(abi[2]["name"], "customFail");
    const auto ping = abi[1];
    EXPECT_EQ(ping, nlohmann::json::parse(R"({"anonymous":false,"inputs":[
        {"indexed":true,"internalType":"address","name":"from","type":"address"},
        {"indexed":true,"internalType":"uint256","name":"n","type":"uint256"},
        {"indexed":false,"internalType":"string","name":"note","type":"string"}],"name":"Ping","type":"event"})"));
    bool found_divide = false;
    for (const auto& e : abi) {
        if (e.value("name", "") != "divide") continue;
        found_divide = true;
        EXPECT_EQ(e, nlohmann::json::parse(R"({"inputs":[
            {"internalType":"uint256","name":"a","type":"uint256"},
            {"internalType":"uint256","name":"b","type":"uint256"}],"name":"divide",
            "outputs":[{"internalType":"uint256","name":"q","type":"uint256"}],
            "stateMutability":"pure","type":"function"})"));
    }
    EXPECT_TRUE(found_divide);
    const auto echo = nlohmann::json::parse(to_json(registry.find("test:echo")->abi()));
    EXPECT_EQ(
        echo,
        nlohmann::json::parse(
            R"([{"stateMutability":"payable","type":"fallback"},{"stateMutability":"payable","type":"receive"}])"));
}

class Broken final : public NativeContract {
  public:
    explicit Broken(int which) : NativeContract("test:broken") {
        if (which == 0) method("function f(uint256)", [](CallContext&, Address) {});
        if (which == 1) method("function f() returns (bool)", [](CallContext&) { return uint256{}; });
        if (which == 2) method("function f(uint7)", [](CallContext&, uint256) {});
        if (which == 3) {
            method("function f()", [](CallContext&) {});
            method("f()", [](CallContext&) {});
        }
        if (which == 4) event(Event<uint256>("event E(address a)"));
    }
};

TEST(NativeRegistryTest, RefusesInvalidDefinitions) {
    NativeRegistry r;
    for (int i = 0; i < 5; ++i) {
        auto c = std::make_unique<Broken>(i);
        EXPECT_FALSE(c->definition_error().empty()) << i;
        EXPECT_EQ(r.add(std::move(c)).error(), RegistryError::invalid_definition);
    }
    EXPECT_EQ(r.add(nullptr).error(), RegistryError::null_contract);
    ASSERT_TRUE(r.add(std::make_unique<Sample>()));
    EXPECT_EQ(r.add(std::make_unique<Sample>()).error(), RegistryError::duplicate_kind);
    EXPECT_EQ(r.kinds(), std::vector<std::string>{"test:sample"});
}

TEST(NativeRegistryTest, FindsContractsByTheirCodeMarker) {
    NativeRegistry r;
    ASSERT_TRUE(r.add(std::make_unique<Sample>()));
    const bytes code = native_code("test:sample");
    EXPECT_EQ(to_hex(code), "ef00" + to_hex(as_bytes("test:sample")));
    ASSERT_NE(r.find_by_code(code), nullptr);
    EXPECT_EQ(r.find_by_code(code)->kind(), "test:sample");
    EXPECT_EQ(r.find_by_code(native_code("test:other")), nullptr);
    EXPECT_EQ(r.find_by_code(*from_hex("6080604052")), nullptr);
    EXPECT_EQ(r.find_by_code({}), nullptr);
    EXPECT_EQ(r.find_by_code(*from_hex("ef00")), nullptr);
    EXPECT_EQ(r.find_by_code(*from_hex("ef0001010004")), nullptr);  // an EOF header, not a kind name
    EXPECT_FALSE(valid_kind("has space"));
    EXPECT_FALSE(valid_kind(""));
    EXPECT_FALSE(valid_kind(std::string(65, 'a')));
    EXPECT_EQ(&default_registry(), &default_registry());
}

}  // namespace
}  // namespace swarm::vm::native
