#include "robots/behaviour/task_fsm.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace swarm::robots {
namespace {

FsmConfig test_config() {
    FsmConfig c;
    c.bandit.epsilon = 0.0;  // deterministic task choice: the arm with the larger Q
    c.scout_ticks = 2;
    c.free_space_walk_ticks = 3;
    c.task_timeout_ticks = 20;
    c.max_resubmits = 1;
    c.min_landmark_observations = 2;
    c.scrutable_range_m = 0.1;
    c.free_space_clearance_m = 0.3;
    c.proposal_arrival_radius_m = 0.05;
    return c;
}

/// One tick's world as the FSM sees it.
struct Scene {
    Pose2 pose{1.0, 1.0, 0.0};
    double sigma = 0.0;
    std::vector<LandmarkView> landmarks;
    std::vector<ProposalView> proposals;
    std::vector<Point2> consensus;
    std::vector<ReportOutcome> outcomes;
    std::vector<RewardEvent> rewards;

    [[nodiscard]] FsmInput input() const {
        FsmInput in;
        in.pose = pose;
        in.position_sigma_m = sigma;
        in.landmarks = landmarks;
        in.proposals = proposals;
        in.consensus = consensus;
        in.outcomes = outcomes;
        in.rewards = rewards;
        return in;
    }
};

/// An FSM that always picks `preferred` (epsilon 0, Q(preferred) = 1 > Q(other) = 0).
TaskFsm make_fsm(Task preferred, FsmConfig config = test_config(), uint64_t seed = 1) {
    TaskFsm fsm(config, seed);
    fsm.bandit().set_state(preferred, 1.0, 1);
    return fsm;
}

/// Steps with `scene` until the FSM leaves Scout; returns that tick's output.
FsmOutput leave_scout(TaskFsm& fsm, const Scene& scene) {
    for (int i = 0; i < 100; ++i) {
        FsmOutput out = fsm.step(scene.input());
        if (out.state != FsmState::kScout) return out;
    }
    ADD_FAILURE() << "never left scout";
    return {};
}

LandmarkView visible_landmark(uint32_t id, Point2 p, uint32_t observations = 5) {
    return {id, p, 0.001, observations, true};
}

// ---- Scout ---------------------------------------------------------------------------------------------

TEST(TaskFsmTest, ScoutRandomWalksForScoutTicksThenChoosesLandmarkLocalization) {
    TaskFsm fsm = make_fsm(Task::kLandmark);
    Scene scene;
    for (int i = 0; i < 2; ++i) {
        const FsmOutput out = fsm.step(scene.input());
        EXPECT_EQ(out.state, FsmState::kScout);
        EXPECT_EQ(out.motion.mode, MotionMode::kRandomWalk);
        EXPECT_FALSE(out.report);
    }
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.state, FsmState::kLandmarkLocalization);
    EXPECT_EQ(out.task, Task::kLandmark);
}

TEST(TaskFsmTest, ScoutChoosesFreeSpaceExplorationWhenItsQIsHigher) {
    TaskFsm fsm = make_fsm(Task::kFreeSpace);
    const FsmOutput out = leave_scout(fsm, Scene{});
    EXPECT_EQ(out.state, FsmState::kFreeSpaceExploration);
    EXPECT_EQ(out.task, Task::kFreeSpace);
}

// ---- Landmark Localization -------------------------------------------------------------------------------

TEST(TaskFsmTest, LocalizationDrivesToAVisibleLandmark) {
    TaskFsm fsm = make_fsm(Task::kLandmark);
    Scene scene;
    leave_scout(fsm, scene);
    scene.landmarks = {visible_landmark(3, {1.25, 1.0})};
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.state, FsmState::kLandmarkLocalization);
    EXPECT_EQ(out.motion.mode, MotionMode::kGoTo);
    EXPECT_EQ(out.motion.goal.x_m, 1.25);
    EXPECT_FALSE(out.report);
}

TEST(TaskFsmTest, LocalizationReportsTheLandmarkOnceInsideTheScrutableRange) {
    TaskFsm fsm = make_fsm(Task::kLandmark);
    Scene scene;
    leave_scout(fsm, scene);
    scene.landmarks = {visible_landmark(3, {1.05, 1.02})};
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.state, FsmState::kReport);
    ASSERT_TRUE(out.report);
    EXPECT_EQ(out.report->task, Task::kLandmark);
    EXPECT_EQ(out.report->chosen_task, Task::kLandmark);
    EXPECT_EQ(out.report->x_um, 1050000);
    EXPECT_EQ(out.report->y_um, 1020000);
    EXPECT_EQ(out.report->attempt, 0u);
    EXPECT_EQ(fsm.reports_sent(), 1u);
}

