// Replay speed of `ledger replay` over a long chain built in-process with Blockchain::build_block into a
// LevelDB ChainStore: prints the build time, then verify and replay rates in blocks/s and tx/s, and how many
// times faster than the chain's production rate (one block per Clique period) replay runs.
//
//   chain_ledger_replay_bench [blocks=10000] [txs_per_block=2] [period_s=1]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "chain/ledger/audit.hpp"
#include "chain/ledger/source.hpp"
#include "tests/chain/ledger/test_chain.hpp"

int main(int argc, char** argv) {
    using namespace swarm::chain::ledger;
    testing::ChainSpec spec;
    spec.blocks = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10000;
    spec.txs_per_block = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 2;
    spec.period = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
    const auto t0 = std::chrono::steady_clock::now();
    testing::TestChain chain(spec);
    const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("built %zu blocks, %zu transactions in %.2f s\n", spec.blocks, chain.transactions(), build_s);

    auto source = StoreSource::open(chain.datadir().string(), default_natives());
    if (!source) {
        std::fprintf(stderr, "open: %s\n", source.error().message.c_str());
        return 1;
    }
    auto v = verify_chain(**source, chain.genesis());
    if (!v || !v->ok()) {
        std::fprintf(stderr, "verify failed: %s\n", v ? to_string(*v->finding).c_str() : v.error().message.c_str());
        return 1;
    }
    std::printf("verify: %llu blocks in %.3f s = %.0f blocks/s, %.0f tx/s\n",
                static_cast<unsigned long long>(v->blocks), v->seconds, static_cast<double>(v->blocks) / v->seconds,
                static_cast<double>(v->transactions) / v->seconds);
    auto r = replay_chain(**source, chain.genesis());
    if (!r || !r->ok()) {
        std::fprintf(stderr, "replay failed: %s\n", r ? to_string(*r->finding).c_str() : r.error().message.c_str());
        return 1;
    }
    const double bps = static_cast<double>(r->blocks) / r->seconds;
    const double production = 1.0 / static_cast<double>(spec.period);
    std::printf("replay: %llu blocks, %llu transactions in %.3f s = %.0f blocks/s, %.0f tx/s\n",
                static_cast<unsigned long long>(r->blocks), static_cast<unsigned long long>(r->transactions),
                r->seconds, bps, static_cast<double>(r->transactions) / r->seconds);
    std::printf("production rate %.2f blocks/s (period %llu s): replay is %.0fx faster (required >= 50x)\n", production,
                static_cast<unsigned long long>(spec.period), bps / production);
    return bps / production >= 50.0 ? 0 : 2;
}
