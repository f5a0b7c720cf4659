#include "contracts/token/token.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "tests/vm/native/test_host.hpp"
#include "vm/abi/json/abi_json.hpp"
#include "vm/abi/revert.hpp"
#include "vm/native/abi_types.hpp"

namespace swarm::contracts::token {
namespace {

using vm::ExecResult;
using vm::StatusCode;
using vm::native::abi_encode;
using vm::native::abi_encode_call;
using vm::native::CallContext;
using vm::native::Outcome;
using vm::native::testing::addr;
using vm::native::testing::TestHost;

constexpr uint64_t kE18 = 1'000'000'000'000'000'000ull;

std::string reason_of(const ExecResult& r) {
    auto s = vm::decode_error_string(r.output);
    return s ? *s : "<not Error(string)>";
}

Hash topic(const Address& a) {
    return Hash::from_view(abi_encode(a));
}

/// Stands in for the task-tree contract: a native contract that is the token's minter.
class Rewarder final : public vm::native::NativeContract {
  public:
    explicit Rewarder(Address token) : NativeContract("test:rewarder"), token_(token) {
        method("function reward(address to, uint256 amount)", &Rewarder::reward);
        method("function penalise(address from, uint256 amount)", &Rewarder::penalise);
        method("function balanceOf(address who) view returns (uint256)", &Rewarder::balance);
    }

  private:
    Outcome<void> reward(CallContext& ctx, Address to, uint256 amount) const {
        if (auto r = mint(ctx, token_, to, amount); !r) return ctx.revert_data(r.error().output);
        return {};
    }
    Outcome<void> penalise(CallContext& ctx, Address from, uint256 amount) const {
        if (auto r = burn(ctx, token_, from, amount); !r) return ctx.revert_data(r.error().output);
        return {};
    }
    Outcome<uint256> balance(CallContext& ctx, Address who) const {
        auto r = balance_of(ctx, token_, who);
        if (!r) return ctx.revert_data(r.error().output);
        return *r;
    }
    Address token_;
};

class TokenTest : public ::testing::Test {
  protected:
    TokenTest() : host(registry) {
        EXPECT_TRUE(register_token(registry));
        EXPECT_TRUE(registry.add(std::make_unique<Rewarder>(kToken)));
        TokenGenesis g;
        g.minter = kMinter;
        g.holders = {{kAlice, uint256{1000} * kE18}, {kBob, uint256{50}}};
        install(kToken, g);
        host.set_code(kMinter, vm::native::native_code("test:rewarder"));
    }

    void install(const Address& at, const TokenGenesis& g) {
        host.set_code(at, code());
        auto slots = genesis_storage(g);
        ASSERT_TRUE(slots);
        for (const auto& [k, v] : *slots) host.set_storage_raw(at, k, v);
    }

    template <class... A>
    ExecResult send(const Address& from, std::string_view sig, const A&... args) {
        const bytes in = abi_encode_call(sig, args...);
        return host.transact(from, kToken, in);
    }
    static uint256 word_result(const ExecResult& r) {
        EXPECT_EQ(r.status, StatusCode::success);
        return r.output.size() >= 32 ? load_be32(r.output.data()) : uint256{};
    }
    uint256 balance(const Address& who) {
        const ExecResult r = send(kCarol, "balanceOf(address)", who);
        return word_result(r);
    }