TEST(TaskFsmTest, LocalizationWaitsForRangeObservationsVisibilityAndConfidence) {
    Scene scene;
    // Outside the scrutable range.
    {
        TaskFsm fsm = make_fsm(Task::kLandmark);
        leave_scout(fsm, scene);
        scene.landmarks = {visible_landmark(3, {1.11, 1.0})};
        EXPECT_FALSE(fsm.step(scene.input()).report);
    }
    // Too few EKF updates.
    {
        TaskFsm fsm = make_fsm(Task::kLandmark);
        leave_scout(fsm, scene);
        scene.landmarks = {visible_landmark(3, {1.05, 1.0}, 1)};
        EXPECT_FALSE(fsm.step(scene.input()).report);
    }
    // Not seen this tick (still driven to).
    {
        TaskFsm fsm = make_fsm(Task::kLandmark);
        leave_scout(fsm, scene);
        scene.landmarks = {visible_landmark(3, {1.2, 1.0})};
        fsm.step(scene.input());
        scene.landmarks = {{3, {1.05, 1.0}, 0.001, 5, false}};
        const FsmOutput out = fsm.step(scene.input());
        EXPECT_FALSE(out.report);
        EXPECT_EQ(out.motion.mode, MotionMode::kGoTo);
    }
    // Inside by the mean but not with two sigmas of relative uncertainty.
    {
        FsmConfig c = test_config();
        c.report_confidence_sigmas = 2.0;
        TaskFsm fsm = make_fsm(Task::kLandmark, c);
        leave_scout(fsm, scene);
        scene.landmarks = {visible_landmark(3, {1.05, 1.0})};
        scene.sigma = 0.03;
        EXPECT_FALSE(fsm.step(scene.input()).report);  // 0.05 + 2 * 0.03 > 0.1
        scene.sigma = 0.01;
        EXPECT_TRUE(fsm.step(scene.input()).report);  // 0.05 + 2 * 0.01 <= 0.1
    }
}

TEST(TaskFsmTest, LocalizationIgnoresLandmarksInTheConsensusSetOrAlreadyReported) {
    FsmConfig c = test_config();
    c.own_report_memory_ticks = 3000;
    TaskFsm fsm = make_fsm(Task::kLandmark, c);
    Scene scene;
    leave_scout(fsm, scene);
    scene.landmarks = {visible_landmark(3, {1.05, 1.0})};
    scene.consensus = {{1.06, 1.0}};
    FsmOutput out = fsm.step(scene.input());
    EXPECT_FALSE(out.report);
    EXPECT_EQ(out.motion.mode, MotionMode::kGrfAscent);

    // Report it once, get it included, come back: the same landmark is not reported again.
    scene.consensus.clear();
    out = fsm.step(scene.input());
    ASSERT_TRUE(out.report);
    scene.outcomes = {{out.report->request_id, ReportStatus::kIncluded, 100}};
    EXPECT_EQ(fsm.step(scene.input()).state, FsmState::kScout);
    scene.outcomes.clear();
    leave_scout(fsm, scene);
    for (int i = 0; i < 5; ++i) EXPECT_FALSE(fsm.step(scene.input()).report);
}

TEST(TaskFsmTest, LocalizationNavigatesToTheNearestOpenLandmarkProposal) {
    TaskFsm fsm = make_fsm(Task::kLandmark);
    Scene scene;
    leave_scout(fsm, scene);
    scene.proposals = {{1, {1.3, 1.0}, false}, {2, {1.8, 1.0}, true}, {3, {0.5, 1.0}, true}};
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.motion.mode, MotionMode::kGoTo);
    EXPECT_EQ(out.motion.goal.x_m, 0.5);  // proposal 1 is free space, 3 is nearer than 2
}

