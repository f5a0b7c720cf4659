// The chain core's per-transaction cost in one process, no network: admitting signed transfers to the mempool
// (sender recovery), building and sealing a block from the pool, and importing it into a second node with a
// LevelDB store (execution, roots, one write batch), with senders memoized. Prints microseconds
// per transaction and the implied single-core ceiling in tx/s. Profile it with perf or callgrind.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "chain/blockchain/blockchain.hpp"
#include "chain/execution/sender_cache.hpp"
#include "chain/mempool/mempool.hpp"
#include "chain/storage/chain_store.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double us_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

class ChainAccounts final : public AccountSource {
  public:
    explicit ChainAccounts(const Blockchain& c) : chain_(c) {}
    uint64_t nonce(const Address& a) const override { return chain_.nonce(a); }
    uint256 balance(const Address& a) const override { return chain_.balance(a); }

  private:
    const Blockchain& chain_;
};

}  // namespace

int main(int argc, char** argv) {
    const size_t per_block = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 2500;
    const size_t blocks = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 4;
    const size_t n_senders = 256;

    std::vector<PrivateKey> signers;
    for (const char* seed : {"bench-signer-a", "bench-signer-b", "bench-signer-c", "bench-signer-d"})
        signers.push_back(PrivateKey::from_seed(seed));
    std::sort(signers.begin(), signers.end(),
              [](const PrivateKey& a, const PrivateKey& b) { return a.address() < b.address(); });
    Genesis genesis;
    genesis.config.chain_id = 1337;
    genesis.config.clique.period = 1;
    genesis.timestamp = 1000;
    genesis.gas_limit = 21000ULL * 8000;
    for (const auto& k : signers) genesis.signers.push_back(k.address());
    std::vector<PrivateKey> senders;
    for (size_t i = 0; i < n_senders; ++i) {
        senders.push_back(PrivateKey::from_seed("bench-sender-" + std::to_string(i)));
        genesis.alloc[senders.back().address()].balance = uint256{1'000'000'000'000ULL};
    }

    const size_t total = per_block * blocks;
    std::vector<Transaction> txs(total);
    for (size_t k = 0; k < total; ++k) {
        Transaction& tx = txs[k];
        tx.type = TxType::kDynamicFee;
        tx.chain_id = 1337;
        tx.nonce = k / n_senders;
        tx.gas_limit = 21000;
        Address to;
        to.bytes[0] = 0xee;
        to.bytes[19] = static_cast<uint8_t>(k % n_senders);
        tx.to = to;
        tx.value = uint256{1};
        if (!sign_transaction(tx, senders[k % n_senders])) return 1;
    }

    const fs::path dir_a = fs::temp_directory_path() / ("swarm-core-bench-a-" + std::to_string(::getpid()));
    const fs::path dir_b = fs::temp_directory_path() / ("swarm-core-bench-b-" + std::to_string(::getpid()));
    fs::remove_all(dir_a);
    fs::remove_all(dir_b);
    {
        auto store_a = ChainStore::open(dir_a.string());
        auto store_b = ChainStore::open(dir_b.string());
        if (!store_a || !store_b) return 1;
        auto sealer = Blockchain::open(genesis, store_a->get());
        auto follower = Blockchain::open(genesis, store_b->get());
        if (!sealer || !follower) return 1;
        MempoolConfig mc;
        mc.chain_id = 1337;
        mc.block_gas_limit = genesis.gas_limit;
        mc.max_total = total + 1;
        mc.max_per_sender = total;
        mc.max_nonce_gap = total;
        Mempool pool(mc);
        ChainAccounts accounts(**sealer);

        double add_us = 0, pending_us = 0, build_us = 0, import_own_us = 0, import_cold_us = 0, remove_us = 0;
        for (size_t b = 0; b < blocks; ++b) {
            auto t = Clock::now();
            for (size_t i = 0; i < per_block; ++i) (void)pool.add(txs[b * per_block + i], accounts);
            add_us += us_since(t);
            t = Clock::now();
            auto pending = pool.pending();
            pending_us += us_since(t);
            t = Clock::now();
            const Header head = (*sealer)->head();
            auto block =
                (*sealer)->build_block(pending, head.timestamp + 1, signers[(head.number + 1) % signers.size()]);
            build_us += us_since(t);
            if (!block || block->transactions.size() != per_block) {
                std::fprintf(stderr, "block %zu: %zu of %zu included\n", b, block ? block->transactions.size() : 0,
                             per_block);
                return 1;
            }
            t = Clock::now();
            if (!(*sealer)->import_block(*block)) return 1;
            import_own_us += us_since(t);
            t = Clock::now();
            pool.remove_included(block->transactions);
            remove_us += us_since(t);
            // The follower's sender memo is warm (the memo is per process), as on a node that got the
            // transactions by gossip before the block.
            t = Clock::now();
            auto r = (*follower)->import_block(*block);
            import_cold_us += us_since(t);
            if (!r) {
                std::fprintf(stderr, "follower import failed: %s\n", to_string(r.error()).c_str());
                return 1;
            }
        }
        const double n = static_cast<double>(total);
        std::printf("%zu blocks x %zu transfers from %zu senders (per transaction, microseconds):\n", blocks, per_block,
                    n_senders);
        std::printf("  mempool add (recovers the sender) %.2f\n", add_us / n);
        std::printf("  pending()                         %.2f\n", pending_us / n);
        std::printf("  build_block (execute, roots, seal) %.2f\n", build_us / n);
        std::printf("  import own block (reuses the build) %.2f\n", import_own_us / n);
        std::printf("  remove_included                    %.2f\n", remove_us / n);
        std::printf("  import on a second node (senders memoized) %.2f\n", import_cold_us / n);
        const double node_path = (add_us + pending_us + build_us + import_own_us + remove_us) / n;
        std::printf("  sealer path total %.2f us/tx = %.0f tx/s on one core\n", node_path, 1e6 / node_path);
        const double follower_path = (add_us + import_cold_us + remove_us) / n;
        std::printf("  follower path (add from gossip + import + remove) %.2f us/tx = %.0f tx/s on one core\n",
                    follower_path, 1e6 / follower_path);
    }
    fs::remove_all(dir_a);
    fs::remove_all(dir_b);
    return 0;
}
