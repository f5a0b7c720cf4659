// The task-tree contract through transactions: hand-computed cases for every branch of eqs. (2), (3), (4)
// and (6), the 2/3 supermajority at exactly the threshold, the open-proposal cap, a zero-balance robot, bad
// input, mode M, the small-arena removal rule, params(), a scripted malicious robot and determinism. Token
// conservation is checked by the harness after every transaction.
#include "contracts/task_tree/task_tree.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "tests/contracts/task_tree/harness.hpp"
#include "vm/abi/json/abi_json.hpp"

namespace swarm::contracts::task_tree {
namespace {

using testing::Harness;
using testing::Submission;
using testing::to_ld;
using vm::native::Int256;

const uint256 kE = uint256{1'000'000'000'000'000'000u};
constexpr long double kEld = 1e18L;
constexpr long double kNoise = 1.0L / 1024.0L;

std::vector<uint256> equal_balances(size_t n, uint64_t tokens = 100) {
    return std::vector<uint256>(n, uint256{tokens} * kE);
}

long double reward_of(const Submission& s, uint64_t id) {
    long double sum = 0;
    for (const auto& e : s.rewards)
        if (e.report == id) sum += to_ld(e.amount);
    return sum;
}
bool has_reward(const Submission& s, uint64_t id) {
    for (const auto& e : s.rewards)
        if (e.report == id) return true;
    return false;
}

void expect_near_rel(long double got, long double want, const char* what) {
    const long double tol = 1e-9L * std::max(std::fabs(want), 1.0L);
    EXPECT_LE(std::fabs(got - want), tol)
        << what << ": got " << static_cast<double>(got) << " want " << static_cast<double>(want);
}

constexpr Point kP{500'000, 500'000};
constexpr Point kQ{1'500'000, 1'500'000};

TEST(TaskTreeTest, SupermajorityAtExactlyTwoThirdsConfirmsAndPaysEquationsTwoAndFour) {
    // T = 300: deposits of 25 each; 3 * 4 * 50 = 600 = 2 * 300: exactly 2/3 q_r T.
    TaskTreeParams p;
    p.swarm_size = 3;
    Harness h(p, equal_balances(3));
    const auto& r = h.robots();
    const Submission a = h.submit(r[0], kP.x_um, kP.y_um, kTaskLandmark);
    ASSERT_TRUE(a.ok) << a.reason;
    expect_near_rel(reward_of(a, 0), -25 * kEld, "deposit taken");
    EXPECT_TRUE(a.confirmed.empty());
    EXPECT_EQ(h.proposals().size(), 1u);
    const Submission b = h.submit(r[1], kP.x_um, kP.y_um, kTaskLandmark);
    ASSERT_TRUE(b.ok) << b.reason;
    ASSERT_EQ(b.confirmed.size(), 1u);
    EXPECT_EQ(b.confirmed[0].second, kP);
    // eq. 2: m0 = w (no losers); eq. 4: both at the centre, I_L = 300 / 15 = 20 split 1 : 1.
    expect_near_rel(reward_of(b, 0), 35 * kEld, "report 0");
    expect_near_rel(reward_of(b, 1), -25 * kEld + 35 * kEld, "report 1");
    expect_near_rel(to_ld(h.token_balance(r[0])), 110 * kEld, "balance 0");
    expect_near_rel(to_ld(h.supply()), 320 * kEld, "supply");
    EXPECT_EQ(h.report(0).status, kStatusWon);
    EXPECT_EQ(h.report(0).deposit, uint256{});
    const auto g = h.consensus_set();
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].second, kP);
    EXPECT_TRUE(h.proposals().empty());
}

