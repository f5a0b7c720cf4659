// Cost of one report in the task-tree maths core: insert into the local GRF, a variance query at the report
// (the free-space reward, eq. 6-7), re-clustering of the touched region and reading the report's cluster.
// The target: at 10,000 reports a report costs at most 2 ms and at most twice the cost at 1,000.
//
// Two workloads, both with a 5 cm length scale (30 cm local cells):
//  - ConstantDensity: the arena grows with the report count (100 reports per m^2), as in a large arena
//    being explored; the local neighbour sets stay the same size.
//  - FixedArena: a 2 m x 2 m arena (the paper's small arena), so the local sets grow with the count.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "contracts/task_tree/clustering.hpp"

namespace swarm::contracts::task_tree {
namespace {

constexpr int64_t kL = 2'500'000'000;

void run(benchmark::State& state, int64_t side_um) {
    const size_t n = static_cast<size_t>(state.range(0));
    GrfClustering c(*make_grf_params(kL));
    std::mt19937_64 rng(1);
    std::uniform_int_distribution<int64_t> u(0, side_um);
    for (size_t i = 0; i < n; ++i) {
        if (!c.insert({u(rng), u(rng)})) state.SkipWithError("insert failed");
    }
    size_t descents = 0;
    for (auto _ : state) {
        // Each iteration keeps its report, so the count drifts by at most 5 % (the iteration counts below).
        const Point p{u(rng), u(rng)};
        const auto id = c.insert(p);
        const auto var = c.grf().variance(p);
        const auto cl = c.cluster_of(*id);
        benchmark::DoNotOptimize(var);
        benchmark::DoNotOptimize(cl);
        descents += c.last_descents();
    }
    state.counters["descents_per_report"] =
        benchmark::Counter(static_cast<double>(descents) / static_cast<double>(state.iterations()));
}

void BM_ReportConstantDensity(benchmark::State& state) {
    // 100 reports per m^2: side = sqrt(n / 100) m.
    const double side_m = std::sqrt(static_cast<double>(state.range(0)) / 100.0);
    run(state, static_cast<int64_t>(side_m * 1e6));
}
BENCHMARK(BM_ReportConstantDensity)->Arg(100)->Iterations(5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReportConstantDensity)->Arg(1000)->Iterations(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReportConstantDensity)->Arg(10000)->Iterations(500)->Unit(benchmark::kMicrosecond);

void BM_ReportFixedArena(benchmark::State& state) { run(state, 2'000'000); }
BENCHMARK(BM_ReportFixedArena)->Arg(100)->Iterations(5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReportFixedArena)->Arg(1000)->Iterations(50)->Unit(benchmark::kMicrosecond);

void BM_VarianceQuery(benchmark::State& state) {
    const size_t n = static_cast<size_t>(state.range(0));
    const double side_m = std::sqrt(static_cast<double>(n) / 100.0);
    const int64_t side = static_cast<int64_t>(side_m * 1e6);
    LocalGrf g(*make_grf_params(kL));
    std::mt19937_64 rng(2);
    std::uniform_int_distribution<int64_t> u(0, side);
    for (size_t i = 0; i < n; ++i) (void)g.insert({u(rng), u(rng)});
    // Warm the cell cache once (it is rebuilt on replay, not per query), then time queries.
    for (size_t i = 0; i < 4 * n; ++i) (void)g.variance({u(rng), u(rng)});
    for (auto _ : state) benchmark::DoNotOptimize(g.variance({u(rng), u(rng)}));
}
BENCHMARK(BM_VarianceQuery)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace swarm::contracts::task_tree

BENCHMARK_MAIN();
