#include "simulator/world/sensors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "simulator/scenario/scenario.hpp"
#include "simulator/world/world.hpp"

namespace swarm::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// Which number of which sensor a distribution test looks at.
enum class Channel {
    kOdometryLinear,
    kOdometryAngular,
    kPositionX,
    kPositionY,
    kHeading,
    kLandmarkVisibleDx,
    kLandmarkVisibleDy,
    kLandmarkScrutableDx,
    kLandmarkScrutableDy,
};

std::string channel_name(const testing::TestParamInfo<Channel>& info) {
    static const char* names[] = {
        "OdometryLinear",    "OdometryAngular",   "PositionX",           "PositionY",          "Heading",
        "LandmarkVisibleDx", "LandmarkVisibleDy", "LandmarkScrutableDx", "LandmarkScrutableDy"};
    return names[static_cast<int>(info.param)];
}

struct Stats {
    double mean = 0, var = 0, lo = 0, hi = 0;
};

Stats stats(const std::vector<double>& e) {
    Stats s;
    s.lo = *std::min_element(e.begin(), e.end());
    s.hi = *std::max_element(e.begin(), e.end());
    for (double x : e) s.mean += x;
    s.mean /= static_cast<double>(e.size());
    for (double x : e) s.var += (x - s.mean) * (x - s.mean);
    s.var /= static_cast<double>(e.size() - 1);
    return s;
}

class NoiseDistributionTest : public testing::TestWithParam<Channel> {};

// Uniform white noise of amplitude a (paper V-B): errors within [-a, a], mean 0, variance a^2/3, and the whole
// interval is used (the extremes come within 1% of +-a).
TEST_P(NoiseDistributionTest, UniformWithinAmplitudeAndZeroMean) {
    const Channel ch = GetParam();
    NoiseParams n;
    n.odometry_linear_mps = 0.03;
    n.odometry_angular_radps = 0.3;
    n.position_m = 0.1;
    n.heading_rad = 0.2;
    n.landmark_visible_m = 0.05;
    n.landmark_scrutable_m = 0.005;
    const double amplitude = [&] {
        switch (ch) {
            case Channel::kOdometryLinear:
                return n.odometry_linear_mps;
            case Channel::kOdometryAngular:
                return n.odometry_angular_radps;
            case Channel::kPositionX:
            case Channel::kPositionY:
                return n.position_m;
            case Channel::kHeading:
                return n.heading_rad;
            case Channel::kLandmarkVisibleDx:
            case Channel::kLandmarkVisibleDy:
                return n.landmark_visible_m;
            default:
                return n.landmark_scrutable_m;
        }
    }();
    const Pose truth{1.0, 1.0, 0.7};
    const Velocity executed{0.12, -0.4};
    const SensingRanges ranges{0.4, 0.15};
    const bool scrutable = ch == Channel::kLandmarkScrutableDx || ch == Channel::kLandmarkScrutableDy;
    const double dist = scrutable ? 0.1 : 0.3;
    Landmark lm;
    lm.id = 9;
    lm.position = {truth.x_m + dist * std::cos(0.3), truth.y_m + dist * std::sin(0.3)};
    // Body-frame truth: the landmark is at bearing 0.3 - yaw.
    const double true_dx = dist * std::cos(0.3 - truth.yaw_rad);
    const double true_dy = dist * std::sin(0.3 - truth.yaw_rad);

    Rng rng(1234 + static_cast<int>(ch));
    std::vector<double> err;
    constexpr int kN = 40000;
    err.reserve(kN);
    std::vector<LandmarkReading> seen;
    for (int i = 0; i < kN; ++i) {
        switch (ch) {
            case Channel::kOdometryLinear:
                err.push_back(read_odometry(executed, n, rng).linear_mps - executed.linear_mps);
                break;
            case Channel::kOdometryAngular:
                err.push_back(read_odometry(executed, n, rng).angular_radps - executed.angular_radps);
                break;
            case Channel::kPositionX:
                err.push_back(read_position(truth, n, rng).x_m - truth.x_m);
                break;
            case Channel::kPositionY:
                err.push_back(read_position(truth, n, rng).y_m - truth.y_m);
                break;
            case Channel::kHeading:
                err.push_back(read_position(truth, n, rng).yaw_rad - truth.yaw_rad);
                break;
            default: {
                const bool any = read_landmarks(truth, {&lm, 1}, ranges, n, rng, seen);
                ASSERT_EQ(seen.size(), 1u);
                ASSERT_EQ(any, scrutable);
                ASSERT_EQ(seen[0].scrutable, scrutable);
                ASSERT_EQ(seen[0].landmark_id, 9u);
                const bool dx = ch == Channel::kLandmarkVisibleDx || ch == Channel::kLandmarkScrutableDx;
                err.push_back(dx ? seen[0].dx_m - true_dx : seen[0].dy_m - true_dy);
            }
        }
    }
    const Stats s = stats(err);
    const double tol = 1e-12;  // the truth itself carries rounding of the subtraction
    EXPECT_GE(s.lo, -amplitude - tol);
    EXPECT_LE(s.hi, amplitude + tol);
    EXPECT_LT(s.lo, -0.99 * amplitude);
    EXPECT_GT(s.hi, 0.99 * amplitude);
    const double sd = amplitude / std::sqrt(3.0);
    EXPECT_NEAR(s.mean, 0.0, 5.0 * sd / std::sqrt(kN));
    EXPECT_NEAR(s.var, amplitude * amplitude / 3.0, 0.03 * amplitude * amplitude / 3.0);
}