    const Address kToken = addr(0x70c0);
    const Address kMinter = addr(0x7a5c);
    const Address kAlice = addr(0xa11ce);
    const Address kBob = addr(0xb0b);
    const Address kCarol = addr(0xca201);
    vm::native::NativeRegistry registry;
    TestHost host;
};

TEST(TokenGenesisTest, StorageFollowsTheReferenceLayout) {
    TokenGenesis g;
    g.name = "Swarm Token";
    g.symbol = "SWARM";
    g.decimals = 18;
    g.minter = addr(0xbeef);
    g.holders = {{addr(1), uint256{5}}, {addr(2), uint256{7}}, {addr(1), uint256{1}}};
    const auto slots = genesis_storage(g);
    ASSERT_TRUE(slots);
    EXPECT_EQ(slots->at(2), uint256{13});
    // "Swarm Token" is 11 bytes: inline, 22 in the lowest byte.
    EXPECT_EQ(to_hex(to_be_bytes(slots->at(3))), to_hex(as_bytes("Swarm Token")) + std::string(40, '0') + "16");
    EXPECT_EQ(to_hex(to_be_bytes(slots->at(4))), to_hex(as_bytes("SWARM")) + std::string(52, '0') + "0a");
    EXPECT_EQ(slots->at(5), (uint256{0xbeef} << 8) | uint256{18});
    // balances[addr(1)] at keccak256(pad32(1) ‖ pad32(0)) (computed independently).
    const uint256 b1 = load_be(*from_hex("ada5013122d395ba3c54772283fb069b10426056ef8ca54750cb9bb552a59e7d"));
    EXPECT_EQ(slots->at(b1), uint256{6});
    EXPECT_EQ(slots->size(), 6u);
}

TEST(TokenLayoutTest, IsSolcsLayoutOfTheReferenceToken) {
    std::ifstream f(std::string(SWARM_SOURCE_DIR) + "/tests/contracts/token/solidity/build/ReferenceToken.json");
    ASSERT_TRUE(f) << "run tests/contracts/token/solidity/compile.js";
    const auto layout = nlohmann::json::parse(f)["storageLayout"];
    vm::native::MapStorage backend;
    const TokenStorage t(backend);
    const std::map<std::string, std::pair<uint256, unsigned>> native{
        {"_balances", {t.balances.slot(), 0}},
        {"_allowances", {t.allowances.slot(), 0}},
        {"_totalSupply", {t.total_supply.slot(), t.total_supply.offset()}},
        {"_name", {t.name.slot(), 0}},
        {"_symbol", {t.symbol.slot(), 0}},
        {"_decimals", {t.decimals.slot(), t.decimals.offset()}},
        {"_minter", {t.minter.slot(), t.minter.offset()}}};
    ASSERT_EQ(layout.size(), native.size());
    for (const auto& var : layout) {
        const auto& [slot, offset] = native.at(var["label"].get<std::string>());
        EXPECT_EQ(slot, *parse_uint256(var["slot"].get<std::string>())) << var["label"];
        EXPECT_EQ(offset, var["offset"].get<unsigned>()) << var["label"];
    }
}

TEST(TokenGenesisTest, RefusesOverflowAndTheZeroAddress) {
    TokenGenesis g;
    g.holders = {{addr(1), uint256::max()}, {addr(2), uint256{1}}};
    EXPECT_EQ(genesis_storage(g).error(), TokenError::supply_overflow);
    g.holders = {{Address{}, uint256{1}}};
    EXPECT_EQ(genesis_storage(g).error(), TokenError::zero_holder);
}

TEST_F(TokenTest, MetadataGetters) {
    EXPECT_EQ(send(kCarol, "name()").output, abi_encode(std::string("Swarm Token")));
    EXPECT_EQ(send(kCarol, "symbol()").output, abi_encode(std::string("SWARM")));
    EXPECT_EQ(send(kCarol, "decimals()").output, abi_encode(uint8_t{18}));
    EXPECT_EQ(word_result(send(kCarol, "totalSupply()")), uint256{1000} * kE18 + 50);
    EXPECT_EQ(send(kCarol, "minter()").output, abi_encode(kMinter));
    EXPECT_EQ(balance(kAlice), uint256{1000} * kE18);
    EXPECT_EQ(balance(kCarol), uint256{});
}

TEST_F(TokenTest, TransferMovesBalanceAndLogsTransfer) {
    const ExecResult r = send(kAlice, "transfer(address,uint256)", kCarol, uint256{30});
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(true));
    EXPECT_EQ(balance(kAlice), uint256{1000} * kE18 - 30);
    EXPECT_EQ(balance(kCarol), uint256{30});
    ASSERT_EQ(host.logs().size(), 1u);
    const auto& log = host.logs()[0];
    EXPECT_EQ(log.address, kToken);
    EXPECT_EQ(log.topics, (std::vector<Hash>{keccak256(as_bytes("Transfer(address,address,uint256)")), topic(kAlice),
                                             topic(kCarol)}));
    EXPECT_EQ(log.data, abi_encode(uint256{30}));
}

TEST_F(TokenTest, TransferToSelfKeepsTheBalance) {
    ASSERT_EQ(send(kBob, "transfer(address,uint256)", kBob, uint256{20}).status, StatusCode::success);
    EXPECT_EQ(balance(kBob), uint256{50});
}

TEST_F(TokenTest, FailingTransfersRevertLikeOpenZeppelin) {
    ExecResult r = send(kBob, "transfer(address,uint256)", kCarol, uint256{51});
    EXPECT_EQ(r.status, StatusCode::revert);
    EXPECT_EQ(reason_of(r), "ERC20: transfer amount exceeds balance");
    r = send(kBob, "transfer(address,uint256)", Address{}, uint256{1});
    EXPECT_EQ(reason_of(r), "ERC20: transfer to the zero address");
    EXPECT_TRUE(host.logs().empty());
    EXPECT_EQ(balance(kBob), uint256{50});
    // Ether sent to a non-payable function: solc's bare revert.
    host.account(kBob).balance = 10;
    const bytes in = abi_encode_call("transfer(address,uint256)", kCarol, uint256{1});
    r = host.transact(kBob, kToken, in, uint256{1});
    EXPECT_EQ(r.status, StatusCode::revert);
    EXPECT_TRUE(r.output.empty());
}

TEST_F(TokenTest, ApproveAndTransferFrom) {
    ExecResult r = send(kAlice, "approve(address,uint256)", kCarol, uint256{100});
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(true));
    ASSERT_EQ(host.logs().size(), 1u);
    EXPECT_EQ(host.logs()[0].topics[0], keccak256(as_bytes("Approval(address,address,uint256)")));
    EXPECT_EQ(word_result(send(kBob, "allowance(address,address)", kAlice, kCarol)), uint256{100});