TEST(TaskFsmTest, ArrivingAtAProposalWithoutALandmarkVotesItDownOnce) {
    TaskFsm fsm = make_fsm(Task::kLandmark);
    Scene scene;
    leave_scout(fsm, scene);
    scene.proposals = {{2, {1.8, 1.0}, true}, {3, {0.5, 1.0}, true}};
    scene.pose = {0.52, 1.0, 0.0};
    FsmOutput out = fsm.step(scene.input());
    // A free-space report at the proposal's centre, made for the landmark-localization arm.
    ASSERT_TRUE(out.report);
    EXPECT_EQ(out.report->task, Task::kFreeSpace);
    EXPECT_EQ(out.report->chosen_task, Task::kLandmark);
    EXPECT_EQ(out.report->x_um, 500000);
    EXPECT_EQ(out.report->y_um, 1000000);
    EXPECT_EQ(out.state, FsmState::kReport);
    scene.outcomes = {{out.report->request_id, ReportStatus::kIncluded, 7}};
    EXPECT_EQ(fsm.step(scene.input()).state, FsmState::kScout);
    scene.outcomes.clear();
    leave_scout(fsm, scene);
    out = fsm.step(scene.input());
    EXPECT_FALSE(out.report);
    EXPECT_EQ(out.motion.mode, MotionMode::kGoTo);
    EXPECT_EQ(out.motion.goal.x_m, 1.8);  // 3 is not revisited
}

TEST(TaskFsmTest, AProposalStillOpenAfterTheRevisitIntervalIsVotedOnAgain) {
    FsmConfig config = test_config();
    config.proposal_revisit_ticks = 30;
    config.task_timeout_ticks = 1000;
    TaskFsm fsm = make_fsm(Task::kLandmark, config);
    Scene scene;
    leave_scout(fsm, scene);
    scene.proposals = {{3, {0.5, 1.0}, true}};
    scene.pose = {0.52, 1.0, 0.0};
    FsmOutput out = fsm.step(scene.input());
    ASSERT_TRUE(out.report);
    const uint64_t voted_at = fsm.tick();
    scene.outcomes = {{out.report->request_id, ReportStatus::kIncluded, 7}};
    fsm.step(scene.input());
    scene.outcomes.clear();
    leave_scout(fsm, scene);
    // Within the interval the proposal is not a target: the robot searches the GRF.
    while (fsm.tick() < voted_at + 29) {
        out = fsm.step(scene.input());
        EXPECT_FALSE(out.report);
        EXPECT_EQ(out.motion.mode, MotionMode::kGrfAscent);
    }
    // Then it votes again.
    bool voted = false;
    for (int i = 0; i < 3 && !voted; ++i) voted = fsm.step(scene.input()).report.has_value();
    EXPECT_TRUE(voted);
}

TEST(TaskFsmTest, WithEveryProposalSlotTakenALandmarkAwayFromThemIsNotReported) {
    FsmConfig config = test_config();
    config.max_open_proposals = 2;
    TaskFsm fsm = make_fsm(Task::kLandmark, config);
    Scene scene;
    leave_scout(fsm, scene);
    scene.landmarks = {visible_landmark(3, {1.05, 1.0})};
    scene.proposals = {{2, {1.8, 1.0}, true}, {3, {0.5, 1.0}, true}};
    // Two open proposals, neither at the landmark: a report would open a third and be rejected. The robot
    // heads for the oldest proposal (id 2), not the nearer one.
    FsmOutput out = fsm.step(scene.input());
    EXPECT_FALSE(out.report);
    EXPECT_EQ(out.motion.mode, MotionMode::kGoTo);
    EXPECT_EQ(out.motion.goal.x_m, 1.8);
    // A proposal at the landmark: the report joins it and is sent.
    scene.proposals = {{2, {1.8, 1.0}, true}, {4, {1.06, 1.0}, true}};
    out = fsm.step(scene.input());
    ASSERT_TRUE(out.report);
    EXPECT_EQ(out.report->task, Task::kLandmark);
    // A free slot: reported as well.
    TaskFsm other = make_fsm(Task::kLandmark, config);
    Scene one = scene;
    one.proposals = {{2, {1.8, 1.0}, true}};
    leave_scout(other, one);
    EXPECT_TRUE(other.step(one.input()).report.has_value());
}

