#include "simulator/world/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "simulator/world/world.hpp"

namespace swarm::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(KinematicsTest, StraightLineAlongHeading) {
    const Pose p = integrate({1.0, 1.0, kPi / 2}, {0.1, 0.0}, 2.0);
    EXPECT_NEAR(p.x_m, 1.0, 1e-12);
    EXPECT_NEAR(p.y_m, 1.2, 1e-12);
    EXPECT_DOUBLE_EQ(p.yaw_rad, kPi / 2);
}

TEST(KinematicsTest, RotationInPlaceKeepsPosition) {
    const Pose p = integrate({0.5, 0.5, 0.0}, {0.0, 1.0}, 0.5);
    EXPECT_DOUBLE_EQ(p.x_m, 0.5);
    EXPECT_DOUBLE_EQ(p.y_m, 0.5);
    EXPECT_NEAR(p.yaw_rad, 0.5, 1e-15);
}

TEST(KinematicsTest, HalfCircleEndsOneDiameterToTheLeft) {
    // v = 0.1 m/s, omega = 0.5 rad/s: radius 0.2 m; after pi / omega seconds the robot faces back, 0.4 m to the left.
    const Pose p = integrate({0.0, 0.0, 0.0}, {0.1, 0.5}, kPi / 0.5);
    EXPECT_NEAR(p.x_m, 0.0, 1e-12);
    EXPECT_NEAR(p.y_m, 0.4, 1e-12);
    EXPECT_NEAR(std::fabs(p.yaw_rad), kPi, 1e-12);
}

TEST(KinematicsTest, ArcStepsCompose) {
    // Exact arc integration: ten 0.1 s steps equal one 1 s step.
    Pose a{0.3, 0.7, 0.2};
    for (int i = 0; i < 10; ++i) a = integrate(a, {0.15, -0.8}, 0.1);
    const Pose b = integrate({0.3, 0.7, 0.2}, {0.15, -0.8}, 1.0);
    EXPECT_NEAR(a.x_m, b.x_m, 1e-12);
    EXPECT_NEAR(a.y_m, b.y_m, 1e-12);
    EXPECT_NEAR(a.yaw_rad, b.yaw_rad, 1e-12);
}

TEST(KinematicsTest, YawIsWrapped) {
    const Pose p = integrate({0.0, 0.0, 3.0}, {0.0, 1.0}, 1.0);
    EXPECT_NEAR(p.yaw_rad, 4.0 - 2 * kPi, 1e-12);
    EXPECT_GT(p.yaw_rad, -kPi);
    EXPECT_LE(p.yaw_rad, kPi);
}

TEST(KinematicsTest, SpeedLimitsClampLinearAndAngular) {
    BodyParams body;
    body.max_wheel_mps = 100.0;  // isolate the two body limits
    EXPECT_EQ(clamp_command({1.0, 0.0}, body), (Velocity{body.max_linear_mps, 0.0}));
    EXPECT_EQ(clamp_command({-1.0, 0.0}, body), (Velocity{-body.max_linear_mps, 0.0}));
    EXPECT_EQ(clamp_command({0.0, 10.0}, body), (Velocity{0.0, body.max_angular_radps}));
    EXPECT_EQ(clamp_command({0.0, -10.0}, body), (Velocity{0.0, -body.max_angular_radps}));
    EXPECT_EQ(clamp_command({0.1, 0.5}, body), (Velocity{0.1, 0.5}));
}

TEST(KinematicsTest, WheelLimitScalesBothComponents) {
    BodyParams body;  // max_wheel 0.2, wheel base 0.053
    const Velocity v = clamp_command({0.2, 3.0}, body);
    const double left = v.linear_mps - 0.5 * v.angular_radps * body.wheel_base_m;
    const double right = v.linear_mps + 0.5 * v.angular_radps * body.wheel_base_m;
    EXPECT_NEAR(std::max(std::fabs(left), std::fabs(right)), body.max_wheel_mps, 1e-12);
    EXPECT_NEAR(v.angular_radps / v.linear_mps, 3.0 / 0.2, 1e-9);  // same curvature
}

TEST(KinematicsTest, NonFiniteCommandIsTreatedAsZero) {
    const BodyParams body;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(clamp_command({nan, inf}, body), (Velocity{0.0, 0.0}));
}

