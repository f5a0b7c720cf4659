#include "robots/behaviour/bandit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace swarm::robots {
namespace {

TEST(TaskBanditTest, QMatchesEquationTenStepByStep) {
    TaskBandit bandit;
    const std::vector<std::pair<Task, double>> rewards = {
        {Task::kLandmark, 10.0}, {Task::kFreeSpace, 2.0}, {Task::kLandmark, -4.0}, {Task::kLandmark, 7.5},
        {Task::kFreeSpace, 0.0}, {Task::kLandmark, 0.25}, {Task::kFreeSpace, 3.0}, {Task::kFreeSpace, -1.0},
    };
    double q[2] = {0.0, 0.0};
    uint64_t n[2] = {0, 0};
    for (const auto& [task, m] : rewards) {
        ASSERT_TRUE(bandit.observe_reward(task, m));
        const int a = task_index(task);
        ++n[a];
        q[a] = q[a] + 1.0 / static_cast<double>(n[a]) * (m - q[a]);  // eq. (10)
        EXPECT_DOUBLE_EQ(bandit.q(Task::kLandmark), q[0]);
        EXPECT_DOUBLE_EQ(bandit.q(Task::kFreeSpace), q[1]);
        EXPECT_EQ(bandit.reward_count(Task::kLandmark), n[0]);
        EXPECT_EQ(bandit.reward_count(Task::kFreeSpace), n[1]);
    }
    // With 1/num_t(a), Q(a) is the mean of a's rewards.
    EXPECT_NEAR(bandit.q(Task::kLandmark), (10.0 - 4.0 + 7.5 + 0.25) / 4, 1e-12);
    EXPECT_NEAR(bandit.q(Task::kFreeSpace), (2.0 + 0.0 + 3.0 - 1.0) / 4, 1e-12);
}

TEST(TaskBanditTest, FirstRewardReplacesTheInitialValue) {
    TaskBandit bandit({TaskPolicy::kEpsilonGreedy, 0.3, 5.0});
    EXPECT_EQ(bandit.q(Task::kLandmark), 5.0);
    ASSERT_TRUE(bandit.observe_reward(Task::kLandmark, -2.0));
    EXPECT_EQ(bandit.q(Task::kLandmark), -2.0);
    EXPECT_EQ(bandit.q(Task::kFreeSpace), 5.0);
}

TEST(TaskBanditTest, NonFiniteRewardsAreIgnored) {
    TaskBandit bandit;
    EXPECT_FALSE(bandit.observe_reward(Task::kLandmark, std::nan("")));
    EXPECT_FALSE(bandit.observe_reward(Task::kLandmark, INFINITY));
    EXPECT_EQ(bandit.reward_count(Task::kLandmark), 0u);
    EXPECT_EQ(bandit.q(Task::kLandmark), 0.0);
}

double landmark_share(TaskBandit& bandit, uint64_t seed, int n) {
    Rng rng(seed);
    int landmark = 0;
    for (int i = 0; i < n; ++i) landmark += bandit.choose(rng) == Task::kLandmark ? 1 : 0;
    return static_cast<double>(landmark) / n;
}

TEST(TaskBanditTest, GreedyWithoutExplorationAlwaysPicksTheBetterArm) {
    TaskBandit bandit({TaskPolicy::kEpsilonGreedy, 0.0, 0.0});
    ASSERT_TRUE(bandit.observe_reward(Task::kFreeSpace, 1.0));
    EXPECT_EQ(landmark_share(bandit, 1, 1000), 0.0);
    ASSERT_TRUE(bandit.observe_reward(Task::kLandmark, 3.0));
    EXPECT_EQ(landmark_share(bandit, 1, 1000), 1.0);
}

TEST(TaskBanditTest, EpsilonPointThreePicksTheWorseArmFifteenPercentOfTheTime) {
    TaskBandit bandit;  // epsilon = 0.3: explore 30%, half of which lands on the worse arm
    ASSERT_TRUE(bandit.observe_reward(Task::kLandmark, 1.0));
    EXPECT_NEAR(1.0 - landmark_share(bandit, 2, 40000), 0.15, 0.01);
}

TEST(TaskBanditTest, TiesAndTheEqualPolicyAreFairCoins) {
    TaskBandit tied;
    EXPECT_NEAR(landmark_share(tied, 3, 40000), 0.5, 0.01);
    TaskBandit equal({TaskPolicy::kEqualProbability, 0.3, 0.0});
    ASSERT_TRUE(equal.observe_reward(Task::kLandmark, 100.0));
    EXPECT_NEAR(landmark_share(equal, 4, 40000), 0.5, 0.01);
}

TEST(TaskBanditTest, ChoicesAreAFunctionOfTheSeed) {
    TaskBandit a, b;
    ASSERT_TRUE(a.observe_reward(Task::kFreeSpace, 1.0));
    ASSERT_TRUE(b.observe_reward(Task::kFreeSpace, 1.0));
    Rng ra(99), rb(99);
    for (int i = 0; i < 500; ++i) ASSERT_EQ(a.choose(ra), b.choose(rb));
}

TEST(TaskBanditTest, SetStateInheritsQValues) {
    TaskBandit bandit;
    bandit.set_state(Task::kLandmark, 4.0, 10);
    ASSERT_TRUE(bandit.observe_reward(Task::kLandmark, 15.0));
    EXPECT_DOUBLE_EQ(bandit.q(Task::kLandmark), 4.0 + (15.0 - 4.0) / 11.0);
    EXPECT_EQ(bandit.reward_count(Task::kLandmark), 11u);
}

TEST(ReportLedgerTest, RecordsOnceAndLooksUp) {
    ReportLedger ledger;
    EXPECT_TRUE(ledger.record(7, Task::kFreeSpace));
    EXPECT_FALSE(ledger.record(7, Task::kLandmark));
    EXPECT_EQ(ledger.task_of(7), Task::kFreeSpace);
    EXPECT_EQ(ledger.task_of(8), std::nullopt);
    EXPECT_EQ(ledger.size(), 1u);
}

}  // namespace
}  // namespace swarm::robots