TEST(TaskFsmTest, ArrivingAtAProposalNextToAMappedLandmarkDoesNotVote) {
    TaskFsm fsm = make_fsm(Task::kLandmark);
    Scene scene;
    leave_scout(fsm, scene);
    // The landmark 12 cm from the proposal is in the consensus set (so not localized again), the proposal is
    // outside the consensus exclusion radius: the robot goes there, sees a landmark near it and does not vote.
    scene.landmarks = {visible_landmark(4, {0.62, 1.0})};
    scene.consensus = {{0.62, 1.0}};
    scene.proposals = {{2, {1.8, 1.0}, true}, {3, {0.5, 1.0}, true}};
    scene.pose = {0.52, 1.0, 0.0};
    FsmOutput out = fsm.step(scene.input());
    EXPECT_FALSE(out.report);
    EXPECT_EQ(out.state, FsmState::kLandmarkLocalization);
    EXPECT_EQ(out.motion.mode, MotionMode::kGrfAscent);
    out = fsm.step(scene.input());
    EXPECT_EQ(out.motion.mode, MotionMode::kGoTo);
    EXPECT_EQ(out.motion.goal.x_m, 1.8);
}

/// Localizes the landmark at (1.05, 1.0) once: the report, its inclusion, back to Scout, and into the task again.
void report_landmark_once(TaskFsm& fsm, Scene& scene) {
    leave_scout(fsm, scene);
    scene.landmarks = {visible_landmark(3, {1.05, 1.0})};
    const FsmOutput out = fsm.step(scene.input());
    ASSERT_TRUE(out.report);
    scene.outcomes = {{out.report->request_id, ReportStatus::kIncluded, 100}};
    EXPECT_EQ(fsm.step(scene.input()).state, FsmState::kScout);
    scene.outcomes.clear();
    leave_scout(fsm, scene);
}

TEST(TaskFsmTest, AnOwnReportIsForgottenOnceItsLandmarkIsConfirmed) {
    FsmConfig c = test_config();
    c.own_report_memory_ticks = 3000;
    TaskFsm fsm = make_fsm(Task::kLandmark, c);
    Scene scene;
    ASSERT_NO_FATAL_FAILURE(report_landmark_once(fsm, scene));
    EXPECT_FALSE(fsm.step(scene.input()).report);  // remembered: not reported again
    // Confirmed (in the consensus set for a while), then removed from it: localized again.
    scene.consensus = {{1.051, 1.0}};
    EXPECT_FALSE(fsm.step(scene.input()).report);
    scene.consensus.clear();
    EXPECT_TRUE(fsm.step(scene.input()).report);
}

TEST(TaskFsmTest, WithoutOwnReportMemoryALandmarkIsReportedAgainAfterItsReport) {
    TaskFsm fsm = make_fsm(Task::kLandmark);  // the default: own_report_memory_ticks = 0
    Scene scene;
    ASSERT_NO_FATAL_FAILURE(report_landmark_once(fsm, scene));
    EXPECT_TRUE(fsm.step(scene.input()).report);
}

TEST(TaskFsmTest, LocalizationWithNothingToGoToSearchesTheGrf) {
    TaskFsm fsm = make_fsm(Task::kLandmark);
    Scene scene;
    leave_scout(fsm, scene);
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.state, FsmState::kLandmarkLocalization);
    EXPECT_EQ(out.motion.mode, MotionMode::kGrfAscent);
}

TEST(TaskFsmTest, LocalizationTimesOutBackToScout) {
    TaskFsm fsm = make_fsm(Task::kLandmark);
    Scene scene;
    leave_scout(fsm, scene);
    for (int i = 0; i < 20; ++i) ASSERT_EQ(fsm.step(scene.input()).state, FsmState::kLandmarkLocalization);
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.state, FsmState::kScout);
    EXPECT_FALSE(out.report);
}

// ---- Free Space Exploration ------------------------------------------------------------------------------

TEST(TaskFsmTest, ExplorationWalksTheGrfThenReportsItsPosition) {
    TaskFsm fsm = make_fsm(Task::kFreeSpace);
    Scene scene;
    scene.pose = {0.4, 1.6, 1.0};
    leave_scout(fsm, scene);
    for (int i = 0; i < 3; ++i) {
        const FsmOutput out = fsm.step(scene.input());
        EXPECT_EQ(out.state, FsmState::kFreeSpaceExploration);
        EXPECT_EQ(out.motion.mode, MotionMode::kGrfAscent);
        EXPECT_FALSE(out.report);
    }
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.state, FsmState::kReport);
    ASSERT_TRUE(out.report);
    EXPECT_EQ(out.report->task, Task::kFreeSpace);
    EXPECT_EQ(out.report->x_um, 400000);
    EXPECT_EQ(out.report->y_um, 1600000);
}

