// Per-tick CPU time of the robot core (EKF-SLAM + FSM + navigation) for a robot that has seen 10 landmarks
// and holds 1,000 free-space reports in its navigation GRF. Issue 7 budget: <= 0.5 ms per tick.
//
// The "ctrl_cpu_us" counter is the thread CPU time spent inside RobotCore::tick only (the mini world's own
// simulation is excluded); the benchmark's CPU column includes the mini world as well.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <numbers>
#include <vector>

#include "mini_world.hpp"
#include "robots/controller/robot_core.hpp"
#include "robots/navigation/navigation_grf.hpp"

namespace swarm::robots {
namespace {

using testing::MiniWorld;
using testing::MiniWorldConfig;

double thread_cpu_us() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

/// Ten landmarks; `see_all` makes every one visible from anywhere (ten observations every tick).
MiniWorldConfig world(bool see_all) {
    MiniWorldConfig w;
    w.arena = {0.0, 0.0, 2.0, 2.0};
    for (int i = 0; i < 10; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 10.0;
        w.landmarks.push_back({1.0 + 0.7 * std::cos(a), 1.0 + 0.7 * std::sin(a)});
    }
    w.visible_range_m = see_all ? 3.0 : 0.3;
    w.noise = testing::low_drift_noise();
    return w;
}

/// Free-space reports spread over the arena.
std::vector<Point2> grf_points(uint64_t seed) {
    Rng rng(seed);
    std::vector<Point2> pts;
    for (int i = 0; i < 1000; ++i) pts.push_back({rng.uniform(0.0, 2.0), rng.uniform(0.0, 2.0)});
    return pts;
}

void run_core(benchmark::State& state, bool worst_case) {
    const MiniWorldConfig w = world(worst_case);
    MiniWorld sim(w, 1, {1.0, 1.0, 0.0});
    RobotCoreConfig cfg = testing::core_config_for(w, RobotKind::kLowDrift);
    cfg.ekf.miss_limit = 0;  // keep all ten landmarks
    if (worst_case) {
        // Free Space Exploration forever, replanning the GRF ascent every tick.
        cfg.fsm.bandit.epsilon = 0.0;
        cfg.fsm.scout_ticks = 0;
        cfg.fsm.task_timeout_ticks = UINT32_MAX;
        cfg.fsm.free_space_walk_ticks = UINT32_MAX;
        cfg.navigator.walk.replan_ticks = 1;
    }
    RobotCore core(cfg, 7, sim.truth(), Eigen::Matrix3d(Eigen::Vector3d(1e-4, 1e-4, 1e-3).asDiagonal()));
    if (worst_case) core.fsm().bandit().set_state(Task::kFreeSpace, 1.0, 1);

    const std::vector<Point2> pts = grf_points(3);
    ChainInput first;
    first.new_grf_points = pts;
    core.tick(sim.sensors(), first);
    // Drive around until the EKF has all ten landmarks (the spread world needs a tour of the ring).
    std::vector<Point2> tour;
    for (const Point2& l : w.landmarks) tour.push_back({1.0 + 0.85 * (l.x_m - 1.0), 1.0 + 0.85 * (l.y_m - 1.0)});
    Navigator guide({w.arena, {}, {}, 0.03, false}, 1);
    size_t leg = 0;
    for (int t = 0; t < 20000 && core.slam().landmark_count() < 10; ++t) {
        const TickResult r = core.tick(sim.sensors(), {});
        const Pose2 p = sim.truth();
        if (distance(p.position(), tour[leg % tour.size()]) < 0.05) ++leg;
        sim.step(guide.step({MotionMode::kGoTo, tour[leg % tour.size()]}, p, core.grf()).command);
        (void)r;
    }
    if (core.slam().landmark_count() != 10) {
        state.SkipWithError("the robot did not map ten landmarks");
        return;
    }

    // Reports are included on the next tick and rewarded, so the FSM cycles through all its states.
    testing::MiniChain chain(w.landmarks, 0.05);
    std::vector<double> tick_us;
    tick_us.reserve(static_cast<size_t>(state.max_iterations));
    uint64_t obs = 0;
    for (auto _ : state) {
        const SensorInput in = sim.sensors();
        const ChainInput chain_in = chain.next();
        obs += in.landmarks.size();
        const double t0 = thread_cpu_us();
        const TickResult r = core.tick(in, chain_in);
        tick_us.push_back(thread_cpu_us() - t0);
        benchmark::DoNotOptimize(r.command);
        chain.submit(r.report);
        sim.step(r.command);
    }
    const auto ticks = static_cast<double>(tick_us.size());
    double sum = 0.0;
    for (double t : tick_us) sum += t;
    std::sort(tick_us.begin(), tick_us.end());
    state.counters["ctrl_cpu_us"] = sum / ticks;
    state.counters["p99_tick_us"] = tick_us[static_cast<size_t>(0.99 * (ticks - 1))];
    state.counters["max_tick_us"] = tick_us.back();
    state.counters["ticks_over_500us"] =
        static_cast<double>(tick_us.end() - std::upper_bound(tick_us.begin(), tick_us.end(), 500.0));
    state.counters["reports"] = static_cast<double>(chain.history().size());
    state.counters["landmarks"] = static_cast<double>(core.slam().landmark_count());
    state.counters["grf_points"] = static_cast<double>(core.grf().size());
    state.counters["obs_per_tick"] = static_cast<double>(obs) / ticks;
}

void BM_RobotTickTypical(benchmark::State& state) {
    run_core(state, false);
}
void BM_RobotTickWorstCase(benchmark::State& state) {
    run_core(state, true);
}
BENCHMARK(BM_RobotTickTypical)->Iterations(20000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RobotTickWorstCase)->Iterations(20000)->Unit(benchmark::kMicrosecond);

// Components alone.
void BM_GrfSample1000(benchmark::State& state) {
    NavigationGrf grf;
    for (const Point2& p : grf_points(3)) grf.add_point(p);
    Rng rng(4);
    for (auto _ : state) {
        const GrfSample s = grf.sample({rng.uniform(0, 2), rng.uniform(0, 2)});
        benchmark::DoNotOptimize(s);
    }
}
BENCHMARK(BM_GrfSample1000)->Unit(benchmark::kMicrosecond);

void BM_EkfTenLandmarksTenObservations(benchmark::State& state) {
    EkfConfig cfg;
    EkfSlam ekf(cfg, {1.0, 1.0, 0.0}, Eigen::Matrix3d::Identity() * 1e-4);
    std::vector<LandmarkObservation> obs;
    for (int i = 0; i < 10; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 10.0;
        obs.push_back({0.7 * std::cos(a), 0.7 * std::sin(a)});
    }
    (void)ekf.update_landmarks(obs);
    for (auto _ : state) {
        (void)ekf.predict({0.0, 0.0, 0.1});
        (void)ekf.update_position({1.0, 1.0});
        auto r = ekf.update_landmarks(obs);
        benchmark::DoNotOptimize(r);
    }
    state.counters["landmarks"] = static_cast<double>(ekf.landmark_count());
}
BENCHMARK(BM_EkfTenLandmarksTenObservations)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace swarm::robots

BENCHMARK_MAIN();
