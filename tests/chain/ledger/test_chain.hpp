#pragma once
// A small Clique chain built in-process into a LevelDB ChainStore, for the ledger's tests and its replay
// benchmark: three signers sealing in turn, a funded sender deploying a counter contract (SSTORE + LOG1) and
// then calling it and sending plain transfers; plus a native token at genesis. The genesis JSON is written
// beside the data directory (DIR/../genesis.json), where `ledger` looks for it.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "chain/blockchain/blockchain.hpp"
#include "chain/execution/host.hpp"
#include "chain/storage/chain_store.hpp"
#include "vm/abi/signature.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::chain::ledger::testing {

namespace fs = std::filesystem;

/// A temporary directory removed with everything in it.
class TempDir {
  public:
    TempDir() {
        std::string tmpl = (fs::temp_directory_path() / "swarm-ledger-test-XXXXXX").string();
        if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
        path_ = tmpl;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const fs::path& path() const { return path_; }

  private:
    fs::path path_;
};

/// keccak256("Bumped(uint256)"), the counter's event.
inline Hash bumped_topic() {
    return vm::event_topic("Bumped(uint256)");
}

/// Runtime: slot1 += 1; emit Bumped(slot1) as LOG1(topic, abi word). Init code copies and returns it.
inline bytes counter_initcode() {
    bytes runtime = {0x60, 0x01, 0x54, 0x60, 0x01, 0x01, 0x80, 0x60, 0x01, 0x55, 0x60, 0x00, 0x52, 0x7f};
    const Hash t = bumped_topic();
    runtime.append(t.data(), 32);
    runtime += bytes{0x60, 0x20, 0x60, 0x00, 0xa1, 0x00};
    bytes init = {0x60, static_cast<uint8_t>(runtime.size()), 0x60, 0x0c, 0x60, 0x00, 0x39,
                  0x60, static_cast<uint8_t>(runtime.size()), 0x60, 0x00, 0xf3};
    return init + runtime;
}

struct ChainSpec {
    size_t blocks = 12;
    /// Transactions per block after the deployment block (alternating counter calls and transfers).
    size_t txs_per_block = 2;
    uint64_t period = 1;
    /// Salt for the transfers' recipient, so two specs can build chains that part.
    uint8_t salt = 0;
    /// Blocks from which `salt` applies (earlier ones are the same for every salt).
    size_t salt_from = 0;
};

/// A chain in DIR/data with DIR/genesis.json.
class TestChain {
  public:
    explicit TestChain(const ChainSpec& spec = {}, const fs::path* root = nullptr) : spec_(spec) {
        root_ = root != nullptr ? *root : dir_.path();
        for (uint8_t b : {0x11, 0x22, 0x33}) signers_.push_back(*PrivateKey::from_bytes(bytes(32, b)));
        alice_ = PrivateKey::from_seed("ledger-test-alice");
        nlohmann::json g = {
            {"config",
             {{"chainId", 1337}, {"clique", {{"period", spec.period}, {"epoch", 30000}}}, {"baseFeePerGas", 0}}},
            {"timestamp", 1700000000},
            {"gasLimit", 30000000},
            {"signers", nlohmann::json::array()},
            {"alloc", nlohmann::json::object()},
            {"native",
             {{{"kind", "swarm:token"},
               {"address", "0x0000000000000000000000000000000000005001"},
               {"params", {{"balances", {{alice_.address().hex(), "1000000"}}}}}}}}};
#if SWARM_NATIVES_TASK_TREE
        // The task tree with its default parameters, as the token's minter (the fixed cross-team layout).
        g["native"][0]["params"]["minter"] = "0x0000000000000000000000000000000000005002";
        g["native"].push_back({{"kind", "swarm:task_tree"},
                               {"address", "0x0000000000000000000000000000000000005002"},
                               {"params", nlohmann::json::object()}});
#endif
        for (const auto& k : signers_) g["signers"].push_back(k.address().hex());
        g["alloc"][alice_.address().hex()] = {{"balance", "0x3635c9adc5dea00000"}};
        genesis_json_ = g.dump(2);
        std::ofstream(root_ / "genesis.json") << genesis_json_;
        auto parsed = parse_genesis(genesis_json_);
        if (!parsed) throw std::runtime_error("genesis: " + parsed.error().message);
        genesis_ = *parsed;
        contract_ = create_address(alice_.address(), 0);
        build();
    }

