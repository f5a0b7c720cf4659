// World step alone: 1,000 robots with landmark sensing. Reports ticks per second (one tick = sense every robot +
// step every robot).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "simulator/scenario/scenario.hpp"
#include "simulator/world/world.hpp"

namespace swarm::sim {
namespace {

// 1,000 robots in a 20 m x 20 m arena (the small arena's density, 15 robots per 4 m^2, would need ~16 m; 20 m keeps
// placement easy), `landmarks` landmarks with the default visible / scrutable ranges.
World make_world(uint32_t robots, uint32_t landmarks) {
    Scenario s;
    s.arena.width_m = 20.0;
    s.arena.height_m = 20.0;
    s.robots.low_drift = robots * 2 / 3;
    s.robots.high_drift = robots - s.robots.low_drift;
    s.landmarks.count = landmarks;
    s.landmarks.min_separation_m = 0.5;
    auto cfg = make_world_config(s);
    if (!cfg) std::abort();
    auto w = World::create(std::move(*cfg));
    if (!w) std::abort();
    return std::move(*w);
}

void BM_WorldStep(benchmark::State& state) {
    const auto robots = static_cast<uint32_t>(state.range(0));
    const auto landmarks = static_cast<uint32_t>(state.range(1));
    World w = make_world(robots, landmarks);
    std::vector<SensorReading> readings;
    std::vector<Velocity> commands(robots);
    uint64_t seen = 0;
    for (auto _ : state) {
        w.sense_all(readings);
        for (uint32_t i = 0; i < robots; ++i) {
            // A trivial reactive controller so that sensing feeds back into motion.
            const SensorReading& r = readings[i];
            seen += r.landmarks.size();
            commands[i] = r.collided ? Velocity{0.0, 2.0} : Velocity{0.15, r.landmarks.empty() ? 0.3 : -0.3};
        }
        w.step(commands);
    }
    state.counters["ticks_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["robot_steps_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * robots, benchmark::Counter::kIsRate);
    state.counters["landmarks_seen_per_tick"] = static_cast<double>(seen) / static_cast<double>(state.iterations());
}

BENCHMARK(BM_WorldStep)
    ->Args({15, 3})
    ->Args({1000, 3})
    ->Args({1000, 100})
    ->Args({1000, 400})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace swarm::sim

BENCHMARK_MAIN();
