// Solidity compatibility through the full transaction path: contracts compiled by the pinned npm solc
// (tests/solidity/package.json, compiled by compile.js at build time) are deployed and called with signed
// transactions. Every transaction is signed, RLP-encoded, decoded, its sender recovered from the signature
// and only then applied with chain::transition(); the tests check receipts, return values, revert data,
// logs and balances.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "chain/execution/transition.hpp"
#include "chain/state/state.hpp"
#include "chain/types/log.hpp"
#include "chain/types/transaction.hpp"
#include "vm/abi/codec.hpp"
#include "vm/abi/event.hpp"
#include "vm/abi/json/abi_json.hpp"
#include "vm/abi/revert.hpp"
#include "vm/abi/signature.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/crypto/keccak.hpp"
#include "vm/crypto/secp256k1.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::vm {

/// Readable GoogleTest output for AbiValue in failed expectations.
void PrintTo(const AbiValue& v, std::ostream* os) {
    if (const auto* w = v.word()) {
        *os << "uint 0x" << swarm::to_hex(swarm::to_be_bytes(*w));
    } else if (const auto* b = v.boolean()) {
        *os << (*b ? "true" : "false");
    } else if (const auto* a = v.address()) {
        *os << "address " << a->hex();
    } else if (const auto* by = v.bytes()) {
        *os << "bytes " << swarm::to_hex_0x(*by);
    } else if (const auto* s = v.string()) {
        *os << "string \"" << *s << "\"";
    } else if (const auto* l = v.list()) {
        *os << "[";
        for (size_t i = 0; i < l->size(); ++i) {
            if (i != 0) *os << ", ";
            PrintTo((*l)[i], os);
        }
        *os << "]";
    }
}

}  // namespace swarm::vm

namespace {

using swarm::Address;
using swarm::bytes;
using swarm::bytes_view;
using swarm::Hash;
using swarm::PrivateKey;
using swarm::uint256;
using swarm::chain::BlockEnv;
using swarm::chain::Log;
using swarm::chain::State;
using swarm::chain::Transaction;
using swarm::chain::TransitionResult;
using swarm::chain::TxType;
using swarm::vm::AbiValue;
using swarm::vm::ContractAbi;

constexpr uint64_t kChainId = 1337;
constexpr uint64_t kGasLimit = 3'000'000;
const uint256 kBaseFee{7};
const uint256 kMaxFee{100};
const uint256 kPriorityFee{2};
/// EIP-1559: the price paid per gas is min(max fee, base fee + priority fee).
const uint256 kEffectivePrice = kBaseFee + kPriorityFee;

uint256 ether(uint64_t n) {
    return uint256{n} * swarm::exp(uint256{10}, uint256{18});
}

/// A compiled contract: its interface and its creation code.
struct Artifact {
    ContractAbi abi;
    bytes bytecode;
    bytes deployed_bytecode;
};

/// Reads <artifacts dir>/<name>.json as written by compile.js. Fails the test (fatally, via the returned
/// nullopt and ADD_FAILURE) when the file is missing or malformed.
std::optional<Artifact> load_artifact(const std::string& name) {
    const std::string path = std::string(SWARM_SOLIDITY_ARTIFACTS_DIR) + "/" + name + ".json";
    std::ifstream in(path);
    if (!in) {
        ADD_FAILURE() << "cannot open " << path << " (the build compiles it with tests/solidity/compile.js)";
        return std::nullopt;
    }
    std::stringstream text;
    text << in.rdbuf();
    const auto json = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
    if (json.is_discarded() || !json.contains("abi") || !json.contains("bytecode")) {
        ADD_FAILURE() << path << " is not a compile.js artifact";
        return std::nullopt;
    }
    auto abi = swarm::vm::parse_abi_json(json["abi"].dump());
    auto code = swarm::from_hex(json["bytecode"].get<std::string>());
    auto runtime = swarm::from_hex(json["deployedBytecode"].get<std::string>());
    if (!abi || !code || !runtime || code->empty()) {
        ADD_FAILURE() << path << ": bad abi or bytecode" << (abi ? "" : ": " + abi.error().message);
        return std::nullopt;
    }
    return Artifact{std::move(*abi), std::move(*code), std::move(*runtime)};
}

/// Call data for `function(args...)` of `artifact`.
bytes call_data(const Artifact& artifact, std::string_view function, const std::vector<AbiValue>& args) {
    const auto* f = artifact.abi.find_function(function);
    if (f == nullptr) {
        ADD_FAILURE() << "no function " << function;
        return {};
    }
    auto data = swarm::vm::encode_call(*f, args);
    if (!data) {
        ADD_FAILURE() << "cannot encode " << function << ": " << swarm::vm::to_string(data.error());
        return {};
    }
    return *data;
}

/// The decoded return values of `function`, empty (with a test failure) when they do not decode.
std::vector<AbiValue> decode_returns(const Artifact& artifact, std::string_view function, bytes_view output) {
    const auto* f = artifact.abi.find_function(function);
    if (f == nullptr) {
        ADD_FAILURE() << "no function " << function;
        return {};
    }
    auto values = swarm::vm::decode_return(*f, output, {.canonical = true});
    if (!values) {
        ADD_FAILURE() << "cannot decode the return data of " << function << ": " << swarm::vm::to_string(values.error())
                      << " (" << swarm::to_hex_0x(output) << ")";
        return {};
    }
    return *values;
}

/// Creation data: the creation code followed by the abi-encoded constructor arguments.
bytes deploy_data(const Artifact& artifact, const std::vector<AbiValue>& args) {
    bytes data = artifact.bytecode;
    if (!artifact.abi.constructor) return data;
    auto encoded = swarm::vm::abi_encode(artifact.abi.constructor->inputs, args);
    if (!encoded) {
        ADD_FAILURE() << "cannot encode constructor arguments: " << swarm::vm::to_string(encoded.error());
        return data;
    }
    return data + *encoded;
}

/// The arguments of event `name` decoded from `log`, empty (with a failure) when the log is not that event.
std::vector<AbiValue> decode_log(const Artifact& artifact, std::string_view name, const Log& log) {
    for (const auto& e : artifact.abi.events) {
        if (e.name != name) continue;
        auto values = swarm::vm::decode_event(e, log.topics, log.data, {.canonical = true});
        if (!values) {
            ADD_FAILURE() << "log is not " << name << ": " << swarm::vm::to_string(values.error());
            return {};
        }
        return *values;
    }
    ADD_FAILURE() << "no event " << name;
    return {};
}

Hash word(const Address& a) {
    return Hash::from_view(a.view());
}
Hash word(const uint256& v) {
    Hash h;
    swarm::store_be(h.bytes.data(), v);
    return h;
}

/// Yellow Paper (CREATE): keccak256(rlp([sender, nonce]))[12:].
Address create_address(const Address& sender, uint64_t nonce) {
    const bytes payload = swarm::rlp::encode_string(sender.view()) + swarm::rlp::encode_uint(nonce);
    return Address::from_view(swarm::keccak256(swarm::rlp::encode_list_payload(payload)).view());
}

/// EIP-1014 (CREATE2): keccak256(0xff ++ sender ++ salt ++ keccak256(initcode))[12:].
Address create2_address(const Address& sender, const Hash& salt, bytes_view initcode) {
    bytes preimage{0xff};
    preimage += sender.view();
    preimage += salt.view();
    preimage += swarm::keccak256(initcode).view();
    return Address::from_view(swarm::keccak256(preimage).view());
}

/// A one-block chain in memory: funded accounts, and `send` for the signed transaction path.
class SolidityTest : public ::testing::Test {
  protected:
    void SetUp() override {
#ifdef SWARM_SOLIDITY_UNAVAILABLE
        FAIL() << "Solidity artifacts unavailable: " << SWARM_SOLIDITY_UNAVAILABLE;
#endif
        auto token = load_artifact("SwarmToken");
        auto factory = load_artifact("Factory");
        auto child = load_artifact("Child");
        ASSERT_TRUE(token && factory && child);
        token_ = std::move(*token);
        factory_ = std::move(*factory);
        child_ = std::move(*child);

        env_.number = 1;
        env_.timestamp = 1'700'000'000;
        env_.gas_limit = 30'000'000;
        env_.coinbase = Address::from_hex("0xc0ffee000000000000000000000000000000c0de").value();
        env_.base_fee = kBaseFee;
        env_.chain_id = uint256{kChainId};
        for (const auto* key : {&alice_, &bob_, &carol_}) {
            state_.put_account(key->address(), 0, ether(100), {}, {});
        }
    }