TEST(CollisionTest, InsideTheArenaNothingHappens) {
    const WallContact c = resolve_walls({1.0, 1.0, 0.3}, {0, 0, 2, 2}, 0.035);
    EXPECT_FALSE(c.collided);
    EXPECT_EQ(c.pose, (Pose{1.0, 1.0, 0.3}));
}

TEST(CollisionTest, EachWallPushesTheDiscBack) {
    const Rect walls{0, 0, 2, 2};
    const double r = 0.035;
    struct Case {
        Pose in;
        double x, y;
    };
    for (const Case& k : {Case{{2.1, 1.0, 0}, 2 - r, 1.0}, Case{{-0.1, 1.0, 0}, r, 1.0},
                          Case{{1.0, 2.5, 0}, 1.0, 2 - r}, Case{{1.0, 0.01, 0}, 1.0, r}}) {
        const WallContact c = resolve_walls(k.in, walls, r);
        EXPECT_TRUE(c.collided);
        EXPECT_DOUBLE_EQ(c.pose.x_m, k.x);
        EXPECT_DOUBLE_EQ(c.pose.y_m, k.y);
        EXPECT_EQ(c.pose.yaw_rad, k.in.yaw_rad);
    }
}

TEST(CollisionTest, CornerClampsBothCoordinates) {
    const WallContact c = resolve_walls({2.3, -0.4, 1.0}, {0, 0, 2, 2}, 0.05);
    EXPECT_TRUE(c.collided);
    EXPECT_DOUBLE_EQ(c.pose.x_m, 1.95);
    EXPECT_DOUBLE_EQ(c.pose.y_m, 0.05);
}

TEST(CollisionTest, TouchingTheWallIsNotACollision) {
    const WallContact c = resolve_walls({0.05, 1.0, 0.0}, {0, 0, 2, 2}, 0.05);
    EXPECT_FALSE(c.collided);
}

WorldConfig one_robot(Pose start) {
    WorldConfig c;
    c.walls = {0, 0, 2, 2};
    c.dt_s = 0.1;
    c.ranges = {0.4, 0.15};
    c.robots.push_back({RobotType::kLowDrift, NoiseParams{}, start});
    return c;
}

TEST(CollisionTest, RobotDrivingIntoAWallStaysInsideAndFeelsIt) {
    auto w = World::create(one_robot({1.0, 1.0, 0.0}));
    ASSERT_TRUE(w);
    const Velocity forward{0.2, 0.0};
    for (int i = 0; i < 100; ++i) w->step({&forward, 1});  // 2 m of travel: far past the wall
    const RobotState& r = w->robots()[0];
    EXPECT_DOUBLE_EQ(r.pose.x_m, 2.0 - w->config().body.radius_m);
    EXPECT_TRUE(r.collided);
    SensorReading s;
    w->sense(0, s);
    EXPECT_TRUE(s.collided);
}

TEST(CollisionTest, RobotSlidesAlongAWall) {
    // Heading 30 degrees from (1.0, 0.5): the x wall stops the x motion after ~1.1 m, y keeps its full share.
    auto w = World::create(one_robot({1.0, 0.5, kPi / 6}));
    ASSERT_TRUE(w);
    const Velocity forward{0.2, 0.0};
    for (int i = 0; i < 100; ++i) w->step({&forward, 1});  // 2 m of travel
    const RobotState& r = w->robots()[0];
    EXPECT_DOUBLE_EQ(r.pose.x_m, 2.0 - w->config().body.radius_m);
    EXPECT_NEAR(r.pose.y_m, 0.5 + 2.0 * std::sin(kPi / 6), 1e-9);
    EXPECT_TRUE(r.collided);
}

TEST(CollisionTest, ClampedCommandIsWhatTheRobotExecutes) {
    auto w = World::create(one_robot({1.0, 1.0, 0.0}));
    ASSERT_TRUE(w);
    const Velocity too_fast{5.0, 0.0};
    w->step({&too_fast, 1});
    EXPECT_NEAR(w->robots()[0].pose.x_m, 1.0 + w->config().body.max_linear_mps * 0.1, 1e-12);
    EXPECT_EQ(w->robots()[0].executed.linear_mps, w->config().body.max_linear_mps);
}

}  // namespace
}  // namespace swarm::sim