TEST(TaskFsmTest, ExplorationDoesNotReportNearAKnownLandmark) {
    Scene base;
    base.pose = {1.0, 1.0, 0.0};
    const Scene near_map = [&] {
        Scene s = base;
        s.landmarks = {{1, {1.2, 1.0}, 0.01, 5, false}};
        return s;
    }();
    const Scene near_consensus = [&] {
        Scene s = base;
        s.consensus = {{1.0, 1.25}};
        return s;
    }();
    const Scene near_proposal = [&] {
        Scene s = base;
        s.proposals = {{4, {0.8, 1.0}, true}};
        return s;
    }();
    for (const Scene* s : {&near_map, &near_consensus, &near_proposal}) {
        TaskFsm fsm = make_fsm(Task::kFreeSpace);
        leave_scout(fsm, *s);
        for (int i = 0; i < 10; ++i) EXPECT_FALSE(fsm.step(s->input()).report);
    }
    // A free-space proposal nearby does not count as a landmark.
    Scene free_proposal = base;
    free_proposal.proposals = {{4, {0.8, 1.0}, false}};
    TaskFsm fsm = make_fsm(Task::kFreeSpace);
    leave_scout(fsm, free_proposal);
    bool reported = false;
    for (int i = 0; i < 10 && !reported; ++i) reported = fsm.step(free_proposal.input()).report.has_value();
    EXPECT_TRUE(reported);
}

TEST(TaskFsmTest, ExplorationDrivesOutOfALandmarksClearance) {
    FsmConfig config = test_config();
    config.arena = Arena{0.0, 0.0, 2.0, 2.0};
    struct Case {
        Pose2 pose;
        Point2 landmark;
    };
    // In the open the robot backs straight away; next to a wall it leaves along the wall instead.
    for (const Case& c : {Case{{1.0, 1.0, 0.0}, {1.1, 1.0}}, Case{{0.15, 1.0, 0.0}, {0.3, 1.0}}}) {
        TaskFsm fsm = make_fsm(Task::kFreeSpace, config);
        Scene scene;
        scene.pose = c.pose;
        scene.landmarks = {{1, c.landmark, 0.01, 5, true}};
        leave_scout(fsm, scene);
        const FsmOutput out = fsm.step(scene.input());
        EXPECT_EQ(out.state, FsmState::kFreeSpaceExploration);
        ASSERT_EQ(out.motion.mode, MotionMode::kGoTo);
        EXPECT_GE(distance(out.motion.goal, c.landmark), config.free_space_clearance_m);
        EXPECT_TRUE(config.arena.contains(out.motion.goal, config.free_space_escape_wall_margin_m));
        EXPECT_FALSE(out.report);
    }
    // Out of the clearance it climbs the GRF again.
    TaskFsm fsm = make_fsm(Task::kFreeSpace, config);
    Scene far;
    far.landmarks = {{1, {1.5, 1.0}, 0.01, 5, true}};
    leave_scout(fsm, far);
    EXPECT_EQ(fsm.step(far.input()).motion.mode, MotionMode::kGrfAscent);
}

TEST(TaskFsmTest, ExplorationTimesOutBackToScout) {
    TaskFsm fsm = make_fsm(Task::kFreeSpace);
    Scene scene;
    leave_scout(fsm, scene);
    scene.consensus = {{1.0, 1.0}};  // never far enough
    for (int i = 0; i < 20; ++i) ASSERT_EQ(fsm.step(scene.input()).state, FsmState::kFreeSpaceExploration);
    EXPECT_EQ(fsm.step(scene.input()).state, FsmState::kScout);
}

// ---- Report --------------------------------------------------------------------------------------------

/// An FSM in Report with its request.
std::pair<TaskFsm, ReportRequest> in_report(Task task, FsmConfig config = test_config()) {
    TaskFsm fsm = make_fsm(task, config);
    Scene scene;
    scene.pose = {0.4, 0.4, 0.0};
    leave_scout(fsm, scene);
    if (task == Task::kLandmark) scene.landmarks = {visible_landmark(9, {0.45, 0.4})};
    for (int i = 0; i < 10; ++i) {
        FsmOutput out = fsm.step(scene.input());
        if (out.report) return {std::move(fsm), *out.report};
    }
    ADD_FAILURE() << "no report";
    return {std::move(fsm), {}};
}