    host.clear_logs();
    r = send(kCarol, "transferFrom(address,address,uint256)", kAlice, kBob, uint256{60});
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(true));
    // OpenZeppelin 4.9: the allowance decrease emits Approval, then the Transfer.
    ASSERT_EQ(host.logs().size(), 2u);
    EXPECT_EQ(host.logs()[0].topics[0], keccak256(as_bytes("Approval(address,address,uint256)")));
    EXPECT_EQ(host.logs()[0].data, abi_encode(uint256{40}));
    EXPECT_EQ(host.logs()[1].topics[0], keccak256(as_bytes("Transfer(address,address,uint256)")));
    EXPECT_EQ(word_result(send(kBob, "allowance(address,address)", kAlice, kCarol)), uint256{40});
    EXPECT_EQ(balance(kBob), uint256{110});

    r = send(kCarol, "transferFrom(address,address,uint256)", kAlice, kBob, uint256{41});
    EXPECT_EQ(reason_of(r), "ERC20: insufficient allowance");
    r = send(kAlice, "approve(address,uint256)", Address{}, uint256{1});
    EXPECT_EQ(reason_of(r), "ERC20: approve to the zero address");
}

TEST_F(TokenTest, InfiniteAllowanceIsNotSpent) {
    ASSERT_EQ(send(kAlice, "approve(address,uint256)", kCarol, uint256::max()).status, StatusCode::success);
    host.clear_logs();
    ASSERT_EQ(send(kCarol, "transferFrom(address,address,uint256)", kAlice, kCarol, uint256{5}).status,
              StatusCode::success);
    EXPECT_EQ(word_result(send(kBob, "allowance(address,address)", kAlice, kCarol)), uint256::max());
    EXPECT_EQ(host.logs().size(), 1u);  // Transfer only
}

TEST_F(TokenTest, OnlyTheMinterMintsAndBurns) {
    ExecResult r = send(kAlice, "mint(address,uint256)", kAlice, uint256{1});
    EXPECT_EQ(reason_of(r), "Token: caller is not the minter");
    r = send(kAlice, "burn(address,uint256)", kBob, uint256{1});
    EXPECT_EQ(reason_of(r), "Token: caller is not the minter");

    r = send(kMinter, "mint(address,uint256)", kCarol, uint256{500});
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_TRUE(r.output.empty());
    EXPECT_EQ(balance(kCarol), uint256{500});
    EXPECT_EQ(word_result(send(kCarol, "totalSupply()")), uint256{1000} * kE18 + 550);
    ASSERT_EQ(host.logs().size(), 1u);
    EXPECT_EQ(host.logs()[0].topics[1], topic(Address{}));

    r = send(kMinter, "burn(address,uint256)", kBob, uint256{51});
    EXPECT_EQ(reason_of(r), "ERC20: burn amount exceeds balance");
    r = send(kMinter, "burn(address,uint256)", kBob, uint256{50});
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(balance(kBob), uint256{});
    EXPECT_EQ(word_result(send(kCarol, "totalSupply()")), uint256{1000} * kE18 + 500);

    r = send(kMinter, "mint(address,uint256)", Address{}, uint256{1});
    EXPECT_EQ(reason_of(r), "ERC20: mint to the zero address");
    r = send(kMinter, "mint(address,uint256)", kCarol, uint256::max());
    EXPECT_EQ(r.output, vm::encode_panic(vm::PanicCode::arithmetic));
}

