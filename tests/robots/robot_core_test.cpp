#include "robots/controller/robot_core.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>
#include <string>

#include "mini_world.hpp"

namespace swarm::robots {
namespace {

using testing::MiniChain;
using testing::MiniWorld;
using testing::MiniWorldConfig;

MiniWorldConfig small_arena(RobotKind kind) {
    MiniWorldConfig w;
    w.arena = {0.0, 0.0, 2.0, 2.0};
    w.landmarks = {{0.5, 0.6}, {1.5, 1.4}, {1.4, 0.4}};
    w.noise = kind == RobotKind::kHighDrift ? testing::high_drift_noise() : testing::low_drift_noise();
    return w;
}

struct RunResult {
    std::vector<ReportRequest> reports;
    std::string ticks_csv;
    std::string rewards_csv;
    const TaskBandit* bandit = nullptr;
};

/// Runs one robot in the mini world for `ticks` ticks. `configure` may change its config first; `after_tick` sees
/// each tick's result and the core right after it.
RunResult run_robot(RobotKind kind, uint64_t seed, int ticks, std::unique_ptr<RobotCore>& core,
                    const std::function<void(RobotCoreConfig&)>& configure = {},
                    const std::function<void(const TickResult&, const RobotCore&)>& after_tick = {}) {
    const MiniWorldConfig w = small_arena(kind);
    MiniWorld world(w, seed, {1.0, 1.0, 0.3});
    MiniChain chain(w.landmarks, 0.05);
    RobotCoreConfig cfg = testing::core_config_for(w, kind);
    if (configure) configure(cfg);
    core = std::make_unique<RobotCore>(cfg, seed, world.truth(),
                                       Eigen::Matrix3d(Eigen::Vector3d(1e-4, 1e-4, 1e-3).asDiagonal()));
    std::ostringstream ticks_csv, rewards_csv;
    write_tick_header(ticks_csv);
    write_reward_header(rewards_csv);
    for (int t = 0; t < ticks; ++t) {
        const ChainInput chain_in = chain.next();
        const TickResult r = core->tick(world.sensors(), chain_in, world.truth());
        EXPECT_FALSE(r.slam_error);
        if (after_tick) after_tick(r, *core);
        write_tick_row(ticks_csv, r.record);
        for (const RewardRecord& rr : r.rewards) write_reward_row(rewards_csv, rr);
        chain.submit(r.report);
        world.step(r.command);
    }
    RunResult out;
    out.reports = chain.history();
    out.ticks_csv = ticks_csv.str();
    out.rewards_csv = rewards_csv.str();
    out.bandit = &core->fsm().bandit();
    return out;
}

TEST(RobotCoreTest, LowDriftRobotReportsLandmarksAccuratelyAndFreeSpaceAwayFromThem) {
    std::unique_ptr<RobotCore> core;
    const RunResult r = run_robot(RobotKind::kLowDrift, 21, 8000, core);
    const auto landmarks = small_arena(RobotKind::kLowDrift).landmarks;
    int landmark_reports = 0, free_reports = 0;
    for (const ReportRequest& rep : r.reports) {
        const double d = testing::nearest_distance(testing::from_um(rep.x_um, rep.y_um), landmarks);
        if (rep.task == Task::kLandmark) {
            ++landmark_reports;
            EXPECT_LT(d, 0.02) << "landmark report " << rep.request_id;
        } else {
            ++free_reports;
            EXPECT_GT(d, 0.2) << "free-space report " << rep.request_id;
        }
    }
    EXPECT_GE(landmark_reports, 3);
    EXPECT_GE(free_reports, 3);
    // Its rewards trained both arms; landmark localization pays it more.
    EXPECT_GT(r.bandit->reward_count(Task::kLandmark), 0u);
    EXPECT_GT(r.bandit->reward_count(Task::kFreeSpace), 0u);
    EXPECT_GT(r.bandit->q(Task::kLandmark), r.bandit->q(Task::kFreeSpace));
}

TEST(RobotCoreTest, MaliciousRobotReportsAreAlwaysWrong) {
    std::unique_ptr<RobotCore> core;
    const RunResult r = run_robot(RobotKind::kMalicious, 22, 8000, core);
    const auto landmarks = small_arena(RobotKind::kMalicious).landmarks;
    int as_landmark = 0, as_free = 0;
    for (const ReportRequest& rep : r.reports) {
        EXPECT_NE(rep.task, rep.chosen_task);
        const double d = testing::nearest_distance(testing::from_um(rep.x_um, rep.y_um), landmarks);
        if (rep.task == Task::kLandmark) {
            ++as_landmark;  // claims a landmark where there is free space
            EXPECT_GT(d, 0.2) << "request " << rep.request_id;
        } else {
            ++as_free;  // claims free space at a landmark
            EXPECT_LT(d, 0.02) << "request " << rep.request_id;
        }
    }
    EXPECT_GE(as_landmark, 3);
    EXPECT_GE(as_free, 3);
}

TEST(RobotCoreTest, SameSeedGivesByteIdenticalMetrics) {
    std::unique_ptr<RobotCore> a, b, c;
    const RunResult ra = run_robot(RobotKind::kHighDrift, 5, 1500, a);
    const RunResult rb = run_robot(RobotKind::kHighDrift, 5, 1500, b);
    const RunResult rc = run_robot(RobotKind::kHighDrift, 6, 1500, c);
    EXPECT_EQ(ra.ticks_csv, rb.ticks_csv);
    EXPECT_EQ(ra.rewards_csv, rb.rewards_csv);
    EXPECT_NE(ra.ticks_csv, rc.ticks_csv);
    EXPECT_EQ(std::count(ra.ticks_csv.begin(), ra.ticks_csv.end(), '\n'), 1501);
}

TEST(RobotCoreTest, PoseErrorStaysWithinTheSensorNoise) {
    const MiniWorldConfig w = small_arena(RobotKind::kHighDrift);
    MiniWorld world(w, 9, {1.0, 1.0, 0.0});
    MiniChain chain(w.landmarks, 0.05);
    RobotCore core(testing::core_config_for(w, RobotKind::kHighDrift), 9, world.truth(),
                   Eigen::Matrix3d(Eigen::Vector3d(1e-4, 1e-4, 1e-3).asDiagonal()));
    double sum = 0.0;
    for (int t = 0; t < 3000; ++t) {
        const TickResult r = core.tick(world.sensors(), chain.next(), world.truth());
        ASSERT_TRUE(std::isfinite(r.record.pose_error_m));
        sum += r.record.pose_error_m;
        chain.submit(r.report);
        world.step(r.command);
    }
    // The position sensor alone has a per-axis standard deviation of 0.10 / sqrt(3) = 0.058 m (a mean
    // position error of about 0.072 m); fused with odometry the estimate must do much better.
    EXPECT_LT(sum / 3000, 0.03);
}

TEST(RobotCoreTest, ChainPointsFeedTheGrfAndConfirmedLandmarksAreFrozen) {
    const MiniWorldConfig w = small_arena(RobotKind::kLowDrift);
    RobotCoreConfig cfg = testing::core_config_for(w, RobotKind::kLowDrift);
    cfg.freeze_confirmed_landmarks = true;
    RobotCore core(cfg, 3, {0.45, 0.6, 0.0}, Eigen::Matrix3d(Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal()));
    const LandmarkObservation obs[] = {{0.05, 0.0}};  // the landmark at (0.5, 0.6)
    SensorInput s;
    s.odometry = {0.0, 0.0, 0.1};
    s.landmarks = obs;
    const Point2 points[] = {{1.0, 1.0}, {1.2, 1.0}};
    ChainInput c;
    c.new_grf_points = points;
    core.tick(s, c);
    EXPECT_EQ(core.grf().size(), 2u);
    ASSERT_EQ(core.slam().landmark_count(), 1u);
    EXPECT_FALSE(core.slam().landmarks()[0].fixed);
    const Point2 consensus[] = {{0.51, 0.6}};
    ChainInput confirmed;
    confirmed.consensus = consensus;
    core.tick(s, confirmed);
    ASSERT_EQ(core.slam().landmark_count(), 1u);
    EXPECT_TRUE(core.slam().landmarks()[0].fixed);
    EXPECT_NEAR(core.slam().landmarks()[0].position.x_m, 0.51, 1e-3);
}

TEST(RobotCoreTest, KnownLandmarksEnterTheGrfOnce) {
    const MiniWorldConfig w = small_arena(RobotKind::kLowDrift);
    RobotCoreConfig cfg = testing::core_config_for(w, RobotKind::kLowDrift);
    RobotCore core(cfg, 3, {0.45, 0.6, 0.0}, Eigen::Matrix3d(Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal()));
    const LandmarkObservation obs[] = {{0.05, 0.0}};
    SensorInput s;
    s.odometry = {0.0, 0.0, 0.1};
    s.landmarks = obs;
    const ProposalView proposals[] = {{4, {1.5, 1.5}, true}, {5, {0.3, 1.7}, false}};
    ChainInput c;
    c.proposals = proposals;
    core.tick(s, c);
    EXPECT_EQ(core.grf().size(), 1u);  // the landmark proposal; free-space proposals come as report points
    for (uint32_t i = 1; i < cfg.fsm.min_landmark_observations + 3; ++i) core.tick(s, c);
    ASSERT_EQ(core.slam().landmark_count(), 1u);
    EXPECT_EQ(core.grf().size(), 2u);  // and the mapped landmark, once it had enough updates
    EXPECT_NEAR(core.grf().points()[1].x_m, 0.5, 0.01);
    cfg.grf_known_landmarks = false;
    RobotCore plain(cfg, 3, {0.45, 0.6, 0.0}, Eigen::Matrix3d(Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal()));
    for (uint32_t i = 0; i < cfg.fsm.min_landmark_observations + 3; ++i) plain.tick(s, c);
    EXPECT_EQ(plain.grf().size(), 0u);
}

TEST(RobotCoreTest, ALandmarkUnseenForTheMapMemoryIsForgottenAndEstimatedAfresh) {
    const MiniWorldConfig w = small_arena(RobotKind::kLowDrift);
    RobotCoreConfig cfg = testing::core_config_for(w, RobotKind::kLowDrift);
    cfg.ekf.miss_limit = 0;  // only the memory rule removes landmarks here
    cfg.landmark_memory_ticks = 5;
    RobotCore core(cfg, 3, {0.45, 0.6, 0.0}, Eigen::Matrix3d(Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal()));
    const LandmarkObservation obs[] = {{0.05, 0.0}};
    SensorInput seen;
    seen.odometry = {0.0, 0.0, 0.1};
    seen.landmarks = obs;
    SensorInput blind = seen;
    blind.landmarks = {};
    for (int i = 0; i < 3; ++i) core.tick(seen, {});
    ASSERT_EQ(core.slam().landmark_count(), 1u);
    const uint32_t first_id = core.slam().landmarks()[0].id;
    for (int i = 0; i < 4; ++i) core.tick(blind, {});
    EXPECT_EQ(core.slam().landmark_count(), 1u);  // 4 ticks unseen: kept
    core.tick(blind, {});
    EXPECT_EQ(core.slam().landmark_count(), 0u);  // 5: forgotten
    core.tick(seen, {});
    ASSERT_EQ(core.slam().landmark_count(), 1u);
    EXPECT_NE(core.slam().landmarks()[0].id, first_id);
    EXPECT_EQ(core.slam().landmarks()[0].observations, 1u);
    // Memory 0 keeps it.
    cfg.landmark_memory_ticks = 0;
    RobotCore keeper(cfg, 3, {0.45, 0.6, 0.0}, Eigen::Matrix3d(Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal()));
    keeper.tick(seen, {});
    for (int i = 0; i < 50; ++i) keeper.tick(blind, {});
    EXPECT_EQ(keeper.slam().landmark_count(), 1u);
}

/// Runs one robot in the mini world and counts its landmark reports whose EKF landmark is still in the map right
/// after the report (kept) or no longer is (dropped).
std::pair<int, int> reported_landmarks_kept_and_dropped(bool fresh) {
    int kept = 0, dropped = 0;
    std::unique_ptr<RobotCore> core;
    run_robot(
        RobotKind::kLowDrift, 5, 3000, core, [&](RobotCoreConfig& c) { c.fresh_landmark_reports = fresh; },
        [&](const TickResult& r, const RobotCore& c) {
            if (!r.fsm.reported_landmark) return;
            EXPECT_TRUE(r.report && r.report->task == Task::kLandmark);
            const auto map = c.slam().landmarks();
            const bool in_map = std::any_of(map.begin(), map.end(), [&](const LandmarkEstimate& l) {
                return l.id == *r.fsm.reported_landmark;
            });
            ++(in_map ? kept : dropped);
        });
    return {kept, dropped};
}

TEST(RobotCoreTest, FreshLandmarkReportsDropTheReportedLandmarkFromTheMap) {
    const auto [kept_fresh, dropped_fresh] = reported_landmarks_kept_and_dropped(true);
    EXPECT_EQ(kept_fresh, 0);
    EXPECT_GE(dropped_fresh, 3);
    const auto [kept, dropped] = reported_landmarks_kept_and_dropped(false);
    EXPECT_GE(kept, 3);
    EXPECT_EQ(dropped, 0);
}

TEST(RobotCoreTest, RefusedSensorInputIsReportedAndTheTickStillRuns) {
    const MiniWorldConfig w = small_arena(RobotKind::kLowDrift);
    RobotCore core(testing::core_config_for(w, RobotKind::kLowDrift), 1, {1.0, 1.0, 0.0},
                   Eigen::Matrix3d::Identity() * 1e-4);
    SensorInput s;
    s.odometry = {std::nan(""), 0.0, 0.1};
    const TickResult r = core.tick(s, {});
    ASSERT_TRUE(r.slam_error);
    EXPECT_EQ(*r.slam_error, SlamError::kNonFiniteInput);
    EXPECT_TRUE(std::isfinite(r.command.v_mps));
    EXPECT_TRUE(std::isnan(r.record.pose_error_m));  // no ground truth given
    EXPECT_EQ(core.ticks(), 1u);
}

}  // namespace
}  // namespace swarm::robots