INSTANTIATE_TEST_SUITE_P(AllSensors, NoiseDistributionTest,
                         testing::Values(Channel::kOdometryLinear, Channel::kOdometryAngular, Channel::kPositionX,
                                         Channel::kPositionY, Channel::kHeading, Channel::kLandmarkVisibleDx,
                                         Channel::kLandmarkVisibleDy, Channel::kLandmarkScrutableDx,
                                         Channel::kLandmarkScrutableDy),
                         channel_name);

TEST(SensorRangeTest, VisibleRangeIsInclusiveAndSharp) {
    const NoiseParams exact{};
    const SensingRanges ranges{0.4, 0.15};
    Rng rng(1);
    std::vector<LandmarkReading> seen;
    std::vector<Landmark> lms(4);
    lms[0].id = 0;
    lms[0].position = {1.0 + 0.39, 1.0};
    lms[1].id = 1;
    lms[1].position = {1.0 - 0.41, 1.0};
    lms[2].id = 2;
    lms[2].position = {1.0, 1.0 + 0.4};  // exactly on the border: visible
    lms[3].id = 3;
    lms[3].position = {1.0, 1.0 - 0.4001};
    read_landmarks({1.0, 1.0, 0.0}, lms, ranges, exact, rng, seen);
    ASSERT_EQ(seen.size(), 2u);
    EXPECT_EQ(seen[0].landmark_id, 0u);
    EXPECT_EQ(seen[1].landmark_id, 2u);
}

TEST(SensorRangeTest, ScrutableRangeSetsTheFlags) {
    const NoiseParams exact{};
    const SensingRanges ranges{0.4, 0.15};
    Rng rng(1);
    std::vector<LandmarkReading> seen;
    std::vector<Landmark> lms(2);
    lms[0].id = 0;
    lms[0].position = {1.149, 1.0};
    lms[1].id = 1;
    lms[1].position = {1.0, 1.151};
    EXPECT_TRUE(read_landmarks({1.0, 1.0, 0.0}, lms, ranges, exact, rng, seen));
    ASSERT_EQ(seen.size(), 2u);
    EXPECT_TRUE(seen[0].scrutable);
    EXPECT_FALSE(seen[1].scrutable);
    lms.erase(lms.begin());
    EXPECT_FALSE(read_landmarks({1.0, 1.0, 0.0}, lms, ranges, exact, rng, seen));
    ASSERT_EQ(seen.size(), 1u);
}

TEST(SensorRangeTest, RelativePositionIsInTheBodyFrame) {
    const NoiseParams exact{};
    Rng rng(1);
    std::vector<LandmarkReading> seen;
    Landmark lm;
    lm.position = {0.5, 0.7};  // 0.2 m north of the robot
    read_landmarks({0.5, 0.5, kPi / 2}, {&lm, 1}, {0.4, 0.1}, exact, rng, seen);
    ASSERT_EQ(seen.size(), 1u);
    EXPECT_NEAR(seen[0].dx_m, 0.2, 1e-12);  // straight ahead of a robot facing north
    EXPECT_NEAR(seen[0].dy_m, 0.0, 1e-12);
    read_landmarks({0.5, 0.5, 0.0}, {&lm, 1}, {0.4, 0.1}, exact, rng, seen);
    EXPECT_NEAR(seen[0].dx_m, 0.0, 1e-12);
    EXPECT_NEAR(seen[0].dy_m, 0.2, 1e-12);  // to the left of a robot facing east
}

