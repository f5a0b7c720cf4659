#include "robots/common/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace swarm::robots {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(GeometryTest, WrapAngleMapsIntoHalfOpenInterval) {
    EXPECT_DOUBLE_EQ(wrap_angle(0.5), 0.5);
    EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
    EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
    EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
    EXPECT_NEAR(wrap_angle(-5 * kPi / 2), -kPi / 2, 1e-12);
    EXPECT_NEAR(wrap_angle(20 * kPi + 0.25), 0.25, 1e-9);
    EXPECT_TRUE(std::isnan(wrap_angle(std::nan(""))));
}

TEST(GeometryTest, DistanceAndSquaredDistance) {
    EXPECT_DOUBLE_EQ(distance({0, 0}, {3, 4}), 5.0);
    EXPECT_DOUBLE_EQ(distance_sq({1, 1}, {4, 5}), 25.0);
}

TEST(GeometryTest, ArenaContainsAndClampHonourTheMargin) {
    const Arena a{0, 0, 2, 1};
    EXPECT_TRUE(a.contains({1, 0.5}));
    EXPECT_TRUE(a.contains({0, 0}));
    EXPECT_FALSE(a.contains({0.05, 0.5}, 0.1));
    const Point2 c = a.clamp({-1, 3}, 0.1);
    EXPECT_DOUBLE_EQ(c.x_m, 0.1);
    EXPECT_DOUBLE_EQ(c.y_m, 0.9);
    // A margin larger than half the arena gives its centre line.
    EXPECT_DOUBLE_EQ(a.clamp({0.3, 0.3}, 0.8).y_m, 0.5);
}

TEST(GeometryTest, TaskHelpers) {
    EXPECT_EQ(other(Task::kLandmark), Task::kFreeSpace);
    EXPECT_EQ(other(Task::kFreeSpace), Task::kLandmark);
    EXPECT_EQ(static_cast<int>(Task::kLandmark), 1);
    EXPECT_EQ(static_cast<int>(Task::kFreeSpace), 2);
    EXPECT_EQ(to_string(Task::kFreeSpace), "free_space");
    EXPECT_EQ(to_string(MotionMode::kGrfAscent), "grf_ascent");
}

}  // namespace
}  // namespace swarm::robots