    const fs::path& root() const {
        return root_;
    }
    fs::path datadir() const {
        return root_ / "data";
    }
    fs::path genesis_path() const {
        return root_ / "genesis.json";
    }
    const Genesis& genesis() const {
        return genesis_;
    }
    const Address& contract() const {
        return contract_;
    }
    Address alice() const {
        return alice_.address();
    }
    /// Hashes of the canonical blocks, by number.
    const std::vector<Hash>& hashes() const {
        return hashes_;
    }
    /// Transaction hashes per block.
    const std::vector<std::vector<Hash>>& tx_hashes() const {
        return tx_hashes_;
    }
    size_t transactions() const {
        return transactions_;
    }

  private:
    Transaction signed_tx(uint64_t nonce, std::optional<Address> to, bytes data, uint64_t value, uint64_t gas) {
        Transaction tx;
        tx.type = TxType::kDynamicFee;
        tx.chain_id = 1337;
        tx.nonce = nonce;
        tx.gas_limit = gas;
        tx.to = to;
        tx.value = value;
        tx.data = std::move(data);
        if (!sign_transaction(tx, alice_)) throw std::runtime_error("signing failed");
        return tx;
    }

    void build() {
        std::error_code ec;
        fs::create_directories(datadir(), ec);
        StorageOptions so;
        so.sync = false;
        auto store = ChainStore::open(datadir().string(), so);
        if (!store) throw std::runtime_error("store: " + std::string(to_string(store.error())));
        auto chain = Blockchain::open(genesis_, store->get());
        if (!chain) throw std::runtime_error("chain: " + chain.error().message);
        Blockchain& bc = **chain;
        hashes_.push_back(bc.genesis_hash());
        tx_hashes_.emplace_back();
        uint64_t nonce = 0;
        for (size_t n = 1; n <= spec_.blocks; ++n) {
            std::vector<Transaction> txs;
            if (n == 1) {
                txs.push_back(signed_tx(nonce++, std::nullopt, counter_initcode(), 0, 200000));
            } else {
                for (size_t i = 0; i < spec_.txs_per_block; ++i) {
                    if (i % 2 == 0) {
                        txs.push_back(signed_tx(nonce++, contract_, {}, 0, 100000));
                    } else {
                        const uint8_t salt = n >= spec_.salt_from ? spec_.salt : 0;
                        Address to;
                        to.bytes[19] = static_cast<uint8_t>(0x40 + (n % 7));
                        to.bytes[0] = salt;
                        txs.push_back(signed_tx(nonce++, to, {}, 1000 + n, 21000));
                    }
                }
            }
            const Address& who = bc.signers().in_turn_signer(n);
            const PrivateKey* key = nullptr;
            for (const auto& k : signers_)
                if (k.address() == who) key = &k;
            auto block = bc.build_block(txs, genesis_.timestamp + n * spec_.period, *key);
            if (!block) throw std::runtime_error("build: " + std::string(to_string(block.error())));
            if (block->transactions.size() != txs.size()) throw std::runtime_error("a transaction was skipped");
            auto imported = bc.import_block(*block);
            if (!imported) throw std::runtime_error("import: " + to_string(imported.error()));
            hashes_.push_back(block->hash());
            tx_hashes_.emplace_back();
            for (const auto& tx : block->transactions) tx_hashes_.back().push_back(transaction_hash(tx));
            transactions_ += block->transactions.size();
        }
    }

    ChainSpec spec_;
    TempDir dir_;
    fs::path root_;
    std::vector<PrivateKey> signers_;
    PrivateKey alice_ = PrivateKey::from_seed("x");
    std::string genesis_json_;
    Genesis genesis_;
    Address contract_;
    std::vector<Hash> hashes_;
    std::vector<std::vector<Hash>> tx_hashes_;
    size_t transactions_ = 0;
};

}  // namespace swarm::chain::ledger::testing