TEST(TaskFsmTest, ReportRandomWalksWhileTheTransactionIsPending) {
    auto [fsm, req] = in_report(Task::kFreeSpace);
    Scene scene;
    for (int i = 0; i < 50; ++i) {
        const FsmOutput out = fsm.step(scene.input());
        EXPECT_EQ(out.state, FsmState::kReport);
        EXPECT_EQ(out.motion.mode, MotionMode::kRandomWalk);
        EXPECT_FALSE(out.report);
    }
}

TEST(TaskFsmTest, ReportIncludedGoesBackToScoutAndItsRewardsTrainTheArm) {
    auto [fsm, req] = in_report(Task::kFreeSpace);
    Scene scene;
    scene.outcomes = {{req.request_id, ReportStatus::kIncluded, 555}};
    scene.rewards = {{555, 8.0}};
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.state, FsmState::kScout);
    EXPECT_EQ(out.rewards_applied, 1u);
    EXPECT_EQ(fsm.task_of_report(555), Task::kFreeSpace);
    // Q(free) was 1 with count 1 (make_fsm): (1 + 8) / 2.
    EXPECT_DOUBLE_EQ(fsm.bandit().q(Task::kFreeSpace), 4.5);
    // Later rewards for the same report, in any state, keep training it; unknown ids are ignored.
    scene.outcomes.clear();
    scene.rewards = {{555, -2.0}, {999, 100.0}};
    const FsmOutput later = fsm.step(scene.input());
    EXPECT_EQ(later.rewards_applied, 1u);
    EXPECT_EQ(later.rewards_unattributed, 1u);
    EXPECT_DOUBLE_EQ(fsm.bandit().q(Task::kFreeSpace), 4.5 + (-2.0 - 4.5) / 3);
    EXPECT_EQ(fsm.bandit().reward_count(Task::kLandmark), 0u);
}

TEST(TaskFsmTest, ReportDroppedIsResubmittedWithANewRequestId) {
    auto [fsm, req] = in_report(Task::kLandmark);
    Scene scene;
    scene.outcomes = {{req.request_id, ReportStatus::kDropped, 0}};
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.state, FsmState::kReport);
    ASSERT_TRUE(out.report);
    EXPECT_NE(out.report->request_id, req.request_id);
    EXPECT_EQ(out.report->attempt, 1u);
    EXPECT_EQ(out.report->x_um, req.x_um);
    EXPECT_EQ(out.report->y_um, req.y_um);
    EXPECT_EQ(out.report->task, req.task);
    EXPECT_EQ(fsm.reports_sent(), 2u);
    // An outcome for the old request again changes nothing.
    const FsmOutput again = fsm.step(scene.input());
    EXPECT_EQ(again.state, FsmState::kReport);
    EXPECT_FALSE(again.report);
}

TEST(TaskFsmTest, ReportGivesUpAfterMaxResubmits) {
    auto [fsm, req] = in_report(Task::kLandmark);  // max_resubmits = 1
    Scene scene;
    scene.outcomes = {{req.request_id, ReportStatus::kDropped, 0}};
    const FsmOutput retry = fsm.step(scene.input());
    ASSERT_TRUE(retry.report);
    scene.outcomes = {{retry.report->request_id, ReportStatus::kDropped, 0}};
    const FsmOutput out = fsm.step(scene.input());
    EXPECT_EQ(out.state, FsmState::kScout);
    EXPECT_FALSE(out.report);
}

TEST(TaskFsmTest, ReportTimeoutActsAsADropButALateInclusionStillCounts) {
    FsmConfig c = test_config();
    c.report_timeout_ticks = 5;
    c.max_resubmits = 0;
    auto [fsm, req] = in_report(Task::kFreeSpace, c);
    Scene scene;
    for (int i = 0; i < 5; ++i) ASSERT_EQ(fsm.step(scene.input()).state, FsmState::kReport);
    EXPECT_EQ(fsm.step(scene.input()).state, FsmState::kScout);
    scene.outcomes = {{req.request_id, ReportStatus::kIncluded, 42}};
    scene.rewards = {{42, 3.0}};
    EXPECT_EQ(fsm.step(scene.input()).rewards_applied, 1u);
    EXPECT_EQ(fsm.task_of_report(42), Task::kFreeSpace);
}