    uint256 eth_balance(const Address& a) const {
        const auto* account = state_.find(a);
        return account != nullptr ? account->balance : uint256{};
    }
    uint64_t nonce(const Address& a) const {
        const auto* account = state_.find(a);
        return account != nullptr ? account->nonce : 0;
    }

    /// Builds, signs, encodes, decodes and recovers a transaction from `key`, then applies it. Checks what
    /// holds for every included transaction (round trip, sender, gas within the limit, the fee paid) and
    /// returns the transition result; nullopt (with a failure) when the transaction is not included.
    std::optional<TransitionResult> send(const PrivateKey& key, std::optional<Address> to, bytes data,
                                         uint256 value = {}, TxType type = TxType::kDynamicFee) {
        Transaction tx;
        tx.type = type;
        tx.chain_id = kChainId;
        tx.nonce = nonce(key.address());
        if (type == TxType::kLegacy) {
            tx.max_fee_per_gas = kEffectivePrice;
            tx.max_priority_fee_per_gas = kEffectivePrice;
        } else {
            tx.max_fee_per_gas = kMaxFee;
            tx.max_priority_fee_per_gas = kPriorityFee;
        }
        tx.gas_limit = kGasLimit;
        tx.to = to;
        tx.value = value;
        tx.data = std::move(data);
        if (auto signed_ok = swarm::chain::sign_transaction(tx, key); !signed_ok) {
            ADD_FAILURE() << "signing failed: " << swarm::to_string(signed_ok.error());
            return std::nullopt;
        }

        // The wire form is what a node receives: decode it and trust only what the signature proves.
        const bytes wire = swarm::chain::encode_transaction(tx);
        auto decoded = swarm::chain::decode_transaction(wire);
        if (!decoded) {
            ADD_FAILURE() << "decode failed: " << swarm::chain::to_string(decoded.error());
            return std::nullopt;
        }
        EXPECT_EQ(*decoded, tx);
        if (auto checked = swarm::chain::check_transaction(*decoded, kChainId); !checked) {
            ADD_FAILURE() << "check failed: " << swarm::chain::to_string(checked.error());
            return std::nullopt;
        }
        auto sender = swarm::chain::recover_sender(*decoded);
        if (!sender) {
            ADD_FAILURE() << "recovery failed: " << swarm::chain::to_string(sender.error());
            return std::nullopt;
        }
        EXPECT_EQ(*sender, key.address());

        const uint256 balance_before = eth_balance(*sender);
        const uint256 coinbase_before = eth_balance(env_.coinbase);
        auto result = swarm::chain::transition(state_, env_, *decoded, *sender);
        if (!result) {
            ADD_FAILURE() << "transaction not included: " << swarm::chain::to_string(result.error());
            return std::nullopt;
        }
        EXPECT_GT(result->gas_used, 0u);
        EXPECT_LT(result->gas_used, kGasLimit);
        EXPECT_EQ(result->receipt.cumulative_gas_used, result->gas_used);
        EXPECT_EQ(result->receipt.type, type);
        EXPECT_EQ(result->receipt.success, result->status == swarm::vm::StatusCode::success);
        EXPECT_EQ(result->receipt.bloom, swarm::chain::logs_bloom(result->receipt.logs));
        EXPECT_EQ(nonce(*sender), tx.nonce + 1);
        // The sender pays gas_used at the effective price (value only when the call succeeded); the coinbase
        // receives the priority part (EIP-1559).
        const uint256 fee = uint256{result->gas_used} * kEffectivePrice;
        const uint256 paid = result->receipt.success ? fee + value : fee;
        EXPECT_EQ(balance_before - eth_balance(*sender), paid);
        EXPECT_EQ(eth_balance(env_.coinbase) - coinbase_before, uint256{result->gas_used} * kPriorityFee);
        return std::move(*result);
    }

