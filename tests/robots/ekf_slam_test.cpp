#include "robots/slam/ekf_slam.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

#include "robots/common/rng.hpp"

namespace swarm::robots {
namespace {

constexpr double kPi = std::numbers::pi;

EkfConfig quiet_config() {
    EkfConfig c;
    c.odom_v_amplitude_mps = 0.01;
    c.odom_omega_amplitude_radps = 0.05;
    c.position_amplitude_m = 0.02;
    c.landmark_noise = {0.01, 0.01, 0.0};
    return c;
}

Eigen::Matrix3d small_cov() {
    return Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
}

bool is_psd(const Eigen::MatrixXd& p) {
    if (!p.isApprox(p.transpose(), 1e-12)) return false;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(p);
    return es.eigenvalues().minCoeff() > -1e-12;
}

TEST(EkfSlamTest, UniformVarianceIsAmplitudeSquaredOverThree) {
    EXPECT_DOUBLE_EQ(uniform_variance(0.3), 0.03);
    EXPECT_DOUBLE_EQ(uniform_variance(0.0), 0.0);
}

TEST(EkfSlamTest, PredictIntegratesTheUnicycleAndGrowsTheCovariance) {
    EkfSlam ekf(quiet_config(), {1.0, 2.0, 0.0}, small_cov());
    ASSERT_TRUE(ekf.predict({0.1, 0.0, 1.0}));
    EXPECT_NEAR(ekf.pose().x_m, 1.1, 1e-12);
    EXPECT_NEAR(ekf.pose().y_m, 2.0, 1e-12);
    const double before = ekf.pose_covariance().trace();
    // Quarter turn in place: yaw wraps into (-pi, pi].
    ASSERT_TRUE(ekf.predict({0.0, kPi / 2, 1.0}));
    ASSERT_TRUE(ekf.predict({0.0, kPi / 2, 1.0}));
    ASSERT_TRUE(ekf.predict({0.0, kPi / 2, 1.0}));
    EXPECT_NEAR(ekf.pose().yaw_rad, -kPi / 2, 1e-12);
    EXPECT_GT(ekf.pose_covariance().trace(), before);
    // A quarter circle of radius v / omega = 2 / pi, integrated exactly.
    EkfSlam arc(quiet_config(), {0.0, 0.0, 0.0}, small_cov());
    ASSERT_TRUE(arc.predict({1.0, kPi / 2, 1.0}));
    EXPECT_NEAR(arc.pose().x_m, 2 / kPi, 1e-12);
    EXPECT_NEAR(arc.pose().y_m, 2 / kPi, 1e-12);
    EXPECT_NEAR(arc.pose().yaw_rad, kPi / 2, 1e-12);
}

TEST(EkfSlamTest, PredictedCovarianceMatchesTheLinearisedMotionModel) {
    // Propagate a tiny covariance with no process noise: P' = F P F^T, so the pose Jacobian F can be read back
    // against finite differences of the mean.
    EkfConfig c;
    c.odom_v_amplitude_mps = 0.0;
    c.odom_omega_amplitude_radps = 0.0;
    c.pose_process_var_per_s = 0.0;
    const Pose2 p0{0.3, -0.2, 0.7};
    const OdometryInput u{0.15, 1.3, 0.1};
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d(k) = h;
        EkfSlam plus(c, {p0.x_m + d(0), p0.y_m + d(1), p0.yaw_rad + d(2)}, small_cov());
        EkfSlam minus(c, {p0.x_m - d(0), p0.y_m - d(1), p0.yaw_rad - d(2)}, small_cov());
        ASSERT_TRUE(plus.predict(u));
        ASSERT_TRUE(minus.predict(u));
        const Eigen::Vector3d col = (plus.state().head<3>() - minus.state().head<3>()) / (2 * h);
        // Column k of F, from P' = F diag(e_k) F^T with P = e_k e_k^T: P'(:, :) = F_k F_k^T.
        Eigen::Matrix3d pk = Eigen::Matrix3d::Zero();
        pk(k, k) = 1e-6;
        EkfSlam lin(c, p0, pk);
        ASSERT_TRUE(lin.predict(u));
        const Eigen::Matrix3d expect = col * col.transpose() * 1e-6;
        EXPECT_TRUE(lin.pose_covariance().isApprox(expect, 1e-6)) << "column " << k;
    }
    // And the control Jacobian: with odometry noise only, P' = G M G^T; compare with finite differences in (v, w).
    c.odom_v_amplitude_mps = 0.01;
    c.odom_omega_amplitude_radps = 0.2;
    EkfSlam noisy(c, p0, Eigen::Matrix3d::Zero());
    ASSERT_TRUE(noisy.predict(u));
    Eigen::Matrix<double, 3, 2> g;
    for (int k = 0; k < 2; ++k) {
        OdometryInput up = u, um = u;
        (k == 0 ? up.v_mps : up.omega_radps) += h;
        (k == 0 ? um.v_mps : um.omega_radps) -= h;
        EkfSlam a(c, p0, Eigen::Matrix3d::Zero()), b(c, p0, Eigen::Matrix3d::Zero());
        ASSERT_TRUE(a.predict(up));
        ASSERT_TRUE(b.predict(um));
        g.col(k) = (a.state().head<3>() - b.state().head<3>()) / (2 * h);
    }
    const Eigen::Vector2d m(uniform_variance(0.01), uniform_variance(0.2));
    EXPECT_TRUE(noisy.pose_covariance().isApprox(g * m.asDiagonal() * g.transpose(), 1e-6));
}

TEST(EkfSlamTest, RefusesNonFiniteOrNegativeIntervalsAndStaysUnchanged) {
    EkfSlam ekf(quiet_config(), {0.5, 0.5, 0.1}, small_cov());
    const Eigen::VectorXd x = ekf.state();
    const Eigen::MatrixXd p = ekf.covariance();
    auto r1 = ekf.predict({std::nan(""), 0.0, 0.1});
    ASSERT_FALSE(r1);
    EXPECT_EQ(r1.error(), SlamError::kNonFiniteInput);
    auto r2 = ekf.predict({0.1, 0.0, -0.1});
    ASSERT_FALSE(r2);
    EXPECT_EQ(r2.error(), SlamError::kInvalidInterval);
    auto r3 = ekf.update_position({INFINITY, 0.0});
    ASSERT_FALSE(r3);
    const LandmarkObservation bad[] = {{0.1, 0.1}, {std::nan(""), 0.0}};
    auto r4 = ekf.update_landmarks(bad);
    ASSERT_FALSE(r4);
    EXPECT_EQ(r4.error(), SlamError::kNonFiniteInput);
    EXPECT_EQ(ekf.state(), x);
    EXPECT_EQ(ekf.covariance(), p);
    EXPECT_EQ(ekf.landmark_count(), 0u);
    EXPECT_EQ(to_string(SlamError::kUnknownLandmark), "unknown landmark");
}

TEST(EkfSlamTest, PositionUpdateIsTheScalarKalmanUpdatePerAxis) {
    EkfConfig c = quiet_config();
    c.position_amplitude_m = std::sqrt(3.0) * 0.1;  // variance 0.01
    Eigen::Matrix3d p0 = Eigen::Vector3d(0.01, 0.04, 0.01).asDiagonal();
    EkfSlam ekf(c, {0.0, 0.0, 0.0}, p0);
    ASSERT_TRUE(ekf.update_position({1.0, 1.0}));
    // x: gain 0.01 / 0.02 = 1/2; y: gain 0.04 / 0.05 = 4/5.
    EXPECT_NEAR(ekf.pose().x_m, 0.5, 1e-12);
    EXPECT_NEAR(ekf.pose().y_m, 0.8, 1e-12);
    EXPECT_NEAR(ekf.pose_covariance()(0, 0), 0.005, 1e-12);
    EXPECT_NEAR(ekf.pose_covariance()(1, 1), 0.008, 1e-12);
    EXPECT_NEAR(ekf.pose().yaw_rad, 0.0, 1e-12);
}

TEST(EkfSlamTest, NewLandmarkIsPlacedInTheWorldFromARobotFrameObservation) {
    EkfSlam ekf(quiet_config(), {1.0, 1.0, kPi / 2}, small_cov());
    const LandmarkObservation obs[] = {{0.5, 0.0}};  // straight ahead, robot faces +y
    auto r = ekf.update_landmarks(obs);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->created, 1u);
    const auto lms = ekf.landmarks();
    ASSERT_EQ(lms.size(), 1u);
    EXPECT_NEAR(lms[0].position.x_m, 1.0, 1e-12);
    EXPECT_NEAR(lms[0].position.y_m, 1.5, 1e-12);
    EXPECT_TRUE(lms[0].seen_last_update);
    EXPECT_EQ(lms[0].observations, 1u);
    EXPECT_EQ(ekf.state().size(), 5);
    EXPECT_TRUE(is_psd(ekf.covariance()));
    // The landmark inherits the pose uncertainty: yaw uncertainty spreads it sideways (along x here).
    EXPECT_GT(lms[0].covariance(0, 0), lms[0].covariance(1, 1));
}