TEST(SensorRangeTest, ScrutableNoiseAppliesOnlyInsideTheScrutableRange) {
    NoiseParams n;
    n.landmark_visible_m = 0.05;
    n.landmark_scrutable_m = 0.005;
    Rng rng(3);
    std::vector<LandmarkReading> seen;
    Landmark near;
    near.position = {1.1, 1.0};
    Landmark far;
    far.position = {1.3, 1.0};
    double max_near = 0, max_far = 0;
    for (int i = 0; i < 5000; ++i) {
        read_landmarks({1.0, 1.0, 0.0}, {&near, 1}, {0.4, 0.15}, n, rng, seen);
        max_near = std::max(max_near, std::fabs(seen[0].dx_m - 0.1));
        read_landmarks({1.0, 1.0, 0.0}, {&far, 1}, {0.4, 0.15}, n, rng, seen);
        max_far = std::max(max_far, std::fabs(seen[0].dx_m - 0.3));
    }
    EXPECT_LE(max_near, 0.005 + 1e-12);
    EXPECT_GT(max_near, 0.0049);
    EXPECT_LE(max_far, 0.05 + 1e-12);
    EXPECT_GT(max_far, 0.049);
}

// Paper V-B: "Low-drift robots experience 90% less noise in position sensors and 50% less noise in landmark sensors
// compared to high-drift robots in the visible range. Additionally, their landmark sensor noise is reduced by
// another 90% when within the scrutable range."
TEST(DriftRatioTest, DefaultsFollowThePaper) {
    const Scenario s;
    const NoiseParams& hd = s.robots.noise_high_drift;
    const NoiseParams& ld = s.robots.noise_low_drift;
    EXPECT_GT(hd.position_m, 0.0);
    EXPECT_DOUBLE_EQ(ld.position_m, 0.1 * hd.position_m);
    EXPECT_DOUBLE_EQ(ld.landmark_visible_m, 0.5 * hd.landmark_visible_m);
    EXPECT_DOUBLE_EQ(ld.landmark_scrutable_m, 0.1 * ld.landmark_visible_m);
    EXPECT_DOUBLE_EQ(hd.landmark_scrutable_m, hd.landmark_visible_m);  // only low-drift robots scrutinise better
    EXPECT_EQ(s.robots.noise_malicious, ld);                           // a malicious robot has a low-drift body
}

TEST(DriftRatioTest, DerivedLowDriftFollowsOverriddenHighDrift) {
    auto s = parse_scenario(R"({"robots":{"noise":{"high_drift":{"position_m":0.3,"landmark_visible_m":0.2}}}})");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_DOUBLE_EQ(s->robots.noise_low_drift.position_m, 0.03);
    EXPECT_DOUBLE_EQ(s->robots.noise_low_drift.landmark_visible_m, 0.1);
    EXPECT_DOUBLE_EQ(s->robots.noise_low_drift.landmark_scrutable_m, 0.01);
}

// The same ratios, measured: robots of both types at the same place, readings sampled from the world.
TEST(DriftRatioTest, MeasuredErrorsShowTheRatios) {
    auto s = parse_scenario(R"({"robots":{"low_drift":1,"high_drift":1,
        "start_poses":[[1.0,1.0,0.0],[1.0,1.0,0.0]]},
        "landmarks":{"placement":"fixed","count":2,"positions":[[1.1,1.0],[1.0,1.3]]}})");
    ASSERT_TRUE(s) << s.error().message;
    auto cfg = make_world_config(*s);
    ASSERT_TRUE(cfg) << cfg.error().message;
    auto w = World::create(*cfg);
    ASSERT_TRUE(w);
    double pos_max[2] = {0, 0}, vis_max[2] = {0, 0}, scr_max[2] = {0, 0};
    std::vector<SensorReading> r;
    for (int i = 0; i < 4000; ++i) {
        w->sense_all(r);
        for (int k = 0; k < 2; ++k) {
            pos_max[k] = std::max(pos_max[k], std::fabs(r[k].position.x_m - 1.0));
            ASSERT_EQ(r[k].landmarks.size(), 2u);
            scr_max[k] = std::max(scr_max[k], std::fabs(r[k].landmarks[0].dx_m - 0.1));  // landmark 0: scrutable
            vis_max[k] = std::max(vis_max[k], std::fabs(r[k].landmarks[1].dy_m - 0.3));  // landmark 1: visible
        }
    }
    // Maxima of 4000 uniform draws are within 0.2% of the amplitude: ratios accurate to a few per cent.
    EXPECT_NEAR(pos_max[0] / pos_max[1], 0.1, 0.005);
    EXPECT_NEAR(vis_max[0] / vis_max[1], 0.5, 0.01);
    EXPECT_NEAR(scr_max[0] / vis_max[0], 0.1, 0.005);
    EXPECT_NEAR(scr_max[1] / vis_max[1], 1.0, 0.02);
}

}  // namespace
}  // namespace swarm::sim