TEST(TaskTreeTest, OneUnitBelowTwoThirdsStaysUnverified) {
    TaskTreeParams p;
    p.swarm_size = 3;
    std::vector<uint256> b = equal_balances(3);
    b[2] += uint256{1};  // T = 300e18 + 1: 3 * 4 * 50e18 < 2 * T
    Harness h(p, b);
    ASSERT_TRUE(h.submit(h.robots()[0], kP.x_um, kP.y_um, kTaskLandmark).ok);
    const Submission s = h.submit(h.robots()[1], kP.x_um, kP.y_um, kTaskLandmark);
    ASSERT_TRUE(s.ok);
    EXPECT_TRUE(s.confirmed.empty());
    EXPECT_EQ(h.report(0).status, kStatusPending);
    ASSERT_EQ(h.proposals().size(), 1u);
    EXPECT_EQ(h.proposals()[0].deposit, uint256{50} * kE);
}

TEST(TaskTreeTest, FreeSpaceInALandmarkFreeClusterIsRefundedAtOnceWithEquationSix) {
    TaskTreeParams p;
    p.swarm_size = 3;
    Harness h(p, equal_balances(3));
    const Submission s = h.submit(h.robots()[0], kQ.x_um, kQ.y_um, kTaskFreeSpace);
    ASSERT_TRUE(s.ok) << s.reason;
    // eq. 3 second branch: m0 = w = 25; eq. 6: the first point of O_F removes 1 / (1 + noise) of the
    // variance; I_E = 3 / (2 * 3) * 20 = 10.
    const long double varred = 1.0L / (1.0L + kNoise);
    expect_near_rel(reward_of(s, 0), 10 * kEld * varred, "net reward (deposit -25 then +25 + task)");
    EXPECT_EQ(s.rewards.size(), 2u);
    EXPECT_EQ(h.report(0).status, kStatusRefunded);
    EXPECT_EQ(h.report(0).deposit, uint256{});
    EXPECT_TRUE(h.proposals().empty());
}

TEST(TaskTreeTest, FreeSpaceCoalitionWinsAndShares) {
    // T = 400: threshold W >= 66.7. L = {A} 25 vs E = {B, C} 50: C_E wins, shares A's 25.
    TaskTreeParams p;
    p.swarm_size = 4;
    Harness h(p, equal_balances(4));
    const auto& r = h.robots();
    ASSERT_TRUE(h.submit(r[0], kP.x_um, kP.y_um, kTaskLandmark).ok);
    const Submission b = h.submit(r[1], kP.x_um, kP.y_um, kTaskFreeSpace);
    ASSERT_TRUE(b.ok);
    EXPECT_EQ(h.report(1).status, kStatusPending) << "a cluster with a landmark report is not refunded";
    const Submission c = h.submit(r[2], kP.x_um, kP.y_um, kTaskFreeSpace);
    ASSERT_TRUE(c.ok) << c.reason;
    EXPECT_TRUE(c.confirmed.empty());
    // I_E = 3 / (2 * 4) * 400 / 15 = 10. B came first to O_F (reduction 1 / (1 + n)); C duplicates B
    // (reduction n / ((1 + n)(2 + n))).
    const long double n = kNoise;
    const long double red_b = 1.0L / (1.0L + n), red_c = n / ((1.0L + n) * (2.0L + n));
    expect_near_rel(reward_of(c, 1), 37.5L * kEld + 10 * kEld * red_b, "B: eq. 3 first branch + eq. 6");
    expect_near_rel(reward_of(c, 2), -25 * kEld + 37.5L * kEld + 10 * kEld * red_c, "C");
    EXPECT_TRUE(has_reward(c, 0)) << "the losing landmark report's deposit changed";
    expect_near_rel(reward_of(c, 0), 0, "A: eq. 2 otherwise, eq. 4 m0 <= 0");
    expect_near_rel(to_ld(h.token_balance(r[0])), 75 * kEld, "A lost its deposit");
    EXPECT_EQ(h.report(0).status, kStatusLost);
    EXPECT_EQ(h.report(1).status, kStatusWon);
}