    /// Deploys `artifact` from `key`, checking the receipt and the CREATE address.
    Address deploy(const PrivateKey& key, const Artifact& artifact, const std::vector<AbiValue>& args) {
        const Address expected = create_address(key.address(), nonce(key.address()));
        auto r = send(key, std::nullopt, deploy_data(artifact, args));
        if (!r) return {};
        EXPECT_TRUE(r->receipt.success) << swarm::vm::to_string(r->status);
        EXPECT_TRUE(r->contract_address.has_value());
        if (r->contract_address) {
            EXPECT_EQ(*r->contract_address, expected);
        }
        const auto* account = state_.find(expected);
        EXPECT_NE(account, nullptr);
        if (account != nullptr) {
            EXPECT_FALSE(account->code->empty());
            EXPECT_EQ(account->nonce, 1u);  // EIP-161: a new contract starts at nonce 1
        }
        return expected;
    }

    /// Sends a call to `function` and returns the result (nullopt when not included).
    std::optional<TransitionResult> call(const PrivateKey& key, const Address& to, const Artifact& artifact,
                                         std::string_view function, const std::vector<AbiValue>& args,
                                         uint256 value = {}) {
        return send(key, to, call_data(artifact, function, args), value);
    }

    /// Calls a function that must succeed and returns its decoded return values.
    std::vector<AbiValue> call_ok(const PrivateKey& key, const Address& to, const Artifact& artifact,
                                  std::string_view function, const std::vector<AbiValue>& args) {
        auto r = call(key, to, artifact, function, args);
        if (!r) return {};
        EXPECT_TRUE(r->receipt.success) << function << ": " << swarm::vm::to_string(r->status) << " "
                                        << swarm::to_hex_0x(r->output);
        if (!r->receipt.success) return {};
        return decode_returns(artifact, function, r->output);
    }

    uint256 call_uint(const PrivateKey& key, const Address& to, const Artifact& artifact, std::string_view function,
                      const std::vector<AbiValue>& args = {}) {
        auto v = call_ok(key, to, artifact, function, args);
        if (v.size() != 1 || v[0].word() == nullptr) {
            ADD_FAILURE() << function << " did not return one integer";
            return {};
        }
        return *v[0].word();
    }

    Address call_address(const PrivateKey& key, const Address& to, const Artifact& artifact, std::string_view function,
                         const std::vector<AbiValue>& args = {}) {
        auto v = call_ok(key, to, artifact, function, args);
        if (v.size() != 1 || v[0].address() == nullptr) {
            ADD_FAILURE() << function << " did not return one address";
            return {};
        }
        return *v[0].address();
    }

    uint256 token_balance(const Address& token, const Address& holder) {
        return call_uint(carol_, token, token_, "balanceOf", {AbiValue::of_address(holder)});
    }

    /// Expects a Transfer/Approval-shaped log: topics [event topic, a, b] and data = one uint256.
    void expect_pair_log(const Log& log, const Address& emitter, std::string_view signature, const Address& a,
                         const Address& b, const uint256& amount) {
        EXPECT_EQ(log.address, emitter);
        ASSERT_EQ(log.topics.size(), 3u);
        EXPECT_EQ(log.topics[0], swarm::vm::event_topic(signature));
        EXPECT_EQ(log.topics[1], word(a));
        EXPECT_EQ(log.topics[2], word(b));
        EXPECT_EQ(log.data, bytes(word(amount).view()));
    }

    Address deploy_token(const uint256& supply) {
        return deploy(alice_, token_,
                      {AbiValue::of_string("Swarm Token"), AbiValue::of_string("SWT"), AbiValue::of_uint(supply)});
    }

