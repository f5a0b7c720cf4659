// robots/runtime: the scenario -> configuration mapping, the reward model feeding eq. (10), the W-MSR belief
// directory, key files and the output files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "robots/runtime/belief_board.hpp"
#include "robots/runtime/outputs.hpp"
#include "robots/runtime/reward_model.hpp"
#include "robots/runtime/runner.hpp"
#include "robots/runtime/setup.hpp"

namespace swarm::robots {
namespace {

namespace fs = std::filesystem;

/// The normalized scenario swarm-sim sends in Welcome for scenarios/tiny.json (swarm-sim --print-scenario).
std::string tiny_scenario() {
    std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/tests/robots/tiny_normalized_scenario.json");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

class ScratchDir {
  public:
    ScratchDir() {
        std::string t = (fs::temp_directory_path() / "swarm-robots-test-XXXXXX").string();
        if (mkdtemp(t.data()) != nullptr) path_ = t;
    }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }

  private:
    fs::path path_;
};

TEST(SetupTest, TheScenarioConfiguresNoiseRangesArenaAndController) {
    auto s = setup_from_scenario(tiny_scenario(), RobotKind::kHighDrift, 3);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->kind, RobotKind::kHighDrift);
    EXPECT_DOUBLE_EQ(s->noise.position_m, 0.1);
    EXPECT_DOUBLE_EQ(s->noise.landmark_scrutable_m, 0.1);
    EXPECT_DOUBLE_EQ(s->core.ekf.position_amplitude_m, 0.1);
    EXPECT_DOUBLE_EQ(s->core.fsm.scrutable_range_m, 0.1);
    EXPECT_DOUBLE_EQ(s->core.fsm.bandit.epsilon, 0.3);
    EXPECT_EQ(s->core.fsm.bandit.policy, TaskPolicy::kEpsilonGreedy);
    EXPECT_DOUBLE_EQ(s->core.navigator.arena.max_x_m, 1.0);
    EXPECT_FALSE(s->core.navigator.random_walk_only);
    EXPECT_GE(s->core.navigator.controller.max_speed_mps, 0.07);
    EXPECT_LE(s->core.navigator.controller.max_speed_mps, 0.18);
    EXPECT_TRUE(s->chain_enabled);
    EXPECT_EQ(s->tick_rate_hz, 10u);
    // tiny.json relocates confirmed landmarks: nothing is frozen.
    EXPECT_FALSE(s->core.freeze_confirmed_landmarks);
    auto ld = setup_from_scenario(tiny_scenario(), RobotKind::kLowDrift, 3);
    ASSERT_TRUE(ld);
    EXPECT_NEAR(ld->noise.position_m, 0.01, 1e-12);
    EXPECT_NEAR(ld->noise.landmark_scrutable_m, 0.005, 1e-12);
}

TEST(SetupTest, WmsrRandomWalkAndOverridesApply) {
    auto j = tiny_scenario();
    auto replace = [&](const std::string& from, const std::string& to) {
        const size_t at = j.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        j.replace(at, from.size(), to);
    };
    replace("\"enabled\": true", "\"enabled\": false");
    replace("\"navigation\": \"grf\"", "\"navigation\": \"random\"");
    replace("\"min_landmark_observations\": 5", "\"min_landmark_observations\": 40");
    ControllerOverrides o;
    o.max_resubmits = 5;
    o.report_timeout_ticks = 40;
    o.sensor_id_association = true;
    auto s = setup_from_scenario(j, RobotKind::kMalicious, 1, o);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_FALSE(s->chain_enabled);
    EXPECT_EQ(s->core.fsm.bandit.policy, TaskPolicy::kEqualProbability);
    EXPECT_TRUE(s->core.navigator.random_walk_only);
    EXPECT_EQ(s->core.fsm.max_resubmits, 5u);
    EXPECT_EQ(s->core.fsm.report_timeout_ticks, 40u);
    EXPECT_EQ(s->core.fsm.min_landmark_observations, 40u);
    EXPECT_EQ(s->core.ekf.association, AssociationMode::kSensorId);
    EXPECT_EQ(s->core.kind, RobotKind::kMalicious);
}

TEST(SetupTest, MalformedScenariosNameTheField) {
    auto a = setup_from_scenario("{}", RobotKind::kLowDrift, 1);
    ASSERT_FALSE(a);
    EXPECT_NE(a.error().message.find("robots"), std::string::npos);
    auto b = setup_from_scenario("not json", RobotKind::kLowDrift, 1);
    ASSERT_FALSE(b);
    std::string j = tiny_scenario();
    j.replace(j.find("\"navigation\": \"grf\""), 19, "\"navigation\": \"fly\"");
    auto c = setup_from_scenario(j, RobotKind::kLowDrift, 1);
    ASSERT_FALSE(c);
    EXPECT_NE(c.error().message.find("controller.navigation"), std::string::npos);
}

TEST(SetupTest, KindsFollowTheIdOrderOfTheScenario) {
    const std::string s = R"({"robots": {"low_drift": 2, "high_drift": 1, "malicious": 1}})";
    EXPECT_EQ(*kind_from_scenario(s, 0), RobotKind::kLowDrift);
    EXPECT_EQ(*kind_from_scenario(s, 1), RobotKind::kLowDrift);
    EXPECT_EQ(*kind_from_scenario(s, 2), RobotKind::kHighDrift);
    EXPECT_EQ(*kind_from_scenario(s, 3), RobotKind::kMalicious);
    EXPECT_FALSE(kind_from_scenario(s, 4));
    // Defaults: 10 low-drift, 5 high-drift.
    EXPECT_EQ(*kind_from_scenario("{}", 9), RobotKind::kLowDrift);
    EXPECT_EQ(*kind_from_scenario("{}", 10), RobotKind::kHighDrift);
    EXPECT_FALSE(kind_from_scenario("{}", 15));
}

CanonicalReward reward(uint64_t report, double amount, Task task, uint8_t status) {
    CanonicalReward r;
    r.report_id = report;
    r.amount = amount;
    r.chosen_task = task;
    r.report_status = status;
    return r;
}

TEST(RewardModelTest, SettledReportsNetRewardsAreTheArmsMean) {
    TaskBandit b;
    // Report 1 (landmark): deposit -25, then won +40 -> net 15. Report 2 (landmark): deposit only, pending.
    // Report 3 (free space): deposit -25, refunded +25 -> net 0. Report 4 (free space): lost, net -25.
    const std::vector<CanonicalReward> rs = {
        reward(1, -25, Task::kLandmark, 3), reward(2, -25, Task::kLandmark, 1), reward(1, 40, Task::kLandmark, 3),
        reward(3, -25, Task::kFreeSpace, 2), reward(3, 25, Task::kFreeSpace, 2), reward(4, -25, Task::kFreeSpace, 4),
    };
    rebuild_bandit(b, rs);
    EXPECT_DOUBLE_EQ(b.q(Task::kLandmark), 15.0);
    EXPECT_EQ(b.reward_count(Task::kLandmark), 1u);
    EXPECT_DOUBLE_EQ(b.q(Task::kFreeSpace), -12.5);
    EXPECT_EQ(b.reward_count(Task::kFreeSpace), 2u);
    // Equivalent to eq. (10) applied once per settled report.
    TaskBandit eq10;
    (void)eq10.observe_reward(Task::kFreeSpace, 0.0);
    (void)eq10.observe_reward(Task::kFreeSpace, -25.0);
    EXPECT_DOUBLE_EQ(eq10.q(Task::kFreeSpace), b.q(Task::kFreeSpace));
    // Report 2 settles as won: it joins its arm.
    std::vector<CanonicalReward> more = rs;
    more.push_back(reward(2, 45, Task::kLandmark, 3));
    for (auto& r : more) {
        if (r.report_id == 2) r.report_status = 3;
    }
    rebuild_bandit(b, more);
    EXPECT_DOUBLE_EQ(b.q(Task::kLandmark), 17.5);
    EXPECT_EQ(b.reward_count(Task::kLandmark), 2u);
    // A reorg that removed everything resets both arms.
    rebuild_bandit(b, {});
    EXPECT_DOUBLE_EQ(b.q(Task::kLandmark), 0.0);
    EXPECT_EQ(b.reward_count(Task::kFreeSpace), 0u);
}

TEST(RewardModelTest, AnArmKeepsItsInitialValueUntilItsFirstSettledReport) {
    BanditConfig optimistic;
    optimistic.initial_q = 20.0;
    TaskBandit b(optimistic);
    // A settled free-space report and a pending landmark report: only free space leaves the initial value.
    rebuild_bandit(b, {reward(1, 5, Task::kFreeSpace, 2), reward(2, -25, Task::kLandmark, 1)});
    EXPECT_DOUBLE_EQ(b.q(Task::kFreeSpace), 5.0);
    EXPECT_DOUBLE_EQ(b.q(Task::kLandmark), 20.0);
    EXPECT_EQ(b.reward_count(Task::kLandmark), 0u);
    // Epsilon 0: the untried arm's optimistic value wins every greedy choice.
    Rng rng(3);
    optimistic.epsilon = 0.0;
    TaskBandit greedy(optimistic);
    rebuild_bandit(greedy, {reward(1, 5, Task::kFreeSpace, 2)});
    for (int i = 0; i < 100; ++i) EXPECT_EQ(greedy.choose(rng), Task::kLandmark);
}

TEST(RewardModelTest, RewardsWithoutAnArmAreIgnored) {
    TaskBandit b;
    CanonicalReward r = reward(1, 100, Task::kLandmark, 3);
    r.chosen_task.reset();
    rebuild_bandit(b, {r});
    EXPECT_EQ(b.reward_count(Task::kLandmark) + b.reward_count(Task::kFreeSpace), 0u);
}

TEST(BeliefBoardTest, PeersReadTheOtherParityOfThePreviousExchange) {
    ScratchDir d;
    BeliefBoard a(d.path().string(), 0, 3), b(d.path().string(), 1, 3), c(d.path().string(), 2, 3);
    ASSERT_TRUE(a.publish({0, 4, {0.1, 0.2}, {{1.0, 1.5}, {0.25, 0.125}}}));
    ASSERT_TRUE(b.publish({1, 4, {0.3, 0.4}, {}}));
    // Exchange 5 is being written while exchange 4 is read: both parities coexist.
    ASSERT_TRUE(b.publish({1, 5, {9.0, 9.0}, {}}));
    const auto got = c.read(4);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].robot_id, 0u);
    EXPECT_DOUBLE_EQ(got[0].position.y_m, 0.2);
    ASSERT_EQ(got[0].landmarks.size(), 2u);
    EXPECT_DOUBLE_EQ(got[0].landmarks[1].y_m, 0.125);
    EXPECT_DOUBLE_EQ(got[1].position.x_m, 0.3);
    // Robot 0 has not written exchange 5; a robot never reads itself.
    const auto five = a.read(5);
    ASSERT_EQ(five.size(), 1u);
    EXPECT_EQ(five[0].robot_id, 1u);
    // Garbage files are skipped.
    std::ofstream(c.path_of(0, 6)) << "v1 0 6 nan";
    EXPECT_TRUE(c.read(6).empty());
}