TEST(TaskFsmTest, ReportTimeoutResubmitsWhenAllowed) {
    FsmConfig c = test_config();
    c.report_timeout_ticks = 3;
    auto [fsm, req] = in_report(Task::kFreeSpace, c);
    Scene scene;
    for (int i = 0; i < 3; ++i) ASSERT_FALSE(fsm.step(scene.input()).report);
    const FsmOutput out = fsm.step(scene.input());
    ASSERT_TRUE(out.report);
    EXPECT_EQ(out.report->attempt, 1u);
    EXPECT_EQ(out.state, FsmState::kReport);
}

// ---- Malicious ------------------------------------------------------------------------------------------

TEST(TaskFsmTest, MaliciousRobotReportsLandmarksAsFreeSpaceAndFreeSpaceAsLandmarks) {
    FsmConfig c = test_config();
    c.misreport = true;
    {
        auto [fsm, req] = in_report(Task::kLandmark, c);
        EXPECT_EQ(req.chosen_task, Task::kLandmark);
        EXPECT_EQ(req.task, Task::kFreeSpace);
        EXPECT_EQ(req.x_um, 450000);  // at the landmark
    }
    {
        auto [fsm, req] = in_report(Task::kFreeSpace, c);
        EXPECT_EQ(req.chosen_task, Task::kFreeSpace);
        EXPECT_EQ(req.task, Task::kLandmark);
        EXPECT_EQ(req.x_um, 400000);  // in free space
    }
}

TEST(TaskFsmTest, MaliciousRobotNeverSendsAReportWithItsTrueTask) {
    FsmConfig c = test_config();
    c.misreport = true;
    c.bandit.epsilon = 0.5;
    c.max_resubmits = 3;
    TaskFsm fsm(c, 77);
    Rng world(78);
    int reports = 0;
    uint64_t next_report_id = 1;
    std::vector<ReportOutcome> pending;
    for (int tick = 0; tick < 5000; ++tick) {
        Scene scene;
        scene.pose = {world.uniform(0.1, 1.9), world.uniform(0.1, 1.9), 0.0};
        if (world.bernoulli(0.5)) {
            scene.landmarks = {visible_landmark(1, {scene.pose.x_m + world.uniform(-0.12, 0.12), scene.pose.y_m})};
        }
        scene.outcomes = pending;
        pending.clear();
        const FsmOutput out = fsm.step(scene.input());
        if (out.report) {
            ++reports;
            EXPECT_NE(out.report->task, out.report->chosen_task);
            const bool drop = world.bernoulli(0.3);
            pending.push_back(
                {out.report->request_id, drop ? ReportStatus::kDropped : ReportStatus::kIncluded, next_report_id++});
        }
    }
    EXPECT_GT(reports, 50);
}

TEST(TaskFsmTest, SameSeedSameDecisions) {
    FsmConfig c = test_config();
    c.bandit.epsilon = 0.3;
    TaskFsm a(c, 5), b(c, 5);
    Scene scene;
    for (int i = 0; i < 2000; ++i) {
        scene.pose.x_m = 0.2 + 0.0007 * i;
        const FsmOutput oa = a.step(scene.input());
        const FsmOutput ob = b.step(scene.input());
        ASSERT_EQ(oa.state, ob.state);
        ASSERT_EQ(oa.task, ob.task);
        ASSERT_EQ(oa.report.has_value(), ob.report.has_value());
        if (oa.report) {
            scene.outcomes = {{oa.report->request_id, ReportStatus::kIncluded, static_cast<uint64_t>(i)}};
            scene.rewards = {{static_cast<uint64_t>(i), (i % 3) * 1.0}};
        } else {
            scene.outcomes.clear();
            scene.rewards.clear();
        }
    }
    EXPECT_EQ(a.bandit().q(Task::kLandmark), b.bandit().q(Task::kLandmark));
    EXPECT_GT(a.reports_sent(), 10u);
}

TEST(TaskFsmTest, StateNames) {
    EXPECT_EQ(to_string(FsmState::kScout), "scout");
    EXPECT_EQ(to_string(FsmState::kLandmarkLocalization), "landmark_localization");
    EXPECT_EQ(to_string(FsmState::kFreeSpaceExploration), "free_space_exploration");
    EXPECT_EQ(to_string(FsmState::kReport), "report");
}

}  // namespace
}  // namespace swarm::robots
