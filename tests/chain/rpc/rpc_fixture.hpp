#pragma once
/// A one-signer Clique chain with a few sealed blocks, shared by the dispatcher and server tests:
///   block 1: an EIP-1559 transfer alice -> bob (1000 wei) and an EIP-155 legacy transfer (7 wei);
///   block 2: the deployment of kRuntime (below);
///   block 3: a call storing 0x2a (emits one log) and a call with empty calldata (reverts with 0xdeadbeef).

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "chain/blockchain/blockchain.hpp"
#include "chain/execution/host.hpp"
#include "chain/rpc/dispatcher.hpp"

namespace swarm::chain::rpc::testing {

using nlohmann::json;

/// Runtime: with empty calldata, revert(0xdeadbeef); otherwise v = calldataload(0); sstore(0, v);
/// log1(mem[0..32] = v, topic 0xaa); return v.
inline bytes runtime_code() {
    return *from_hex(
        "3615601b57"                                    // CALLDATASIZE ISZERO PUSH1 0x1b JUMPI
        "6000358060005560005260aa60206000a160206000f3"  // store, log, return
        "5b63deadbeef6000526004601cfd");                // JUMPDEST, revert 4 bytes at 28
}

/// Initcode: CODECOPY the runtime (41 bytes at offset 12) to memory and return it.
inline bytes init_code() {
    return *from_hex("6029600c60003960296000f3") + runtime_code();
}

inline Hash topic_aa() {
    Hash h;
    h.bytes[31] = 0xaa;
    return h;
}

/// A TxSubmitter that records what it is given.
class FakeSubmitter final : public TxSubmitter {
  public:
    Result<Hash, std::string> submit(const Transaction& tx, bytes_view) override {
        std::lock_guard lock(mutex_);
        if (reject) return fail(std::string("nonce too low"));
        txs.push_back(tx);
        return transaction_hash(tx);
    }
    size_t pending_count() const override {
        std::lock_guard lock(mutex_);
        return txs.size();
    }
    std::optional<uint64_t> pending_nonce(const Address& sender) const override {
        std::lock_guard lock(mutex_);
        std::optional<uint64_t> next;
        for (const auto& tx : txs)
            if (recover_sender(tx).value_or(Address{}) == sender) next = std::max(next.value_or(0), tx.nonce + 1);
        return next;
    }
    bool reject = false;
    std::vector<Transaction> txs;

  private:
    mutable std::mutex mutex_;
};

class RpcChainTest : public ::testing::Test {
  protected:
    RpcChainTest() : signer(PrivateKey::from_seed("rpc-signer")), alice(PrivateKey::from_seed("rpc-alice")) {
        genesis.config.chain_id = 1337;
        genesis.config.clique.period = 2;
        genesis.timestamp = 1000;
        genesis.signers = {signer.address()};
        genesis.alloc[alice.address()].balance = uint256{1'000'000'000'000ULL};
        bob.bytes[0] = 0xb0;
        auto bc = Blockchain::open(genesis);
        EXPECT_TRUE(bc.has_value());
        chain = std::move(*bc);
        contract = create_address(alice.address(), 2);

        transfer_tx = signed_tx(TxType::kDynamicFee, 0, bob, 1000, {}, 21000);
        legacy_tx = signed_tx(TxType::kLegacy, 1, bob, 7, {}, 21000);
        seal({transfer_tx, legacy_tx});
        deploy_tx = signed_tx(TxType::kDynamicFee, 2, std::nullopt, 0, init_code(), 200000);
        seal({deploy_tx});
        store_tx = signed_tx(TxType::kDynamicFee, 3, contract, 0, to_be_bytes(uint256{0x2a}), 100000);
        revert_tx = signed_tx(TxType::kDynamicFee, 4, contract, 0, {}, 100000);
        seal({store_tx, revert_tx});
        dispatcher = std::make_unique<Dispatcher>(*chain, &submitter);
        dispatcher->set_peer_count([] { return size_t{5}; });
    }

    Transaction signed_tx(TxType type, uint64_t nonce, std::optional<Address> to, uint64_t value, bytes data,
                          uint64_t gas) const {
        Transaction tx;
        tx.type = type;
        tx.chain_id = 1337;
        tx.nonce = nonce;
        tx.gas_limit = gas;
        tx.to = to;
        tx.value = value;
        tx.data = std::move(data);
        EXPECT_TRUE(sign_transaction(tx, alice).has_value());
        return tx;
    }

    Block seal(const std::vector<Transaction>& txs) {
        auto b = chain->build_block(txs, chain->head().timestamp + 2, signer);
        EXPECT_TRUE(b.has_value());
        EXPECT_EQ(b->transactions.size(), txs.size());
        auto r = chain->import_block(*b);
        EXPECT_TRUE(r.has_value());
        blocks.push_back(*b);
        return *b;
    }

    /// Sends one request and returns the parsed response object.
    json rpc(const std::string& method, json params = json::array()) const {
        const json req = {{"jsonrpc", "2.0"}, {"id", 1}, {"method", method}, {"params", std::move(params)}};
        const std::string out = dispatcher->handle(req.dump());
        return json::parse(out);
    }
    /// The result of a request that must succeed.
    json result(const std::string& method, json params = json::array()) const {
        const json r = rpc(method, std::move(params));
        EXPECT_TRUE(r.contains("result")) << method << ": " << r.dump();
        return r.contains("result") ? r["result"] : json();
    }
    /// The error code of a request that must fail.
    int error_code(const std::string& method, json params = json::array()) const {
        const json r = rpc(method, std::move(params));
        EXPECT_TRUE(r.contains("error")) << method << ": " << r.dump();
        return r.contains("error") ? r["error"]["code"].get<int>() : 0;
    }

    static std::string hash_hex(const Transaction& tx) { return transaction_hash(tx).hex(); }

    PrivateKey signer;
    PrivateKey alice;
    Address bob;
    Address contract;
    Genesis genesis;
    std::unique_ptr<Blockchain> chain;
    std::vector<Block> blocks;
    Transaction transfer_tx, legacy_tx, deploy_tx, store_tx, revert_tx;
    FakeSubmitter submitter;
    std::unique_ptr<Dispatcher> dispatcher;
};

}  // namespace swarm::chain::rpc::testing