TEST(TaskTreeTest, LandmarkCoalitionWinsAndFreeSpaceDepositIsLost) {
    TaskTreeParams p;
    p.swarm_size = 4;
    Harness h(p, equal_balances(4));
    const auto& r = h.robots();
    ASSERT_TRUE(h.submit(r[0], kP.x_um, kP.y_um, kTaskLandmark).ok);
    ASSERT_TRUE(h.submit(r[1], kP.x_um, kP.y_um, kTaskFreeSpace).ok);
    const Submission c = h.submit(r[2], kP.x_um, kP.y_um, kTaskLandmark);
    ASSERT_TRUE(c.ok);
    ASSERT_EQ(c.confirmed.size(), 1u);
    // L = {A, C} 50 vs E = {B} 25: share 12.5 each; eq. 4: I_L = 400 / 15 split 1 : 1.
    const long double il = 400.0L / 15.0L * kEld;
    expect_near_rel(reward_of(c, 0), 37.5L * kEld + il / 2, "A");
    expect_near_rel(reward_of(c, 2), -25 * kEld + 37.5L * kEld + il / 2, "C");
    expect_near_rel(reward_of(c, 1), 0, "B: eq. 3 last branch (deposit lost)");
    EXPECT_TRUE(has_reward(c, 1));
    EXPECT_EQ(h.report(1).status, kStatusLost);
}

TEST(TaskTreeTest, RefundedFreeSpaceReportThatLosesIsPenalisedQrOfAllAssets) {
    TaskTreeParams p;
    p.swarm_size = 4;
    Harness h(p, equal_balances(4));
    const auto& r = h.robots();
    const Submission a = h.submit(r[0], kP.x_um, kP.y_um, kTaskFreeSpace);
    ASSERT_TRUE(a.ok);
    EXPECT_EQ(h.report(0).status, kStatusRefunded);
    const long double il = 400.0L / 15.0L * kEld, ie = 3.0L / 8.0L * il;
    const long double wallet_a = 100 * kEld + ie / (1.0L + kNoise);
    expect_near_rel(to_ld(h.token_balance(r[0])), wallet_a, "A after its refund");
    const long double supply = to_ld(h.supply());
    // Threshold 2/3 * 1/4 * T = T / 6 = 68.3: three landmark reports (75) verify.
    ASSERT_TRUE(h.submit(r[1], kP.x_um, kP.y_um, kTaskLandmark).ok);
    ASSERT_TRUE(h.submit(r[2], kP.x_um, kP.y_um, kTaskLandmark).ok);
    EXPECT_LT(75 * kEld, supply / 6 + 25 * kEld);
    const Submission d = h.submit(r[3], kP.x_um, kP.y_um, kTaskLandmark);
    ASSERT_TRUE(d.ok);
    ASSERT_EQ(d.confirmed.size(), 1u);
    // eq. 3 third branch: -q_r AllAssets(A) = -(wallet + deposits) / 4, deposits 0.
    expect_near_rel(reward_of(d, 0), -wallet_a / 4, "A penalised");
    expect_near_rel(to_ld(h.token_balance(r[0])), wallet_a * 3 / 4, "A's wallet");
    expect_near_rel(reward_of(d, 1), 25 * kEld + il / 3, "B: eq. 2 + eq. 4");
    EXPECT_EQ(h.report(0).status, kStatusLost);
}