    Artifact token_;
    Artifact factory_;
    Artifact child_;
    State state_;
    BlockEnv env_;
    const PrivateKey alice_ = PrivateKey::from_seed("solidity-test alice");
    const PrivateKey bob_ = PrivateKey::from_seed("solidity-test bob");
    const PrivateKey carol_ = PrivateKey::from_seed("solidity-test carol");
};

// ---- ERC-20 ------------------------------------------------------------------------------------------

TEST_F(SolidityTest, TokenDeploymentMintsSupplyAndEmitsTransfer) {
    const uint256 supply = ether(1'000'000);
    const Address expected = create_address(alice_.address(), 0);
    auto r = send(alice_, std::nullopt,
                  deploy_data(token_, {AbiValue::of_string("Swarm Token"), AbiValue::of_string("SWT"),
                                       AbiValue::of_uint(supply)}));
    ASSERT_TRUE(r);
    ASSERT_TRUE(r->receipt.success);
    ASSERT_TRUE(r->contract_address);
    EXPECT_EQ(*r->contract_address, expected);
    // No immutables: the stored runtime code is exactly solc's deployedBytecode.
    ASSERT_NE(state_.find(expected), nullptr);
    EXPECT_EQ(*state_.find(expected)->code, token_.deployed_bytecode);
    ASSERT_EQ(r->receipt.logs.size(), 1u);
    expect_pair_log(r->receipt.logs[0], expected, "Transfer(address,address,uint256)", Address{}, alice_.address(),
                    supply);
    EXPECT_TRUE(r->receipt.bloom.may_contain(expected.view()));

    auto name = call_ok(bob_, expected, token_, "name", {});
    ASSERT_EQ(name.size(), 1u);
    ASSERT_NE(name[0].string(), nullptr);
    EXPECT_EQ(*name[0].string(), "Swarm Token");
    auto symbol = call_ok(bob_, expected, token_, "symbol", {});
    ASSERT_EQ(symbol.size(), 1u);
    ASSERT_NE(symbol[0].string(), nullptr);
    EXPECT_EQ(*symbol[0].string(), "SWT");
    EXPECT_EQ(call_uint(bob_, expected, token_, "decimals"), uint256{18});
    EXPECT_EQ(call_uint(bob_, expected, token_, "totalSupply"), supply);
    EXPECT_EQ(token_balance(expected, alice_.address()), supply);
    EXPECT_EQ(token_balance(expected, bob_.address()), uint256{});
}

TEST_F(SolidityTest, TransferReturnsTrueMovesBalancesAndLogs) {
    const uint256 supply = ether(1000);
    const Address token = deploy_token(supply);
    const uint256 amount = ether(250);

    auto r = call(alice_, token, token_, "transfer", {AbiValue::of_address(bob_.address()), AbiValue::of_uint(amount)});
    ASSERT_TRUE(r);
    ASSERT_TRUE(r->receipt.success);
    auto ret = decode_returns(token_, "transfer", r->output);
    ASSERT_EQ(ret.size(), 1u);
    ASSERT_NE(ret[0].boolean(), nullptr);
    EXPECT_TRUE(*ret[0].boolean());
    ASSERT_EQ(r->receipt.logs.size(), 1u);
    expect_pair_log(r->receipt.logs[0], token, "Transfer(address,address,uint256)", alice_.address(), bob_.address(),
                    amount);
    // The same log through the ABI's event decoder.
    auto args = decode_log(token_, "Transfer", r->receipt.logs[0]);
    ASSERT_EQ(args.size(), 3u);
    EXPECT_EQ(args[0], AbiValue::of_address(alice_.address()));
    EXPECT_EQ(args[1], AbiValue::of_address(bob_.address()));
    EXPECT_EQ(args[2], AbiValue::of_uint(amount));
    EXPECT_TRUE(r->receipt.bloom.may_contain(word(bob_.address()).view()));

    EXPECT_EQ(token_balance(token, alice_.address()), supply - amount);
    EXPECT_EQ(token_balance(token, bob_.address()), amount);
    EXPECT_EQ(call_uint(carol_, token, token_, "totalSupply"), supply);
}

TEST_F(SolidityTest, ApproveAndTransferFromSpendAllowance) {
    const uint256 supply = ether(1000);
    const Address token = deploy_token(supply);

    auto approved =
        call(alice_, token, token_, "approve", {AbiValue::of_address(bob_.address()), AbiValue::of_uint(ether(100))});
    ASSERT_TRUE(approved);
    ASSERT_TRUE(approved->receipt.success);
    auto ret = decode_returns(token_, "approve", approved->output);
    ASSERT_EQ(ret.size(), 1u);
    EXPECT_EQ(ret[0], AbiValue::of_bool(true));
    ASSERT_EQ(approved->receipt.logs.size(), 1u);
    expect_pair_log(approved->receipt.logs[0], token, "Approval(address,address,uint256)", alice_.address(),
                    bob_.address(), ether(100));
    EXPECT_EQ(call_uint(carol_, token, token_, "allowance",
                        {AbiValue::of_address(alice_.address()), AbiValue::of_address(bob_.address())}),
              ether(100));

    // Bob moves 60 of Alice's tokens to Carol.
    auto moved = call(
        bob_, token, token_, "transferFrom",
        {AbiValue::of_address(alice_.address()), AbiValue::of_address(carol_.address()), AbiValue::of_uint(ether(60))});
    ASSERT_TRUE(moved);
    ASSERT_TRUE(moved->receipt.success);
    ret = decode_returns(token_, "transferFrom", moved->output);
    ASSERT_EQ(ret.size(), 1u);
    EXPECT_EQ(ret[0], AbiValue::of_bool(true));
    ASSERT_EQ(moved->receipt.logs.size(), 1u);
    expect_pair_log(moved->receipt.logs[0], token, "Transfer(address,address,uint256)", alice_.address(),
                    carol_.address(), ether(60));
    EXPECT_EQ(call_uint(carol_, token, token_, "allowance",
                        {AbiValue::of_address(alice_.address()), AbiValue::of_address(bob_.address())}),
              ether(40));
    EXPECT_EQ(token_balance(token, alice_.address()), ether(940));
    EXPECT_EQ(token_balance(token, carol_.address()), ether(60));
    EXPECT_EQ(token_balance(token, bob_.address()), uint256{});

    // An unlimited allowance (2^256-1) is not decreased by spending.
    auto unlimited = call(alice_, token, token_, "approve",
                          {AbiValue::of_address(bob_.address()), AbiValue::of_uint(uint256::max())});
    ASSERT_TRUE(unlimited);
    ASSERT_TRUE(unlimited->receipt.success);
    auto spent = call(
        bob_, token, token_, "transferFrom",
        {AbiValue::of_address(alice_.address()), AbiValue::of_address(bob_.address()), AbiValue::of_uint(ether(1))});
    ASSERT_TRUE(spent);
    EXPECT_TRUE(spent->receipt.success);
    EXPECT_EQ(call_uint(carol_, token, token_, "allowance",
                        {AbiValue::of_address(alice_.address()), AbiValue::of_address(bob_.address())}),
              uint256::max());
    EXPECT_EQ(token_balance(token, bob_.address()), ether(1));
}

TEST_F(SolidityTest, TransferBeyondBalanceRevertsWithReasonAndChangesNothing) {
    const uint256 supply = ether(10);
    const Address token = deploy_token(supply);
    ASSERT_TRUE(
        call(alice_, token, token_, "transfer", {AbiValue::of_address(bob_.address()), AbiValue::of_uint(ether(3))}));

    const uint256 bob_eth = eth_balance(bob_.address());
    auto r =
        call(bob_, token, token_, "transfer", {AbiValue::of_address(carol_.address()), AbiValue::of_uint(ether(4))});
    ASSERT_TRUE(r);
    EXPECT_FALSE(r->receipt.success);
    EXPECT_EQ(r->status, swarm::vm::StatusCode::revert);
    EXPECT_TRUE(r->receipt.logs.empty());
    auto reason = swarm::vm::decode_error_string(r->output);
    ASSERT_TRUE(reason) << swarm::to_hex_0x(r->output);
    EXPECT_EQ(*reason, "SwarmToken: insufficient balance");
    // A revert still costs gas (charged by send's checks), and only gas.
    EXPECT_EQ(bob_eth - eth_balance(bob_.address()), uint256{r->gas_used} * kEffectivePrice);

    EXPECT_EQ(token_balance(token, bob_.address()), ether(3));
    EXPECT_EQ(token_balance(token, carol_.address()), uint256{});
    EXPECT_EQ(token_balance(token, alice_.address()), ether(7));
}

TEST_F(SolidityTest, AllowanceAndZeroAddressFailuresCarryReasons) {
    const Address token = deploy_token(ether(10));
    ASSERT_TRUE(
        call(alice_, token, token_, "approve", {AbiValue::of_address(bob_.address()), AbiValue::of_uint(ether(2))}));

    auto over = call(
        bob_, token, token_, "transferFrom",
        {AbiValue::of_address(alice_.address()), AbiValue::of_address(bob_.address()), AbiValue::of_uint(ether(3))});
    ASSERT_TRUE(over);
    EXPECT_FALSE(over->receipt.success);
    auto reason = swarm::vm::decode_error_string(over->output);
    ASSERT_TRUE(reason) << swarm::to_hex_0x(over->output);
    EXPECT_EQ(*reason, "SwarmToken: insufficient allowance");
    EXPECT_EQ(call_uint(carol_, token, token_, "allowance",
                        {AbiValue::of_address(alice_.address()), AbiValue::of_address(bob_.address())}),
              ether(2));

    auto to_zero = call(alice_, token, token_, "transfer", {AbiValue::of_address(Address{}), AbiValue::of_uint(1)});
    ASSERT_TRUE(to_zero);
    EXPECT_FALSE(to_zero->receipt.success);
    reason = swarm::vm::decode_error_string(to_zero->output);
    ASSERT_TRUE(reason);
    EXPECT_EQ(*reason, "SwarmToken: transfer to the zero address");
    EXPECT_EQ(token_balance(token, alice_.address()), ether(10));

    // A call with a selector the token does not have reverts with empty data (no fallback).
    auto unknown = send(alice_, token, bytes{0xde, 0xad, 0xbe, 0xef});
    ASSERT_TRUE(unknown);
    EXPECT_FALSE(unknown->receipt.success);
    EXPECT_TRUE(unknown->output.empty());
}

TEST_F(SolidityTest, LegacyEip155TransactionsDriveTheToken) {
    const Address token = deploy_token(ether(5));
    auto r = send(alice_, token,
                  call_data(token_, "transfer", {AbiValue::of_address(bob_.address()), AbiValue::of_uint(ether(2))}),
                  {}, TxType::kLegacy);
    ASSERT_TRUE(r);
    ASSERT_TRUE(r->receipt.success);
    ASSERT_EQ(r->receipt.logs.size(), 1u);
    expect_pair_log(r->receipt.logs[0], token, "Transfer(address,address,uint256)", alice_.address(), bob_.address(),
                    ether(2));
    EXPECT_EQ(token_balance(token, bob_.address()), ether(2));
}

TEST_F(SolidityTest, SignedTransactionIsBoundToChainSenderAndNonce) {
    const Address token = deploy_token(ether(5));
    Transaction tx;
    tx.type = TxType::kDynamicFee;
    tx.chain_id = kChainId;
    tx.nonce = nonce(alice_.address());
    tx.max_fee_per_gas = kMaxFee;
    tx.max_priority_fee_per_gas = kPriorityFee;
    tx.gas_limit = kGasLimit;
    tx.to = token;
    tx.data = call_data(token_, "transfer", {AbiValue::of_address(bob_.address()), AbiValue::of_uint(ether(1))});
    ASSERT_TRUE(swarm::chain::sign_transaction(tx, alice_));
    const bytes wire = swarm::chain::encode_transaction(tx);

    // Changing a signed field after signing changes (or breaks) the recovered sender: Alice's signature
    // authorises only the exact transaction she signed.
    {
        auto tampered = swarm::chain::decode_transaction(wire);
        ASSERT_TRUE(tampered);
        tampered->data =
            call_data(token_, "transfer", {AbiValue::of_address(carol_.address()), AbiValue::of_uint(ether(1))});
        auto sender = swarm::chain::recover_sender(*tampered);
        if (sender) {
            EXPECT_NE(*sender, alice_.address());
        }
    }

    auto decoded = swarm::chain::decode_transaction(wire);
    ASSERT_TRUE(decoded);
    auto sender = swarm::chain::recover_sender(*decoded);
    ASSERT_TRUE(sender);
    ASSERT_EQ(*sender, alice_.address());

    // Another chain rejects it before execution, leaving the state unchanged.
    BlockEnv other = env_;
    other.chain_id = uint256{kChainId + 1};
    auto wrong_chain = swarm::chain::transition(state_, other, *decoded, *sender);
    ASSERT_FALSE(wrong_chain);
    EXPECT_EQ(wrong_chain.error(), swarm::chain::TxValidationError::kWrongChainId);
    EXPECT_EQ(nonce(alice_.address()), tx.nonce);

    auto applied = swarm::chain::transition(state_, env_, *decoded, *sender);
    ASSERT_TRUE(applied);
    EXPECT_TRUE(applied->receipt.success);

    // Replaying the same bytes fails on the nonce.
    auto replay = swarm::chain::transition(state_, env_, *decoded, *sender);
    ASSERT_FALSE(replay);
    EXPECT_EQ(replay.error(), swarm::chain::TxValidationError::kNonceTooLow);
    EXPECT_EQ(token_balance(token, bob_.address()), ether(1));
}

// ---- CREATE2 and try/catch --------------------------------------------------------------------------

class FactoryTest : public SolidityTest {
  protected:
    void SetUp() override {
        SolidityTest::SetUp();
        if (HasFatalFailure()) return;
        factory_address_ = deploy(alice_, factory_, {});
        ASSERT_FALSE(HasFailure());
    }

