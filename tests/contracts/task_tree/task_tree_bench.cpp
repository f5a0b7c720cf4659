// Cost of one submitReport transaction (chain::transition, token calls, clustering, settlement, storage)
// in task-tree contracts already holding 100, 1,000 and 10,000 reports. The target: at 10,000 a
// report takes at most 2 ms and at most twice the time at 1,000. Gas per report is reported too.
//
// Workload (15 robots, the default parameters): 3 landmark hot spots per 4 m^2 that robots report with 1 cm
// noise (task 1, a fifth of them misclassified as free space) and free-space reports at uniform positions
// (task 2), half and half. Two arenas:
//  - ConstantDensity: the arena grows with the report count (100 reports per m^2), as in a large arena
//    being explored;
//  - FixedArena: the paper's 2 m x 2 m small arena, so the density grows with the count.
// Reports that the contract refuses (the open-proposal cap) are timed too.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "tests/contracts/task_tree/harness.hpp"

namespace swarm::contracts::task_tree {
namespace {

using testing::Harness;

struct Workload {
    explicit Workload(size_t n, bool fixed_arena) : rng(n * 7 + (fixed_arena ? 1 : 0)) {
        const double side_m = fixed_arena ? 2.0 : std::max(2.0, std::sqrt(static_cast<double>(n) / 100.0));
        side_um = static_cast<int64_t>(side_m * 1e6);
        const size_t spots = std::max<size_t>(3, static_cast<size_t>(3.0 * side_m * side_m / 4.0));
        std::uniform_int_distribution<int64_t> u(0, side_um);
        for (size_t i = 0; i < spots; ++i) hot.push_back({u(rng), u(rng)});
        TaskTreeParams p;
        p.swarm_size = 15;
        h = std::make_unique<Harness>(p, std::vector<uint256>(15, uint256{100} * uint256{1'000'000'000'000'000'000u}));
        h->check_every_tx = false;
        while (h->report_count() < n) step();
    }

    testing::Submission step() {
        std::uniform_int_distribution<int64_t> u(0, side_um);
        std::normal_distribution<double> noise(0.0, 10'000.0);
        const Address& robot = h->robots()[rng() % h->robots().size()];
        testing::Submission s;
        if (rng() % 2 == 0) {
            const Point c = hot[rng() % hot.size()];
            s = h->submit(robot, c.x_um + static_cast<int64_t>(noise(rng)), c.y_um + static_cast<int64_t>(noise(rng)),
                          rng() % 5 == 0 ? kTaskFreeSpace : kTaskLandmark);
        } else {
            s = h->submit(robot, u(rng), u(rng), kTaskFreeSpace);
        }
        if (++txs % 10 == 0) h->next_block();
        return s;
    }

    std::mt19937_64 rng;
    int64_t side_um = 0;
    std::vector<Point> hot;
    std::unique_ptr<Harness> h;
    uint64_t txs = 0;
};

Workload& workload(size_t n, bool fixed) {
    static std::map<std::pair<size_t, bool>, std::unique_ptr<Workload>> cache;
    auto& w = cache[{n, fixed}];
    if (!w) w = std::make_unique<Workload>(n, fixed);
    return *w;
}

void run(benchmark::State& state, bool fixed) {
    Workload& w = workload(static_cast<size_t>(state.range(0)), fixed);
    uint64_t gas = 0, gas_max = 0, accepted = 0, refused = 0;
    for (auto _ : state) {
        const testing::Submission s = w.step();
        if (s.ok) {
            gas += s.gas;
            gas_max = std::max(gas_max, s.gas);
            ++accepted;
        } else {
            ++refused;
        }
    }
    state.counters["gas_per_report"] = benchmark::Counter(accepted ? static_cast<double>(gas) / accepted : 0.0);
    state.counters["gas_max"] = benchmark::Counter(static_cast<double>(gas_max));
    state.counters["refused"] = benchmark::Counter(static_cast<double>(refused));
    state.counters["reports_held"] = benchmark::Counter(static_cast<double>(w.h->report_count()));
}

void BM_SubmitConstantDensity(benchmark::State& state) {
    run(state, false);
}
void BM_SubmitFixedArena(benchmark::State& state) {
    run(state, true);
}

// Each run adds its reports, so the count drifts by at most 5 % (the iteration counts below).
BENCHMARK(BM_SubmitConstantDensity)->Arg(100)->Iterations(5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SubmitConstantDensity)->Arg(1000)->Iterations(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SubmitConstantDensity)->Arg(10000)->Iterations(500)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SubmitFixedArena)->Arg(100)->Iterations(5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SubmitFixedArena)->Arg(1000)->Iterations(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SubmitFixedArena)->Arg(10000)->Iterations(500)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace swarm::contracts::task_tree

BENCHMARK_MAIN();