TEST(EkfSlamTest, WorldFrameObservationsAreOffsetsInWorldAxes) {
    EkfConfig c = quiet_config();
    c.frame = ObservationFrame::kWorld;
    EkfSlam ekf(c, {1.0, 1.0, kPi / 2}, small_cov());
    const LandmarkObservation obs[] = {{0.5, 0.0}};
    ASSERT_TRUE(ekf.update_landmarks(obs));
    EXPECT_NEAR(ekf.landmarks()[0].position.x_m, 1.5, 1e-12);
    EXPECT_NEAR(ekf.landmarks()[0].position.y_m, 1.0, 1e-12);
}

TEST(EkfSlamTest, AssociatesObservationsOneToOneWhateverTheirOrder) {
    EkfSlam ekf(quiet_config(), {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation first[] = {{0.2, 0.0}, {0.0, 0.25}};
    ASSERT_TRUE(ekf.update_landmarks(first));
    ASSERT_EQ(ekf.landmark_count(), 2u);
    const auto ids = ekf.landmarks();
    // Same landmarks, reversed and slightly noisy.
    const LandmarkObservation second[] = {{0.003, 0.247}, {0.202, -0.002}};
    auto r = ekf.update_landmarks(second);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->matched, 2u);
    EXPECT_EQ(r->created, 0u);
    const auto after = ekf.landmarks();
    ASSERT_EQ(after.size(), 2u);
    EXPECT_EQ(after[0].id, ids[0].id);
    EXPECT_NEAR(after[0].position.x_m, 0.2, 0.01);
    EXPECT_NEAR(after[1].position.y_m, 0.25, 0.01);
    EXPECT_EQ(after[0].observations, 2u);
    EXPECT_EQ(after[1].observations, 2u);
    EXPECT_TRUE(is_psd(ekf.covariance()));
}

TEST(EkfSlamTest, ObservationFarFromEveryLandmarkStartsANewOneAndInBetweenIsAmbiguous) {
    EkfSlam ekf(quiet_config(), {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation a[] = {{0.2, 0.0}};
    ASSERT_TRUE(ekf.update_landmarks(a));
    // Walk an offset along +y until the observation falls between the gate (d^2 = 9.21) and the new-landmark
    // threshold (18.42): the exact distances depend on the correlations, so let the filter tell.
    double ambiguous_dy = 0.0;
    for (double dy = 0.001; dy < 0.3; dy += 0.0005) {
        EkfSlam probe = ekf;
        const LandmarkObservation o[] = {{0.2, dy}};
        auto r = probe.update_landmarks(o);
        ASSERT_TRUE(r);
        if (r->ambiguous == 1) {
            ambiguous_dy = dy;
            break;
        }
    }
    ASSERT_GT(ambiguous_dy, 0.0);
    {
        EkfSlam probe = ekf;
        const LandmarkObservation o[] = {{0.2, ambiguous_dy}};
        auto r = probe.update_landmarks(o);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->matched + r->created, 0u);
        EXPECT_EQ(probe.landmark_count(), 1u);
    }
    const LandmarkObservation far[] = {{0.2, 0.3}};
    auto r = ekf.update_landmarks(far);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->created, 1u);
    EXPECT_EQ(ekf.landmark_count(), 2u);
    // Unique, increasing ids.
    EXPECT_LT(ekf.landmarks()[0].id, ekf.landmarks()[1].id);
}

TEST(EkfSlamTest, TwoObservationsNeverMatchTheSameLandmark) {
    EkfSlam ekf(quiet_config(), {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation a[] = {{0.2, 0.0}};
    ASSERT_TRUE(ekf.update_landmarks(a));
    // Both within the gate of the one landmark: the nearer matches, the other is ambiguous.
    const LandmarkObservation b[] = {{0.2015, 0.0}, {0.2, 0.0005}};
    auto r = ekf.update_landmarks(b);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->matched, 1u);
    EXPECT_EQ(r->ambiguous, 1u);
    EXPECT_EQ(ekf.landmark_count(), 1u);
}

TEST(EkfSlamTest, ObservationsBeyondCapacityAreDiscarded) {
    EkfConfig c = quiet_config();
    c.max_landmarks = 2;
    EkfSlam ekf(c, {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation obs[] = {{0.2, 0.0}, {0.0, 0.4}, {-0.5, 0.0}};
    auto r = ekf.update_landmarks(obs);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->created, 2u);
    EXPECT_EQ(r->over_capacity, 1u);
    EXPECT_EQ(ekf.landmark_count(), 2u);
}

TEST(EkfSlamTest, LandmarkExpectedInViewButUnseenIsPrunedAfterTheMissLimit) {
    EkfConfig c = quiet_config();
    c.visible_range_m = 0.5;
    c.miss_limit = 3;
    EkfSlam ekf(c, {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation both[] = {{0.2, 0.0}, {2.0, 0.0}};
    ASSERT_TRUE(ekf.update_landmarks(both));
    ASSERT_EQ(ekf.landmark_count(), 2u);
    const uint32_t far_id = ekf.landmarks()[1].id;
    // The near one disappears (it moved); the far one is out of range, so not expected.
    for (int i = 0; i < 2; ++i) {
        auto r = ekf.update_landmarks({});
        ASSERT_TRUE(r);
        EXPECT_EQ(r->pruned, 0u);
    }
    auto r = ekf.update_landmarks({});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->pruned, 1u);
    ASSERT_EQ(ekf.landmark_count(), 1u);
    EXPECT_EQ(ekf.landmarks()[0].id, far_id);
    EXPECT_EQ(ekf.state().size(), 5);
    EXPECT_NEAR(ekf.landmarks()[0].position.x_m, 2.0, 1e-9);
    EXPECT_TRUE(is_psd(ekf.covariance()));
}

TEST(EkfSlamTest, SeeingTheLandmarkResetsTheMissCount) {
    EkfConfig c = quiet_config();
    c.visible_range_m = 0.5;
    c.miss_limit = 2;
    EkfSlam ekf(c, {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation obs[] = {{0.2, 0.0}};
    ASSERT_TRUE(ekf.update_landmarks(obs));
    for (int i = 0; i < 5; ++i) {
        ASSERT_TRUE(ekf.update_landmarks({}));
        ASSERT_TRUE(ekf.update_landmarks(obs));
    }
    EXPECT_EQ(ekf.landmark_count(), 1u);
}

TEST(EkfSlamTest, RemoveLandmarkKeepsTheOthersAndTheirCorrelations) {
    EkfSlam ekf(quiet_config(), {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation obs[] = {{0.2, 0.0}, {0.0, 0.4}, {-0.5, 0.0}};
    ASSERT_TRUE(ekf.update_landmarks(obs));
    const auto before = ekf.landmarks();
    const Eigen::MatrixXd p = ekf.covariance();
    ASSERT_TRUE(ekf.remove_landmark(before[1].id));
    const auto after = ekf.landmarks();
    ASSERT_EQ(after.size(), 2u);
    EXPECT_EQ(after[0].id, before[0].id);
    EXPECT_EQ(after[1].id, before[2].id);
    EXPECT_EQ(after[1].position.x_m, before[2].position.x_m);
    // Landmark 2's block moved to slot 1, its cross-covariance with the pose and landmark 0 kept.
    EXPECT_EQ(ekf.covariance()(5, 5), p(7, 7));
    EXPECT_EQ(ekf.covariance()(0, 6), p(0, 8));
    EXPECT_EQ(ekf.covariance()(3, 5), p(3, 7));
    auto r = ekf.remove_landmark(before[1].id);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), SlamError::kUnknownLandmark);
}

TEST(EkfSlamTest, FixedLandmarkIsPinnedAndCorrectsThePose) {
    EkfSlam ekf(quiet_config(), {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation obs[] = {{0.2, 0.0}};
    ASSERT_TRUE(ekf.update_landmarks(obs));
    const uint32_t id = ekf.landmarks()[0].id;
    ASSERT_TRUE(ekf.fix_landmark(id, {0.21, 0.0}, 1e-8));
    EXPECT_TRUE(ekf.landmarks()[0].fixed);
    EXPECT_EQ(ekf.landmarks()[0].position.x_m, 0.21);
    EXPECT_TRUE(is_psd(ekf.covariance()));
    // The robot keeps seeing it 0.2 ahead of itself: the pose moves to x = 0.01, the landmark stays.
    for (int i = 0; i < 30; ++i) {
        auto r = ekf.update_landmarks(obs);
        ASSERT_TRUE(r);
        ASSERT_EQ(r->matched, 1u);
    }
    EXPECT_NEAR(ekf.pose().x_m, 0.01, 1e-3);
    EXPECT_NEAR(ekf.landmarks()[0].position.x_m, 0.21, 1e-4);
    EXPECT_EQ(ekf.landmark_count(), 1u);
    EXPECT_FALSE(ekf.fix_landmark(id + 7, {0, 0}, 1e-6));
    EXPECT_FALSE(ekf.fix_landmark(id, {0, 0}, 0.0));
}

TEST(EkfSlamTest, ScrutableNoiseIsUsedOnlyWhenTheDistanceProvesIt) {
    EkfConfig c = quiet_config();
    c.landmark_noise = {0.04, 0.002, 0.1};
    EkfSlam near(c, {0.0, 0.0, 0.0}, small_cov());
    EkfSlam edge(c, {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation close[] = {{0.03, 0.0}};   // 0.03 <= 0.1 - sqrt(2) 0.04
    const LandmarkObservation border[] = {{0.08, 0.0}};  // could be a visible-range reading
    ASSERT_TRUE(near.update_landmarks(close));
    ASSERT_TRUE(edge.update_landmarks(border));
    const double pose_var = small_cov()(0, 0);
    EXPECT_NEAR(near.landmarks()[0].covariance(0, 0) - pose_var, uniform_variance(0.002), 1e-9);
    EXPECT_NEAR(edge.landmarks()[0].covariance(0, 0) - pose_var, uniform_variance(0.04), 1e-9);
}

TEST(EkfSlamTest, HeadingReadingCorrectsYawAcrossTheWrap) {
    EkfConfig c = quiet_config();
    c.heading_amplitude_rad = std::sqrt(3.0) * 0.1;  // variance 0.01
    Eigen::Matrix3d p0 = Eigen::Vector3d(1e-4, 1e-4, 0.01).asDiagonal();
    EkfSlam ekf(c, {0.0, 0.0, 3.1}, p0);
    // A reading of -3.1 is 0.083 rad away across the wrap, not 6.2 rad: the estimate moves half of it.
    ASSERT_TRUE(ekf.update_position({0.0, 0.0, -3.1}));
    EXPECT_NEAR(wrap_angle(ekf.pose().yaw_rad - (3.1 + (2 * kPi - 6.2) / 2)), 0.0, 1e-9);
    EXPECT_NEAR(ekf.pose_covariance()(2, 2), 0.005, 1e-12);
    EXPECT_FALSE(ekf.update_position({0.0, 0.0, std::nan("")}));
}

TEST(EkfSlamTest, CollisionInflatesThePositionVariance) {
    EkfSlam a(quiet_config(), {1.0, 1.0, 0.0}, small_cov());
    EkfSlam b = a;
    ASSERT_TRUE(a.predict({0.1, 0.0, 0.1, false}));
    ASSERT_TRUE(b.predict({0.1, 0.0, 0.1, true}));
    EXPECT_NEAR(b.pose_covariance()(0, 0) - a.pose_covariance()(0, 0), quiet_config().collision_var_m2, 1e-15);
    EXPECT_NEAR(b.pose_covariance()(1, 1) - a.pose_covariance()(1, 1), quiet_config().collision_var_m2, 1e-15);
    EXPECT_EQ(b.pose_covariance()(2, 2), a.pose_covariance()(2, 2));
}

TEST(EkfSlamTest, SensorIdsDecideTheAssociation) {
    EkfConfig c = quiet_config();
    c.association = AssociationMode::kSensorId;
    EkfSlam ekf(c, {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation first[] = {{0.2, 0.0, 7}, {0.0, 0.3, 9}};
    ASSERT_TRUE(ekf.update_landmarks(first));
    ASSERT_EQ(ekf.landmark_count(), 2u);
    EXPECT_EQ(ekf.landmarks()[0].sensor_id, 7u);
    // Id 7 far from where landmark 7 is expected still updates it (Mahalanobis would start a new one); a new id
    // near landmark 9 starts a landmark (gating would have merged it); a repeated new id is dropped.
    const LandmarkObservation second[] = {{0.26, 0.0, 7}, {0.0, 0.301, 12}, {0.0, 0.302, 12}};
    auto r = ekf.update_landmarks(second);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->matched, 1u);
    EXPECT_EQ(r->created, 1u);
    EXPECT_EQ(r->ambiguous, 1u);
    ASSERT_EQ(ekf.landmark_count(), 3u);
    EXPECT_GT(ekf.landmarks()[0].position.x_m, 0.2);
    EXPECT_EQ(ekf.landmarks()[2].sensor_id, 12u);
    EXPECT_FALSE(ekf.landmarks()[1].seen_last_update);
    // Without an id the observation is gated as usual.
    const LandmarkObservation anonymous[] = {{0.0, 0.3}};
    auto g = ekf.update_landmarks(anonymous);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->created, 0u);
}

TEST(EkfSlamTest, RangeFlagsOverrideTheDistanceRule) {
    EkfConfig c = quiet_config();
    c.landmark_noise = {0.04, 0.002, 0.1};
    const double pose_var = small_cov()(0, 0);
    EkfSlam flagged(c, {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation border_scrutable[] = {{0.08, 0.0, kNoSensorId, LandmarkRange::kScrutable}};
    ASSERT_TRUE(flagged.update_landmarks(border_scrutable));
    EXPECT_NEAR(flagged.landmarks()[0].covariance(0, 0) - pose_var, uniform_variance(0.002), 1e-9);
    EkfSlam visible(c, {0.0, 0.0, 0.0}, small_cov());
    const LandmarkObservation close_visible[] = {{0.03, 0.0, kNoSensorId, LandmarkRange::kVisible}};
    ASSERT_TRUE(visible.update_landmarks(close_visible));
    EXPECT_NEAR(visible.landmarks()[0].covariance(0, 0) - pose_var, uniform_variance(0.04), 1e-9);
}

// ---- Consistency on synthetic trajectories with known uniform noise --------------------------------------

struct Noise {
    double odom_v;
    double odom_omega;
    double position;
    double heading;  ///< 0: the position sensor reports no heading
    double landmark_visible;
    double landmark_scrutable;
};

constexpr Noise kLowDrift{0.01, 0.05, 0.005, 0.0, 0.02, 0.002};
constexpr Noise kHighDrift{0.01, 0.05, 0.05, 0.0, 0.04, 0.04};
// The simulator's default amplitudes (scenarios/README.md): high drift, and low drift derived from it.
constexpr Noise kSimHighDrift{0.03, 0.30, 0.10, 0.20, 0.10, 0.10};
constexpr Noise kSimLowDrift{0.003, 0.03, 0.01, 0.02, 0.05, 0.005};

struct ConsistencyCase {
    const char* name;
    Noise noise;
    ObservationFrame frame;
    uint64_t seed;
    bool sensor_ids = false;  ///< landmarks identified by the sensor, with in/out-of-scrutable-range flags
    double visible_m = 0.3;
    double scrutable_m = 0.1;
};

/// Counts over one or more synthetic trajectories.
struct ConsistencyStats {
    int steps = 0;
    int pose_inside[3] = {0, 0, 0};  ///< steps with |error| <= 3 sigma, for x, y, yaw
    int landmark_steps = 0;          ///< landmark coordinates checked (2 per landmark per step)
    int landmark_inside = 0;
};

/// Drives a robot for kSteps ticks through ten landmarks with uniform noise of the stated amplitudes, runs the
/// filter on its noisy odometry and sensors, and counts the steps whose errors are inside 3 sigma.
void run_trajectory(const ConsistencyCase& tc, uint64_t seed, ConsistencyStats& stats) {
    Rng rng(seed);
    const double kVisible = tc.visible_m;
    const double kScrutable = tc.scrutable_m;
    constexpr double kDt = 0.1;
    constexpr int kSteps = 4000;

    // Ten landmarks at least 0.4 m apart inside a 2 m x 2 m arena.
    std::vector<Eigen::Vector2d> landmarks;
    while (landmarks.size() < 10) {
        const Eigen::Vector2d c(rng.uniform(0.2, 1.8), rng.uniform(0.2, 1.8));
        bool ok = true;
        for (const auto& l : landmarks) ok = ok && (l - c).norm() >= 0.4;
        if (ok) landmarks.push_back(c);
    }

    EkfConfig cfg;  // default process noise floor
    cfg.odom_v_amplitude_mps = tc.noise.odom_v;
    cfg.odom_omega_amplitude_radps = tc.noise.odom_omega;
    cfg.position_amplitude_m = tc.noise.position;
    cfg.landmark_noise = {tc.noise.landmark_visible, tc.noise.landmark_scrutable, kScrutable};
    cfg.frame = tc.frame;
    cfg.heading_amplitude_rad = tc.noise.heading;
    if (tc.sensor_ids) cfg.association = AssociationMode::kSensorId;

    // The true start differs from the filter's by a draw inside its initial uncertainty.
    const Eigen::Vector3d sigma0(0.01, 0.01, 0.05);
    double tx = 1.0 + rng.uniform(-1, 1) * sigma0(0);
    double ty = 1.0 + rng.uniform(-1, 1) * sigma0(1);
    double tyaw = rng.uniform(-1, 1) * sigma0(2);
    EkfSlam ekf(cfg, {1.0, 1.0, 0.0}, Eigen::Matrix3d(sigma0.cwiseAbs2().asDiagonal()));

    std::vector<bool> visited(landmarks.size(), false);
    for (int step = 0; step < kSteps; ++step) {
        // Commanded motion: wander, and turn toward the centre near the walls, within an e-puck-like limit.
        const double v = 0.08;
        double omega = 0.6 * std::sin(0.013 * step) + rng.uniform(-0.3, 0.3);
        if (tx < 0.25 || tx > 1.75 || ty < 0.25 || ty > 1.75) {
            omega = 2.0 * wrap_angle(std::atan2(1.0 - ty, 1.0 - tx) - tyaw);
        }
        omega = std::clamp(omega, -2.0, 2.0);
        // Exact arc integration of the true motion.
        if (std::abs(omega) > 1e-9) {
            tx += v / omega * (std::sin(tyaw + omega * kDt) - std::sin(tyaw));
            ty += v / omega * (std::cos(tyaw) - std::cos(tyaw + omega * kDt));
        } else {
            tx += v * kDt * std::cos(tyaw);
            ty += v * kDt * std::sin(tyaw);
        }
        tyaw = wrap_angle(tyaw + omega * kDt);

        const OdometryInput u{v + rng.uniform(-1, 1) * cfg.odom_v_amplitude_mps,
                              omega + rng.uniform(-1, 1) * cfg.odom_omega_amplitude_radps, kDt};
        ASSERT_TRUE(ekf.predict(u));
        PositionReading z{tx + rng.uniform(-1, 1) * cfg.position_amplitude_m,
                          ty + rng.uniform(-1, 1) * cfg.position_amplitude_m, std::nullopt};
        if (tc.noise.heading > 0.0) z.yaw_rad = wrap_angle(tyaw + rng.uniform(-1, 1) * tc.noise.heading);
        ASSERT_TRUE(ekf.update_position(z));
        std::vector<LandmarkObservation> obs;
        const double c = std::cos(tyaw), s = std::sin(tyaw);
        for (size_t li = 0; li < landmarks.size(); ++li) {
            const Eigen::Vector2d& l = landmarks[li];
            const double dx = l(0) - tx, dy = l(1) - ty;
            const double d = std::hypot(dx, dy);
            if (d > kVisible) continue;
            visited[li] = true;
            const double a = d <= kScrutable ? tc.noise.landmark_scrutable : tc.noise.landmark_visible;
            double ox = dx, oy = dy;
            if (tc.frame == ObservationFrame::kRobot) {
                ox = c * dx + s * dy;
                oy = -s * dx + c * dy;
            }
            LandmarkObservation o{ox + rng.uniform(-1, 1) * a, oy + rng.uniform(-1, 1) * a};
            if (tc.sensor_ids) {
                o.sensor_id = static_cast<uint32_t>(100 + li);
                o.range = d <= kScrutable ? LandmarkRange::kScrutable : LandmarkRange::kVisible;
            }
            obs.push_back(o);
        }
        ASSERT_TRUE(ekf.update_landmarks(obs));

        const Eigen::Matrix3d p = ekf.pose_covariance();
        const double err[3] = {ekf.pose().x_m - tx, ekf.pose().y_m - ty, wrap_angle(ekf.pose().yaw_rad - tyaw)};
        ++stats.steps;
        for (int k = 0; k < 3; ++k) stats.pose_inside[k] += std::abs(err[k]) <= 3.0 * std::sqrt(p(k, k)) ? 1 : 0;
        for (const LandmarkEstimate& e : ekf.landmarks()) {
            // The true landmark nearest the estimate (association is the filter's business, not the test's).
            double best = INFINITY;
            Eigen::Vector2d truth;
            for (const auto& l : landmarks) {
                const double d = (l - Eigen::Vector2d(e.position.x_m, e.position.y_m)).norm();
                if (d < best) {
                    best = d;
                    truth = l;
                }
            }
            for (int k = 0; k < 2; ++k) {
                ++stats.landmark_steps;
                const double ek = (k == 0 ? e.position.x_m : e.position.y_m) - truth(k);
                stats.landmark_inside += std::abs(ek) <= 3.0 * std::sqrt(e.covariance(k, k)) ? 1 : 0;
            }
        }
        ASSERT_TRUE(ekf.covariance().allFinite());
    }
    // Every landmark the robot came across was mapped exactly once.
    std::vector<int> matched(landmarks.size(), 0);
    for (const LandmarkEstimate& e : ekf.landmarks()) {
        for (size_t li = 0; li < landmarks.size(); ++li) {
            if ((landmarks[li] - Eigen::Vector2d(e.position.x_m, e.position.y_m)).norm() < 0.05) ++matched[li];
        }
    }
    const auto seen = static_cast<size_t>(std::count(visited.begin(), visited.end(), true));
    EXPECT_GE(seen, 4u) << tc.name << " seed " << seed;
    EXPECT_EQ(ekf.landmark_count(), seen) << tc.name << " seed " << seed;
    for (size_t li = 0; li < landmarks.size(); ++li) {
        EXPECT_EQ(matched[li], visited[li] ? 1 : 0) << tc.name << " seed " << seed << " landmark " << li;
    }
    // And it converged: the final position error is small against the sensor noise.
    EXPECT_LT(std::hypot(ekf.pose().x_m - tx, ekf.pose().y_m - ty), 3.0 * tc.noise.position + 0.01) << tc.name;
}

class EkfConsistencyTest : public ::testing::TestWithParam<ConsistencyCase> {};

TEST_P(EkfConsistencyTest, ErrorsStayInsideThreeSigmaInAtLeast99PercentOfSteps) {
    const ConsistencyCase& tc = GetParam();
    // Five trajectories of 4,000 steps each: filter errors are strongly correlated in time, so one trajectory
    // holds only a few independent excursions; pooling five makes the 99% criterion a statement about the
    // filter rather than about one stretch of luck.
    ConsistencyStats stats;
    for (uint64_t k = 1; k <= 5; ++k) {
        run_trajectory(tc, tc.seed * 1000 + k, stats);
        if (::testing::Test::HasFatalFailure()) return;
    }
    for (int k = 0; k < 3; ++k) {
        EXPECT_GE(stats.pose_inside[k], 0.99 * stats.steps) << tc.name << " component "
                                                            << "xyz"[k];
        RecordProperty(std::string("pose_inside_permille_") + "xyz"[k], 1000 * stats.pose_inside[k] / stats.steps);
    }
    ASSERT_GT(stats.landmark_steps, 0);
    EXPECT_GE(stats.landmark_inside, 0.99 * stats.landmark_steps) << tc.name;
    RecordProperty("landmark_inside_permille", static_cast<int>(1000LL * stats.landmark_inside / stats.landmark_steps));
}

INSTANTIATE_TEST_SUITE_P(
    Trajectories, EkfConsistencyTest,
    ::testing::Values(
        ConsistencyCase{"low_drift_robot_frame", kLowDrift, ObservationFrame::kRobot, 1},
        ConsistencyCase{"low_drift_robot_frame_2", kLowDrift, ObservationFrame::kRobot, 2},
        ConsistencyCase{"high_drift_robot_frame", kHighDrift, ObservationFrame::kRobot, 3},
        ConsistencyCase{"high_drift_robot_frame_2", kHighDrift, ObservationFrame::kRobot, 4},
        ConsistencyCase{"low_drift_world_frame", kLowDrift, ObservationFrame::kWorld, 5},
        ConsistencyCase{"high_drift_world_frame", kHighDrift, ObservationFrame::kWorld, 6},
        ConsistencyCase{"sim_low_drift_ids", kSimLowDrift, ObservationFrame::kRobot, 7, true, 0.4, 0.15},
        ConsistencyCase{"sim_high_drift_ids", kSimHighDrift, ObservationFrame::kRobot, 8, true, 0.4, 0.15},
        ConsistencyCase{"sim_low_drift_gated", kSimLowDrift, ObservationFrame::kRobot, 9, false, 0.4, 0.15}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace swarm::robots