TEST_F(TokenTest, ANativeMinterRewardsThroughOrdinaryCalls) {
    const bytes in = abi_encode_call("reward(address,uint256)", kCarol, uint256{77});
    ExecResult r = host.transact(kAlice, kMinter, in);
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(balance(kCarol), uint256{77});
    const bytes q = abi_encode_call("balanceOf(address)", kCarol);
    r = host.transact(kAlice, kMinter, q);
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(uint256{77}));
    const bytes pen = abi_encode_call("penalise(address,uint256)", kCarol, uint256{78});
    r = host.transact(kAlice, kMinter, pen);
    EXPECT_EQ(reason_of(r), "ERC20: burn amount exceeds balance");
}

TEST_F(TokenTest, ViewsWorkInStaticCallsAndTransfersDoNot) {
    const bytes q = abi_encode_call("balanceOf(address)", kBob);
    ExecResult r = host.transact(kCarol, kToken, q, {}, 100'000, true);
    ASSERT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, abi_encode(uint256{50}));
    const bytes t = abi_encode_call("transfer(address,uint256)", kCarol, uint256{1});
    r = host.transact(kBob, kToken, t, {}, 100'000, true);
    EXPECT_EQ(r.status, StatusCode::static_mode_violation);
    EXPECT_EQ(balance(kBob), uint256{50});
}

TEST_F(TokenTest, MalformedCalldataRevertsAndNeverCrashes) {
    std::mt19937_64 rng(3);
    const auto& methods = registry.find(kKind)->methods();
    for (int i = 0; i < 3000; ++i) {
        const uint32_t sel = methods[rng() % methods.size()].selector;
        bytes in{static_cast<uint8_t>(sel >> 24), static_cast<uint8_t>(sel >> 16), static_cast<uint8_t>(sel >> 8),
                 static_cast<uint8_t>(sel)};
        const size_t n = rng() % 100;
        for (size_t j = 0; j < n; ++j) in.push_back(static_cast<uint8_t>(rng() % 4 == 0 ? rng() : 0));
        const ExecResult r = host.transact(kAlice, kToken, in, {}, 200'000);
        EXPECT_TRUE(r.status == StatusCode::success || r.status == StatusCode::revert) << static_cast<int>(r.status);
    }
    const bytes short_in = abi_encode_call("transfer(address,uint256)", kBob, uint256{1}).substr(0, 40);
    const ExecResult r = host.transact(kAlice, kToken, short_in);
    EXPECT_EQ(r.status, StatusCode::revert);
    EXPECT_TRUE(r.output.empty());
}

TEST_F(TokenTest, GasOfATransferIsEvmLike) {
    // Cold: sender balance (SLOAD 2100, SSTORE 2900), recipient balance (SLOAD 2100, SSTORE 20000 fresh),
    // Transfer log (375 + 3*375 + 8*32), two mapping hashes, dispatch and decoding.
    const ExecResult r = send(kAlice, "transfer(address,uint256)", kCarol, uint256{1});
    ASSERT_EQ(r.status, StatusCode::success);
    const int64_t used = 1'000'000 - r.gas_left;
    constexpr int64_t kExpected = 200 + 2 * 3 + 2 * 42 + (2100 + 2900) + (2100 + 20000) + (375 + 3 * 375 + 256) + 3;
    EXPECT_EQ(used, kExpected);
    std::cout << "[ gas      ] native transfer to a fresh holder: " << used << '\n';
}

TEST_F(TokenTest, AbiJsonIsSolcsAbiOfTheReferenceToken) {
    std::ifstream f(std::string(SWARM_SOURCE_DIR) + "/tests/contracts/token/solidity/build/ReferenceToken.json");
    ASSERT_TRUE(f) << "run tests/contracts/token/solidity/compile.js";
    const auto artifact = nlohmann::json::parse(f);
    nlohmann::json expected = nlohmann::json::array();
    for (const auto& e : artifact["abi"])
        if (e["type"] != "constructor") expected.push_back(e);
    const auto native = nlohmann::json::parse(vm::to_json(registry.find(kKind)->abi()));
    EXPECT_EQ(native, expected) << native.dump(1);
    EXPECT_EQ(native.dump(), expected.dump());  // same entry order and key order
}

}  // namespace
}  // namespace swarm::contracts::token
