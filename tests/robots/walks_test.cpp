#include "robots/navigation/walks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "robots/navigation/goal_controller.hpp"
#include "robots/navigation/navigator.hpp"

namespace swarm::robots {
namespace {

constexpr double kPi = std::numbers::pi;
const Arena kArena{0.0, 0.0, 2.0, 2.0};

/// Unicycle step of the true robot, kept inside the arena.
Pose2 move(const Pose2& p, const VelocityCommand& c, double dt) {
    Pose2 n = p;
    n.x_m += c.v_mps * dt * std::cos(p.yaw_rad);
    n.y_m += c.v_mps * dt * std::sin(p.yaw_rad);
    n.yaw_rad = wrap_angle(p.yaw_rad + c.omega_radps * dt);
    const Point2 q = kArena.clamp(n.position());
    n.x_m = q.x_m;
    n.y_m = q.y_m;
    return n;
}

TEST(WalksTest, ReflectHeadingTurnsAwayFromTheWalls) {
    WalkConfig c;
    c.lookahead_m = 0.15;
    c.wall_margin_m = 0.1;
    // Heading west near the west wall: reflected to east.
    EXPECT_NEAR(reflect_heading({0.15, 1.0}, kPi, kArena, c), 0.0, 1e-12);
    // North-east into the north-east corner: both components flip.
    EXPECT_NEAR(reflect_heading({1.9, 1.9}, kPi / 4, kArena, c), -3 * kPi / 4, 1e-12);
    // Heading away from the wall stays.
    EXPECT_EQ(reflect_heading({0.15, 1.0}, 0.3, kArena, c), 0.3);
}

TEST(WalksTest, GradientAscentHeadsTowardHighVariance) {
    NavigationGrf grf;
    for (int i = 0; i < 20; ++i) grf.add_point({0.6 + 0.01 * i, 1.0 + 0.02 * (i % 5)});  // reports to the west
    WalkConfig c;
    c.heading_noise_rad = 0.0;
    GrfAscentWalk walk(c);
    Rng rng(1);
    const Point2 goal = walk.next_goal({1.0, 1.05, kPi}, grf, kArena, rng);  // facing west, into the reports
    EXPECT_GT(goal.x_m, 1.0);
    EXPECT_NEAR(walk.heading_rad(), 0.0, 0.3);
}

TEST(WalksTest, GradientAscentOnAFlatFieldKeepsRoughlyItsHeading) {
    NavigationGrf grf;  // empty: variance 1 everywhere
    WalkConfig c;
    c.heading_noise_rad = 0.2;
    GrfAscentWalk walk(c);
    Rng rng(2);
    walk.next_goal({1.0, 1.0, 0.5}, grf, kArena, rng);
    EXPECT_NEAR(walk.heading_rad(), 0.5, 0.2);
}

TEST(WalksTest, WalksNeverAimOutsideTheArenaMargin) {
    NavigationGrf grf;
    for (int i = 0; i < 50; ++i) grf.add_point({1.0 + 0.01 * i, 1.0});
    WalkConfig c;
    GrfAscentWalk ascent(c);
    RandomWalk random(c);
    Rng rng(3);
    for (const Pose2 start : {Pose2{0.05, 0.05, -2.0}, Pose2{1.95, 1.0, 0.0}, Pose2{1.0, 1.0, 1.0}}) {
        Pose2 p = start;
        for (int i = 0; i < 300; ++i) {
            const Point2 g1 = ascent.next_goal(p, grf, kArena, rng);
            const Point2 g2 = random.next_goal(p, kArena, rng);
            ASSERT_TRUE(kArena.contains(g1, c.wall_margin_m - 1e-12));
            ASSERT_TRUE(kArena.contains(g2, c.wall_margin_m - 1e-12));
            p = move(p, GoalController().steer(p, g1), 0.1);
        }
    }
}

TEST(WalksTest, RandomWalkRunsStraightBetweenTurns) {
    WalkConfig c;
    c.min_run_ticks = 5;
    c.max_run_ticks = 5;
    RandomWalk walk(c);
    Rng rng(4);
    const Pose2 p{1.0, 1.0, 0.0};
    walk.next_goal(p, kArena, rng);  // turn, run of 5
    const double h = walk.heading_rad();
    for (int i = 0; i < 5; ++i) {
        walk.next_goal(p, kArena, rng);
        EXPECT_EQ(walk.heading_rad(), h);
    }
    walk.next_goal(p, kArena, rng);
    EXPECT_NE(walk.heading_rad(), h);
}

TEST(WalksTest, GradientAscentExploresTheUnreportedHalf) {
    // Reports fill the west half; the walk should carry the robot east.
    NavigationGrf grf;
    Rng fill(5);
    for (int i = 0; i < 400; ++i) grf.add_point({fill.uniform(0, 1.0), fill.uniform(0, 2)});
    Navigator nav({kArena, {}, {}, 0.03, false}, 6);
    Pose2 p{0.5, 1.0, kPi};
    double east = 0;
    for (int i = 0; i < 600; ++i) {
        p = move(p, nav.step({MotionMode::kGrfAscent, {}}, p, grf).command, 0.1);
        if (i >= 300) east += p.x_m > 1.0 ? 1 : 0;
    }
    EXPECT_GT(east / 300, 0.8);
}

TEST(GoalControllerTest, RespectsLimitsStopsOnArrivalAndTurnsInPlace) {
    GoalControllerConfig c;
    GoalController ctl(c);
    const VelocityCommand ahead = ctl.steer({0, 0, 0}, {1, 0});
    EXPECT_DOUBLE_EQ(ahead.v_mps, c.max_speed_mps);
    EXPECT_DOUBLE_EQ(ahead.omega_radps, 0.0);
    const VelocityCommand left = ctl.steer({0, 0, 0}, {0, 1});
    EXPECT_EQ(left.v_mps, 0.0);  // 90 degrees > turn_in_place
    EXPECT_DOUBLE_EQ(left.omega_radps, c.max_turn_radps);
    const VelocityCommand behind = ctl.steer({0, 0, 0}, {-1, -0.01});
    EXPECT_DOUBLE_EQ(behind.omega_radps, -c.max_turn_radps);
    const VelocityCommand here = ctl.steer({0, 0, 0}, {0.005, 0});
    EXPECT_EQ(here.v_mps, 0.0);
    EXPECT_EQ(here.omega_radps, 0.0);
    const VelocityCommand close = ctl.steer({0, 0, 0}, {0.025, 0});
    EXPECT_NEAR(close.v_mps, c.max_speed_mps * 0.5, 1e-12);
    const VelocityCommand nan = ctl.steer({0, 0, std::nan("")}, {1, 0});
    EXPECT_EQ(nan.v_mps, 0.0);
}

TEST(NavigatorTest, GoToIsClampedStopStopsAndRandomOnlyReplacesTheAscent) {
    NavigationGrf grf;
    Navigator nav({kArena, {}, {}, 0.03, false}, 1);
    const NavigationStep go = nav.step({MotionMode::kGoTo, {2.5, 1.0}}, {1.0, 1.0, 0.0}, grf);
    EXPECT_DOUBLE_EQ(go.goal.x_m, 1.97);
    EXPECT_GT(go.command.v_mps, 0.0);
    const NavigationStep stop = nav.step({MotionMode::kStop, {}}, {1.0, 1.0, 0.0}, grf);
    EXPECT_EQ(stop.command.v_mps, 0.0);
    EXPECT_EQ(stop.command.omega_radps, 0.0);
    // Same seed: the random-walk-only navigator's ascent equals a random walk.
    Navigator baseline({kArena, {}, {}, 0.03, true}, 9);
    RandomWalk reference;
    Rng rng(9);
    for (int i = 0; i < 20; ++i) {
        const Pose2 p{1.0, 1.0, 0.0};
        const NavigationStep s = baseline.step({MotionMode::kGrfAscent, {}}, p, grf);
        const Point2 g = reference.next_goal(p, kArena, rng);
        EXPECT_EQ(s.goal.x_m, g.x_m);
        EXPECT_EQ(s.goal.y_m, g.y_m);
    }
}

TEST(NavigatorTest, AscentThatMakesNoProgressReplans) {
    NavigationGrf grf;
    for (int i = 0; i < 5; ++i) grf.add_point({0.2 * i, 0.3});
    NavigatorConfig config{kArena, {}, {}, 0.03, false};
    // A robot that does not move (pushed back, jammed): the walk re-plans once per progress window.
    Navigator stuck(config, 4);
    const Pose2 still{1.0, 1.0, 0.0};
    for (uint32_t i = 0; i < 3 * config.stall_window_ticks; ++i) stuck.step({MotionMode::kGrfAscent, {}}, still, grf);
    EXPECT_EQ(stuck.escapes(), 3u);
    // A robot that follows its commands makes progress and keeps its plan.
    Navigator moving(config, 4);
    Pose2 p{1.0, 1.0, 0.0};
    for (uint32_t i = 0; i < 3 * config.stall_window_ticks; ++i) {
        p = move(p, moving.step({MotionMode::kGrfAscent, {}}, p, grf).command, 0.1);
    }
    EXPECT_EQ(moving.escapes(), 0u);
}

}  // namespace
}  // namespace swarm::robots