    /// The Child initcode for (owner, tag): creation code ++ abi.encode(owner, tag).
    bytes child_initcode(const Address& owner, uint64_t tag) {
        return deploy_data(child_, {AbiValue::of_address(owner), AbiValue::of_uint(tag)});
    }

    /// Factory.deploy(salt, tag) from `key` with `value` wei; the address it returned.
    Address deploy_child(const PrivateKey& key, const Hash& salt, uint64_t tag, uint256 value = {}) {
        auto r = call(key, factory_address_, factory_, "deploy",
                      {AbiValue::of_bytes(salt.view()), AbiValue::of_uint(tag)}, value);
        if (!r) return {};
        EXPECT_TRUE(r->receipt.success) << swarm::to_hex_0x(r->output);
        auto ret = decode_returns(factory_, "deploy", r->output);
        if (ret.size() != 1 || ret[0].address() == nullptr) {
            ADD_FAILURE() << "deploy returned no address";
            return {};
        }
        last_deploy_ = std::move(*r);
        return *ret[0].address();
    }

    Address factory_address_;
    TransitionResult last_deploy_;
};

TEST_F(FactoryTest, Create2AddressMatchesSolidityPredictionAndEip1014) {
    const Hash salt = swarm::keccak256(swarm::as_bytes("swarm salt 1"));
    const uint64_t tag = 42;
    const Address expected = create2_address(factory_address_, salt, child_initcode(alice_.address(), tag));

    const Address predicted =
        call_address(alice_, factory_address_, factory_, "predict",
                     {AbiValue::of_bytes(salt.view()), AbiValue::of_address(alice_.address()), AbiValue::of_uint(tag)});
    EXPECT_EQ(predicted, expected);

    const uint256 value{1234};
    const Address child = deploy_child(alice_, salt, tag, value);
    EXPECT_EQ(child, expected);

    // Deployed(child indexed, salt indexed, predicted).
    ASSERT_EQ(last_deploy_.receipt.logs.size(), 1u);
    const Log& log = last_deploy_.receipt.logs[0];
    EXPECT_EQ(log.address, factory_address_);
    ASSERT_EQ(log.topics.size(), 3u);
    EXPECT_EQ(log.topics[0], swarm::vm::event_topic("Deployed(address,bytes32,address)"));
    EXPECT_EQ(log.topics[1], word(expected));
    EXPECT_EQ(log.topics[2], salt);
    EXPECT_EQ(log.data, bytes(word(expected).view()));

    // The child exists with code, the forwarded value, nonce 1, and its constructor's state.
    const auto* account = state_.find(expected);
    ASSERT_NE(account, nullptr);
    EXPECT_FALSE(account->code->empty());
    EXPECT_EQ(account->balance, value);
    EXPECT_EQ(account->nonce, 1u);
    EXPECT_EQ(eth_balance(factory_address_), uint256{});
    EXPECT_EQ(call_address(bob_, expected, child_, "owner"), alice_.address());
    EXPECT_EQ(call_address(bob_, expected, child_, "factory"), factory_address_);
    EXPECT_EQ(call_uint(bob_, expected, child_, "tag"), uint256{tag});
    EXPECT_EQ(call_address(bob_, factory_address_, factory_, "lastChild"), expected);
    // The factory's nonce went from 1 to 2 (CREATE2 increments it like CREATE).
    EXPECT_EQ(nonce(factory_address_), 2u);

    // Another salt, another address; the same salt from another owner is another initcode, so another address.
    const Hash salt2 = swarm::keccak256(swarm::as_bytes("swarm salt 2"));
    EXPECT_EQ(deploy_child(bob_, salt2, tag),
              create2_address(factory_address_, salt2, child_initcode(bob_.address(), tag)));
    EXPECT_EQ(deploy_child(bob_, salt, tag),
              create2_address(factory_address_, salt, child_initcode(bob_.address(), tag)));
}

TEST_F(FactoryTest, Create2CollisionFailsAndIsCaughtAsLowLevel) {
    const Hash salt = word(uint256{7});
    const Address child = deploy_child(alice_, salt, 1);
    ASSERT_FALSE(child.is_zero());
    const auto code_before = *state_.find(child)->code;

    // The same (salt, initcode) again: CREATE2 fails on the existing address, and `new` bubbles up an empty
    // revert, so the transaction reverts with no data.
    auto again =
        call(alice_, factory_address_, factory_, "deploy", {AbiValue::of_bytes(salt.view()), AbiValue::of_uint(1)});
    ASSERT_TRUE(again);
    EXPECT_FALSE(again->receipt.success);
    EXPECT_EQ(again->status, swarm::vm::StatusCode::revert);
    EXPECT_TRUE(again->output.empty()) << swarm::to_hex_0x(again->output);
    EXPECT_EQ(*state_.find(child)->code, code_before);

    // Under try/catch the failure reaches `catch (bytes memory)` with empty data.
    auto caught = call(alice_, factory_address_, factory_, "tryDeploy",
                       {AbiValue::of_bytes(salt.view()), AbiValue::of_address(alice_.address()), AbiValue::of_uint(1)});
    ASSERT_TRUE(caught);
    ASSERT_TRUE(caught->receipt.success) << swarm::to_hex_0x(caught->output);
    auto ret = decode_returns(factory_, "tryDeploy", caught->output);
    ASSERT_EQ(ret.size(), 4u);
    EXPECT_EQ(ret[0], AbiValue::of_bool(false));
    EXPECT_EQ(ret[1], AbiValue::of_address(Address{}));
    EXPECT_EQ(ret[2], AbiValue::of_string(""));
    EXPECT_EQ(ret[3], AbiValue::of_bytes(bytes{}));
    ASSERT_EQ(caught->receipt.logs.size(), 1u);
    auto args = decode_log(factory_, "CaughtLowLevel", caught->receipt.logs[0]);
    ASSERT_EQ(args.size(), 1u);
    EXPECT_EQ(args[0], AbiValue::of_bytes(bytes{}));
    EXPECT_EQ(call_uint(bob_, factory_address_, factory_, "caughtCount"), uint256{1});
}

TEST_F(FactoryTest, TryCatchCapturesRevertReason) {
    ASSERT_FALSE(deploy_child(alice_, word(uint256{1}), 5).is_zero());

    auto r = call(bob_, factory_address_, factory_, "tryFail", {AbiValue::of_string("robot 7 is offline")});
    ASSERT_TRUE(r);
    ASSERT_TRUE(r->receipt.success) << swarm::to_hex_0x(r->output);
    auto ret = decode_returns(factory_, "tryFail", r->output);
    ASSERT_EQ(ret.size(), 1u);
    EXPECT_EQ(ret[0], AbiValue::of_string("robot 7 is offline"));
    ASSERT_EQ(r->receipt.logs.size(), 1u);
    EXPECT_EQ(r->receipt.logs[0].address, factory_address_);
    auto args = decode_log(factory_, "CaughtReason", r->receipt.logs[0]);
    ASSERT_EQ(args.size(), 1u);
    EXPECT_EQ(args[0], AbiValue::of_string("robot 7 is offline"));

    auto stored = call_ok(bob_, factory_address_, factory_, "lastReason", {});
    ASSERT_EQ(stored.size(), 1u);
    EXPECT_EQ(stored[0], AbiValue::of_string("robot 7 is offline"));

    // A long reason (several ABI words) survives the round trip through returndata.
    const std::string long_reason(150, 'x');
    auto long_r = call(bob_, factory_address_, factory_, "tryFail", {AbiValue::of_string(long_reason)});
    ASSERT_TRUE(long_r);
    ASSERT_TRUE(long_r->receipt.success);
    ret = decode_returns(factory_, "tryFail", long_r->output);
    ASSERT_EQ(ret.size(), 1u);
    EXPECT_EQ(ret[0], AbiValue::of_string(long_reason));
    EXPECT_EQ(call_uint(bob_, factory_address_, factory_, "caughtCount"), uint256{2});
}

TEST_F(FactoryTest, TryCatchCapturesPanicCodes) {
    ASSERT_FALSE(deploy_child(alice_, word(uint256{2}), 5).is_zero());

    auto divided = call(bob_, factory_address_, factory_, "tryDivide", {AbiValue::of_uint(10), AbiValue::of_uint(3)});
    ASSERT_TRUE(divided);
    ASSERT_TRUE(divided->receipt.success);
    auto ret = decode_returns(factory_, "tryDivide", divided->output);
    ASSERT_EQ(ret.size(), 3u);
    EXPECT_EQ(ret[0], AbiValue::of_bool(true));
    EXPECT_EQ(ret[1], AbiValue::of_uint(3));
    EXPECT_EQ(ret[2], AbiValue::of_uint(0));
    ASSERT_EQ(divided->receipt.logs.size(), 1u);
    EXPECT_EQ(decode_log(factory_, "Succeeded", divided->receipt.logs[0]), std::vector<AbiValue>{AbiValue::of_uint(3)});

    auto by_zero = call(bob_, factory_address_, factory_, "tryDivide", {AbiValue::of_uint(10), AbiValue::of_uint(0)});
    ASSERT_TRUE(by_zero);
    ASSERT_TRUE(by_zero->receipt.success) << swarm::to_hex_0x(by_zero->output);
    ret = decode_returns(factory_, "tryDivide", by_zero->output);
    ASSERT_EQ(ret.size(), 3u);
    EXPECT_EQ(ret[0], AbiValue::of_bool(false));
    EXPECT_EQ(ret[1], AbiValue::of_uint(0));
    EXPECT_EQ(ret[2], AbiValue::of_uint(static_cast<uint64_t>(swarm::vm::PanicCode::division_by_zero)));
    ASSERT_EQ(by_zero->receipt.logs.size(), 1u);
    EXPECT_EQ(decode_log(factory_, "CaughtPanic", by_zero->receipt.logs[0]),
              std::vector<AbiValue>{AbiValue::of_uint(0x12)});

    auto asserted = call(bob_, factory_address_, factory_, "tryAssert", {AbiValue::of_uint(0)});
    ASSERT_TRUE(asserted);
    ASSERT_TRUE(asserted->receipt.success);
    ret = decode_returns(factory_, "tryAssert", asserted->output);
    ASSERT_EQ(ret.size(), 1u);
    EXPECT_EQ(ret[0], AbiValue::of_uint(static_cast<uint64_t>(swarm::vm::PanicCode::assert_failed)));
    EXPECT_EQ(call_uint(bob_, factory_address_, factory_, "lastPanic"), uint256{1});

    auto passed = call(bob_, factory_address_, factory_, "tryAssert", {AbiValue::of_uint(9)});
    ASSERT_TRUE(passed);
    ret = decode_returns(factory_, "tryAssert", passed->output);
    ASSERT_EQ(ret.size(), 1u);
    EXPECT_EQ(ret[0], AbiValue::of_uint(0));
    EXPECT_TRUE(passed->receipt.logs.empty());
    EXPECT_EQ(call_uint(bob_, factory_address_, factory_, "caughtCount"), uint256{2});
}

TEST_F(FactoryTest, TryCatchCapturesConstructorRevertUnderCreate2) {
    const Hash salt = word(uint256{3});
    auto bad = call(alice_, factory_address_, factory_, "tryDeploy",
                    {AbiValue::of_bytes(salt.view()), AbiValue::of_address(Address{}), AbiValue::of_uint(5)});
    ASSERT_TRUE(bad);
    ASSERT_TRUE(bad->receipt.success) << swarm::to_hex_0x(bad->output);
    auto ret = decode_returns(factory_, "tryDeploy", bad->output);
    ASSERT_EQ(ret.size(), 4u);
    EXPECT_EQ(ret[0], AbiValue::of_bool(false));
    EXPECT_EQ(ret[2], AbiValue::of_string("Child: zero owner"));
    // The failed creation leaves no account behind.
    EXPECT_EQ(state_.find(create2_address(factory_address_, salt, child_initcode(Address{}, 5))), nullptr);

    auto good = call(alice_, factory_address_, factory_, "tryDeploy",
                     {AbiValue::of_bytes(salt.view()), AbiValue::of_address(carol_.address()), AbiValue::of_uint(5)});
    ASSERT_TRUE(good);
    ASSERT_TRUE(good->receipt.success);
    ret = decode_returns(factory_, "tryDeploy", good->output);
    ASSERT_EQ(ret.size(), 4u);
    EXPECT_EQ(ret[0], AbiValue::of_bool(true));
    const Address expected = create2_address(factory_address_, salt, child_initcode(carol_.address(), 5));
    EXPECT_EQ(ret[1], AbiValue::of_address(expected));
    EXPECT_EQ(call_address(bob_, expected, child_, "owner"), carol_.address());
}

TEST_F(FactoryTest, UncaughtFailuresReachTheReceipt) {
    const Address child = deploy_child(alice_, word(uint256{4}), 5);
    ASSERT_FALSE(child.is_zero());

    auto reverted = call(bob_, child, child_, "fail", {AbiValue::of_string("boom")});
    ASSERT_TRUE(reverted);
    EXPECT_FALSE(reverted->receipt.success);
    EXPECT_EQ(reverted->status, swarm::vm::StatusCode::revert);
    auto reason = swarm::vm::decode_error_string(reverted->output);
    ASSERT_TRUE(reason);
    EXPECT_EQ(*reason, "boom");

    auto panicked = call(bob_, child, child_, "divide", {AbiValue::of_uint(1), AbiValue::of_uint(0)});
    ASSERT_TRUE(panicked);
    EXPECT_FALSE(panicked->receipt.success);
    auto code = swarm::vm::decode_panic(panicked->output);
    ASSERT_TRUE(code) << swarm::to_hex_0x(panicked->output);
    EXPECT_EQ(*code, uint256{0x12});

    // tryFail without a child: the external call to address 0 has no code, so Solidity's extcodesize check
    // reverts the whole transaction (this failure is not caught by try/catch).
    auto fresh = deploy(bob_, factory_, {});
    auto no_child = call(bob_, fresh, factory_, "tryFail", {AbiValue::of_string("x")});
    ASSERT_TRUE(no_child);
    EXPECT_FALSE(no_child->receipt.success);
    EXPECT_TRUE(no_child->receipt.logs.empty());
}

}  // namespace