TEST(KeyFileTest, ReadsJsonAndBareHexAndNamesTheProblem) {
    ScratchDir d;
    const std::string hex = "4c0883a69102937d6231471b5dbb6204fe5129617082792ae468d01a3f362318";
    std::ofstream(d.path() / "a.json") << "{\"privateKey\": \"0x" << hex << "\", \"address\": \"x\"}\n";
    std::ofstream(d.path() / "b.key") << hex << "\n";
    std::ofstream(d.path() / "c.key") << "0x1234\n";
    auto a = load_key_file((d.path() / "a.json").string());
    auto b = load_key_file((d.path() / "b.key").string());
    ASSERT_TRUE(a);
    ASSERT_TRUE(b);
    EXPECT_EQ(a->address(), b->address());
    auto c = load_key_file((d.path() / "c.key").string());
    ASSERT_FALSE(c);
    EXPECT_NE(c.error().message.find("64 hex digits"), std::string::npos);
    auto missing = load_key_file((d.path() / "nope").string());
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find("cannot open"), std::string::npos);
}

TEST(OutputsTest, WritesHeadersRowsAndSummary) {
    ScratchDir d;
    const std::string dir = (d.path() / "robot-0").string();
    auto o = RunOutputs::open(dir, true);
    ASSERT_TRUE(o) << o.error().message;
    ReportRequest r;
    r.request_id = 3;
    r.x_um = -12;
    r.y_um = 34;
    o->report(7, r, 2, Hash{});
    o->outcome(9, {3, ReportStatus::kIncluded, 11});
    CanonicalReward cr = reward(11, -0.25, Task::kLandmark, 1);
    cr.block_number = 5;
    o->reward(9, cr, 0.5, -1.0, "new");
    o->chain_event(10, "note", "a, b");
    o->wmsr(10, 1, {0.5, 0.5}, {0.25, 0.75}, 2);
    o->finish("{\"ok\": true}");
    auto lines = [&](const char* name) {
        std::ifstream in(dir + "/" + name);
        std::vector<std::string> out;
        std::string l;
        while (std::getline(in, l)) out.push_back(l);
        return out;
    };
    EXPECT_EQ(lines("reports.csv").at(1),
              "7,3,0,-12,34,landmark,landmark,2,0x0000000000000000000000000000000000000000000000000000000000000000");
    EXPECT_EQ(lines("outcomes.csv").at(1), "9,3,included,11");
    EXPECT_EQ(lines("rewards.csv").at(1), "9,5,0,11,1,landmark,-0.25,1,0.5,-1,new");
    EXPECT_EQ(lines("chain.csv").at(1), "10,note,a; b");
    EXPECT_EQ(lines("wmsr.csv").at(1), "10,1,0.5,0.5,0.25,0.75,2");
    EXPECT_EQ(lines("summary.json").at(0), "{\"ok\": true}");
    EXPECT_EQ(lines("ticks.csv").size(), 1u);  // the header
}

}  // namespace
}  // namespace swarm::robots