TEST(TaskTreeTest, EquationFourSplitsByDistanceToTheDepositWeightedCentre) {
    TaskTreeParams p;
    p.swarm_size = 4;
    Harness h(p, equal_balances(4));
    const auto& r = h.robots();
    ASSERT_TRUE(h.submit(r[0], kP.x_um, kP.y_um, kTaskLandmark).ok);
    ASSERT_TRUE(h.submit(r[1], kP.x_um + 10'000, kP.y_um, kTaskLandmark).ok);
    EXPECT_EQ(h.cluster_of(kNodeRoot, 0), (std::vector<uint64_t>{0, 1}));
    const Submission c = h.submit(r[2], kP.x_um + 20'000, kP.y_um, kTaskLandmark);
    ASSERT_TRUE(c.ok);
    ASSERT_EQ(c.confirmed.size(), 1u) << "the three reports must form one verified cluster";
    EXPECT_EQ(c.confirmed[0].second, (Point{kP.x_um + 10'000, kP.y_um}));
    // d = 1 cm / 10 cm = 0.1 for the outer two: weights 0.9 : 1 : 0.9.
    const long double il = 400.0L / 15.0L * kEld;
    expect_near_rel(reward_of(c, 0), 25 * kEld + il * 0.9L / 2.8L, "outer");
    expect_near_rel(reward_of(c, 1), 25 * kEld + il * 1.0L / 2.8L, "centre");
}

TEST(TaskTreeTest, EquationFourWithDistancePenaltyWithholdsPartOfAFarReportsPayout) {
    TaskTreeParams p;
    p.swarm_size = 4;
    p.distance_scale_um = 10'000;
    p.distance_penalty = true;
    Harness h(p, equal_balances(4));
    const auto& r = h.robots();
    const long double supply0 = to_ld(h.supply());
    ASSERT_TRUE(h.submit(r[0], kP.x_um, kP.y_um, kTaskLandmark).ok);
    ASSERT_TRUE(h.submit(r[1], kP.x_um + 4'000, kP.y_um, kTaskLandmark).ok);
    const Submission c = h.submit(r[2], kP.x_um + 20'000, kP.y_um, kTaskLandmark);
    ASSERT_TRUE(c.ok);
    ASSERT_EQ(c.confirmed.size(), 1u) << "the three reports must form one verified cluster";
    // Centre 8 mm: d = 0.8, 0.4 and 1.2, so (1 - d) = 0.2, 0.6 and -0.2. The positive terms share I_L
    // (0.2 : 0.6 of 0.8); the far report loses I_L 0.2 / 0.8 of its m0 = 25, which leaves the supply.
    EXPECT_EQ(c.confirmed[0].second, (Point{kP.x_um + 8'000, kP.y_um}));
    const long double il = 400.0L / 15.0L * kEld;
    expect_near_rel(reward_of(c, 0), 25 * kEld + il * 0.25L, "near the centre");
    expect_near_rel(reward_of(c, 1), 25 * kEld + il * 0.75L, "nearest the centre");
    expect_near_rel(reward_of(c, 2), -25 * kEld + 25 * kEld - il * 0.25L, "far: deposit, then m0 less the penalty");
    expect_near_rel(to_ld(h.supply()), supply0 + il - il * 0.25L, "minted I_L, withheld the penalty");
    h.check_conservation();
}

TEST(TaskTreeTest, AtMostFloorOneOverQrOpenProposals) {
    TaskTreeParams p;
    p.swarm_size = 6;
    Harness h(p, equal_balances(6));
    const auto& r = h.robots();
    for (int i = 0; i < 4; ++i) {
        const Submission s = h.submit(r[i], 300'000 + i * 1'000'000, 300'000, kTaskLandmark);
        ASSERT_TRUE(s.ok) << i << ": " << s.reason;
    }
    EXPECT_EQ(h.proposals().size(), 4u);
    const Submission fifth = h.submit(r[4], 300'000, 3'000'000, kTaskLandmark);
    EXPECT_FALSE(fifth.ok);
    EXPECT_EQ(fifth.reason, "TaskTree: too many open proposals");
    EXPECT_EQ(h.report_count(), 4u);
    // Joining an open proposal is fine; so is a free-space report refunded at once.
    EXPECT_TRUE(h.submit(r[4], 300'000, 300'000, kTaskLandmark).ok);
    EXPECT_TRUE(h.submit(r[5], 300'000, 3'000'000, kTaskFreeSpace).ok);
    EXPECT_EQ(h.proposals().size(), 4u);
    // The node views: N0 has the four proposals and the free-space cluster; N1 the four landmark places.
    std::tuple<std::vector<uint256>, std::vector<Int256>, std::vector<Int256>, std::vector<uint256>,
               std::vector<uint256>>
        n0, n1;
    ASSERT_TRUE(vm::native::abi_decode(*h.call(vm::native::abi_encode_call("clusters(uint8)", kNodeRoot)), n0));
    ASSERT_TRUE(vm::native::abi_decode(*h.call(vm::native::abi_encode_call("clusters(uint8)", kNodeLandmark)), n1));
    EXPECT_EQ(std::get<0>(n0), (std::vector<uint256>{uint256{0}, uint256{1}, uint256{2}, uint256{3}, uint256{5}}));
    EXPECT_EQ(std::get<3>(n0)[0], uint256{2});
    EXPECT_EQ(std::get<4>(n0)[0], uint256{50} * kE);
    EXPECT_EQ(std::get<4>(n0)[4], uint256{});
    EXPECT_EQ(std::get<0>(n1).size(), 4u);
    EXPECT_EQ(h.cluster_of(kNodeLandmark, 4), (std::vector<uint64_t>{0, 4}));
    EXPECT_TRUE(h.cluster_of(kNodeLandmark, 5).empty());
}

TEST(TaskTreeTest, ARobotWithNothingToDepositIsRefused) {
    TaskTreeParams p;
    p.swarm_size = 3;
    Harness h(p, {uint256{100} * kE, uint256{}, uint256{3}});
    const Submission zero = h.submit(h.robots()[1], kP.x_um, kP.y_um, kTaskLandmark);
    EXPECT_FALSE(zero.ok);
    EXPECT_EQ(zero.reason, "TaskTree: nothing to deposit (zero token balance)");
    const Submission dust = h.submit(h.robots()[2], kP.x_um, kP.y_um, kTaskFreeSpace);
    EXPECT_FALSE(dust.ok);
    EXPECT_EQ(dust.reason, "TaskTree: nothing to deposit (zero token balance)");
    EXPECT_EQ(h.report_count(), 0u);
    h.check_conservation();
}

TEST(TaskTreeTest, BadInputRevertsWithAReason) {
    TaskTreeParams p;
    Harness h(p, equal_balances(2));
    EXPECT_EQ(h.submit(h.robots()[0], 0, 0, 0).reason, "TaskTree: task must be 1 (landmark) or 2 (free space)");
    EXPECT_EQ(h.submit(h.robots()[0], 0, 0, 3).reason, "TaskTree: task must be 1 (landmark) or 2 (free space)");
    EXPECT_EQ(h.submit(h.robots()[0], int64_t{1} << 41, 0, 1).reason, "TaskTree: coordinate out of range");
    const Submission junk = h.submit_raw(h.robots()[0], bytes{0x12, 0x34});
    EXPECT_FALSE(junk.ok);
    std::string reason;
    EXPECT_FALSE(h.call(vm::native::abi_encode_call("getReport(uint256)", uint256{7}), &reason));
    EXPECT_EQ(reason, "TaskTree: unknown report");
    EXPECT_FALSE(h.call(vm::native::abi_encode_call("clusters(uint8)", uint8_t{3}), &reason));
    EXPECT_EQ(reason, "TaskTree: node must be 0, 1 or 2");
    EXPECT_EQ(h.report_count(), 0u);
}

TEST(TaskTreeTest, ModeMPaysTheMissionRewardOnly) {
    TaskTreeParams p;
    p.swarm_size = 3;
    p.mode = Mode::m;
    Harness h(p, equal_balances(3));
    const auto& r = h.robots();
    const Submission f = h.submit(r[2], kQ.x_um, kQ.y_um, kTaskFreeSpace);
    ASSERT_TRUE(f.ok);
    expect_near_rel(reward_of(f, 0), 0, "refund only, no eq. 6 term");
    ASSERT_TRUE(h.submit(r[0], kP.x_um, kP.y_um, kTaskLandmark).ok);
    const Submission b = h.submit(r[1], kP.x_um, kP.y_um, kTaskLandmark);
    ASSERT_EQ(b.confirmed.size(), 1u);
    expect_near_rel(reward_of(b, 1), 25 * kEld, "deposit back, no eq. 4 term");
    expect_near_rel(reward_of(b, 2), 0, "deposit taken and given back");
    expect_near_rel(to_ld(h.supply()), 300 * kEld, "no inflation in mode M");
}

TEST(TaskTreeTest, ConfirmedLandmarkLeavesTheConsensusSetAfterTheDelay) {
    TaskTreeParams p;
    p.swarm_size = 3;
    p.removal_delay_blocks = 5;
    Harness h(p, equal_balances(3));
    const auto& r = h.robots();
    ASSERT_TRUE(h.submit(r[0], kP.x_um, kP.y_um, kTaskLandmark).ok);
    ASSERT_EQ(h.submit(r[1], kP.x_um, kP.y_um, kTaskLandmark).confirmed.size(), 1u);
    h.next_block(4);
    EXPECT_EQ(h.consensus_set().size(), 1u);
    h.next_block(1);
    EXPECT_TRUE(h.consensus_set().empty());
    const Submission s = h.submit(r[2], kQ.x_um, kQ.y_um, kTaskFreeSpace);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(s.removed, (std::vector<uint64_t>{0}));
}

TEST(TaskTreeTest, ParamsViewAndGenesisValidation) {
    TaskTreeParams p;
    p.swarm_size = 7;
    p.removal_delay_blocks = 9;
    Harness h(p, equal_balances(7));
    auto out = h.call(vm::native::abi_encode_call("params()"));
    ASSERT_TRUE(out);
    std::tuple<uint8_t, Address, uint64_t, uint64_t, uint64_t, uint256, uint256, uint64_t, uint64_t, int64_t, int64_t,
               int64_t, uint8_t, int64_t, int64_t, uint32_t, uint32_t, int64_t, uint64_t>
        t;
    ASSERT_TRUE(vm::native::abi_decode(*out, t));
    EXPECT_EQ(std::get<1>(t), default_token_address());
    EXPECT_EQ(std::get<2>(t), 7u);
    EXPECT_EQ(std::get<3>(t), 1u);
    EXPECT_EQ(std::get<4>(t), 4u);
    EXPECT_EQ(std::get<5>(t), uint256{700} * kE);
    EXPECT_EQ(std::get<6>(t), uint256{700} * kE / uint256{15});
    EXPECT_EQ(std::get<18>(t), 9u);
    TaskTreeParams bad;
    bad.q_r_num = 0;
    EXPECT_EQ(genesis_storage(bad).error(), TaskTreeError::invalid_quota);
    bad = {};
    bad.swarm_size = 0;
    EXPECT_EQ(genesis_storage(bad).error(), TaskTreeError::invalid_swarm_size);
    bad = {};
    bad.token = Address{};
    EXPECT_EQ(genesis_storage(bad).error(), TaskTreeError::zero_token);
    bad = {};
    bad.root_length_scale_um = 0;
    EXPECT_EQ(genesis_storage(bad).error(), TaskTreeError::invalid_length_scale);
}

/// Honest robots tell the truth about the three landmarks and verify open proposals; robot 0 always lies
/// (free space at landmarks, landmarks in free space, and the opposite of the truth at every proposal).
TEST(TaskTreeTest, AMaliciousRobotIsDrainedWithinAHundredReportsWhileHonestRobotsGain) {
    TaskTreeParams p;
    p.swarm_size = 8;
    const size_t n = 8;
    Harness h(p, equal_balances(n));
    const std::vector<Point> landmarks{{400'000, 400'000}, {1'600'000, 500'000}, {1'000'000, 1'600'000}};
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 3'000.0);
    std::uniform_int_distribution<int64_t> u(0, 2'000'000);
    auto near_landmark = [&](Point q) {
        for (const Point& l : landmarks) {
            const double dx = static_cast<double>(q.x_um - l.x_um), dy = static_cast<double>(q.y_um - l.y_um);
            if (dx * dx + dy * dy < 150'000.0 * 150'000.0) return true;
        }
        return false;
    };
    auto free_point = [&] {
        for (;;) {
            const Point q{u(rng), u(rng)};
            if (!near_landmark(q)) return q;
        }
    };
    auto jitter = [&](Point q) {
        return Point{q.x_um + static_cast<int64_t>(noise(rng)), q.y_um + static_cast<int64_t>(noise(rng))};
    };
    const uint256 start = uint256{100} * kE;
    int malicious_reports = 0;
    size_t next_proposal = 0;
    for (int round = 0; malicious_reports < 100 && round < 400; ++round) {
        for (size_t i = 0; i < n; ++i) {
            const bool bad = i == 0;
            const auto ps = h.proposals();
            Point at;
            bool truth_landmark;
            if (!ps.empty() && (bad || rng() % 2 == 0)) {
                at = ps[next_proposal++ % ps.size()].centre;
                truth_landmark = near_landmark(at);
            } else if (rng() % 2 == 0) {
                at = landmarks[rng() % 3];
                truth_landmark = true;
            } else {
                at = free_point();
                truth_landmark = false;
            }
            const bool say_landmark = bad ? !truth_landmark : truth_landmark;
            const Point obs = jitter(at);
            Submission s = h.submit(h.robots()[i], obs.x_um, obs.y_um, say_landmark ? kTaskLandmark : kTaskFreeSpace);
            if (!s.ok && !ps.empty()) {
                // The cap: verify a proposal instead.
                const Point q = jitter(ps[0].centre);
                const bool lm = near_landmark(ps[0].centre);
                s = h.submit(h.robots()[i], q.x_um, q.y_um, (bad ? !lm : lm) ? kTaskLandmark : kTaskFreeSpace);
            }
            if (bad && s.ok) ++malicious_reports;
            if (bad && !s.ok && s.reason.find("nothing to deposit") != std::string::npos) malicious_reports = 100;
        }
        h.next_block();
    }
    const long double bad_assets = to_ld(h.token_balance(h.robots()[0]) + h.state_deposit_of(h.robots()[0]));
    EXPECT_LT(bad_assets, 0.05L * to_ld(start)) << "malicious robot keeps " << static_cast<double>(bad_assets / kEld);
    long double honest = 0;
    for (size_t i = 1; i < n; ++i) honest += to_ld(h.token_balance(h.robots()[i]) + h.state_deposit_of(h.robots()[i]));
    EXPECT_GT(honest / (n - 1), to_ld(start)) << "honest robots must gain on average";
    std::cout << "[ malicious] after " << malicious_reports << " reports: malicious "
              << static_cast<double>(bad_assets / kEld) << " tokens, honest mean "
              << static_cast<double>(honest / (n - 1) / kEld) << " (start 100)\n";
    EXPECT_GE(h.consensus_set().size(), 1u);
    for (const auto& [id, q] : h.consensus_set()) EXPECT_TRUE(near_landmark(q)) << "false landmark confirmed";
}

/// A seeded multi-robot sequence.
void run_sequence(Harness& h, uint64_t seed, int reports) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int64_t> u(0, 2'000'000);
    std::normal_distribution<double> noise(0.0, 5'000.0);
    const std::vector<Point> hot{{400'000, 400'000}, {1'600'000, 500'000}, {1'000'000, 1'600'000}};
    for (int k = 0; k < reports; ++k) {
        const size_t i = rng() % h.robots().size();
        Point q;
        uint8_t task;
        if (rng() % 2 == 0) {
            const Point c = hot[rng() % hot.size()];
            q = {c.x_um + static_cast<int64_t>(noise(rng)), c.y_um + static_cast<int64_t>(noise(rng))};
            task = rng() % 5 == 0 ? kTaskFreeSpace : kTaskLandmark;
        } else {
            q = {u(rng), u(rng)};
            task = kTaskFreeSpace;
        }
        (void)h.submit(h.robots()[i], q.x_um, q.y_um, task);
        if (k % 7 == 6) h.next_block();
    }
}

TEST(TaskTreeTest, SameSequenceGivesIdenticalStorageAndStateRoot) {
    TaskTreeParams p;
    p.swarm_size = 6;
    Harness a(p, equal_balances(6));
    Harness b(p, equal_balances(6));
    run_sequence(a, 11, 150);
    run_sequence(b, 11, 150);
    EXPECT_GT(a.report_count(), 100u);
    EXPECT_EQ(a.storage_digest(), b.storage_digest());
    EXPECT_EQ(a.state_root(), b.state_root());
}

// The same sequence in any process and build gives these bits: a change here is a consensus change.
TEST(TaskTreeTest, SequenceDigestIsStableAcrossProcesses) {
    TaskTreeParams p;
    p.swarm_size = 6;
    Harness a(p, equal_balances(6));
    a.check_every_tx = false;
    run_sequence(a, 11, 150);
    EXPECT_EQ(to_hex(a.storage_digest().view()), "37cded75b72aef565d659f3c07a8d30542305913e2cab2b44a423e6b77e23934");
    EXPECT_EQ(to_hex(a.state_root().view()), "7fe032b7a64e9d60ff14f0ffde7774079ce896b1d64cf366b2438e3ecbbbbb26");
}

TEST(TaskTreeTest, AColdCacheRebuiltFromStorageGivesTheSameResults) {
    TaskTreeParams p;
    p.swarm_size = 6;
    Harness a(p, equal_balances(6));
    run_sequence(a, 5, 120);
    // b starts from a's state with a fresh contract object: its cache is rebuilt from storage.
    Harness b(p, equal_balances(6));
    b.state() = a.state();
    b.next_block(a.block_number() - b.block_number());
    b.check_every_tx = false;
    a.check_every_tx = false;
    run_sequence(a, 6, 40);
    run_sequence(b, 6, 40);
    EXPECT_EQ(a.storage_digest(), b.storage_digest());
    EXPECT_EQ(a.state_root(), b.state_root());
}

// A reorg: the cache has followed one branch; storage switches to a sibling branch from an earlier state.
// The contract must behave as on a node that only ever saw the sibling.
TEST(TaskTreeTest, ASwitchToAnotherBranchGivesTheSameResultsAsThatBranchAlone) {
    TaskTreeParams p;
    p.swarm_size = 6;
    Harness a(p, equal_balances(6));
    a.check_every_tx = false;
    run_sequence(a, 21, 80);
    const chain::State fork = a.state();
    const int64_t fork_block = a.block_number();
    Harness b(p, equal_balances(6));
    b.check_every_tx = false;
    b.state() = fork;
    b.next_block(fork_block - b.block_number());
    run_sequence(a, 22, 10);  // a's branch
    run_sequence(b, 23, 10);  // the sibling branch
    a.state() = b.state();
    a.next_block(b.block_number() - a.block_number());
    run_sequence(a, 24, 30);
    run_sequence(b, 24, 30);
    EXPECT_EQ(a.storage_digest(), b.storage_digest());
    EXPECT_EQ(a.state_root(), b.state_root());
    // And a view after a discarded call: the cache undoes it.
    const Hash before = a.storage_digest();
    EXPECT_TRUE(a.call(vm::native::abi_encode_call("submitReport(int256,int256,uint8)", Int256::from_int64(5),
                                                   Int256::from_int64(5), kTaskFreeSpace)));
    EXPECT_EQ(a.proposals().size(), b.proposals().size());
    EXPECT_EQ(a.storage_digest(), before);
}

TEST(TaskTreeAbiTest, CommittedAbiJsonIsTheGeneratedOne) {
    const auto contract = make_task_tree();
    ASSERT_TRUE(contract->definition_error().empty()) << contract->definition_error();
    const std::string generated = vm::to_json(contract->abi());
    std::ifstream f(std::string(SWARM_SOURCE_DIR) + "/contracts/task_tree/TaskTree.abi.json");
    ASSERT_TRUE(f) << "contracts/task_tree/TaskTree.abi.json missing";
    std::stringstream ss;
    ss << f.rdbuf();
    std::string committed = ss.str();
    while (!committed.empty() && (committed.back() == '\n' || committed.back() == '\r')) committed.pop_back();
    EXPECT_EQ(committed, generated) << "regenerate with the task_tree_abi target";
}

}  // namespace
}  // namespace swarm::contracts::task_tree
