#include "robots/navigation/navigation_grf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "robots/common/rng.hpp"

namespace swarm::robots {
namespace {

/// The exact GP variance of eq. (7) over all points, with the same kernel and nugget.
double exact_variance(const std::vector<Point2>& pts, Point2 x, const GrfConfig& c) {
    const auto n = static_cast<Eigen::Index>(pts.size());
    const double inv = 1.0 / (2.0 * c.length_scale_m * c.length_scale_m);
    Eigen::MatrixXd cov(n, n);
    Eigen::VectorXd k(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        k(i) = std::exp(-distance_sq(x, pts[static_cast<size_t>(i)]) * inv);
        for (Eigen::Index j = 0; j < n; ++j) {
            cov(i, j) = std::exp(-distance_sq(pts[static_cast<size_t>(i)], pts[static_cast<size_t>(j)]) * inv);
        }
        cov(i, i) += c.noise_variance;
    }
    return 1.0 - k.dot(cov.llt().solve(k));
}

TEST(NavigationGrfTest, EmptyFieldIsThePrior) {
    NavigationGrf grf;
    const GrfSample s = grf.sample({1.0, 1.0});
    EXPECT_EQ(s.variance, 1.0);
    EXPECT_EQ(s.grad_x, 0.0);
    EXPECT_EQ(s.grad_y, 0.0);
    EXPECT_EQ(s.neighbours, 0u);
}

TEST(NavigationGrfTest, RejectsNonFinitePointsAndQueries) {
    NavigationGrf grf;
    EXPECT_FALSE(grf.add_point({std::nan(""), 0.0}));
    EXPECT_TRUE(grf.add_point({1.0, 1.0}));
    EXPECT_EQ(grf.size(), 1u);
    EXPECT_EQ(grf.sample({INFINITY, 0.0}).variance, 1.0);
    grf.clear();
    EXPECT_EQ(grf.size(), 0u);
    EXPECT_EQ(grf.sample({1.0, 1.0}).variance, 1.0);
}

TEST(NavigationGrfTest, MatchesTheExactGpWhenAllPointsAreNeighbours) {
    GrfConfig c;
    c.length_scale_m = 0.3;
    c.max_neighbours = 64;
    c.radius_scales = 100.0;  // everything is within the radius
    NavigationGrf grf(c);
    Rng rng(3);
    std::vector<Point2> pts;
    for (int i = 0; i < 40; ++i) {
        pts.push_back({rng.uniform(0, 2), rng.uniform(0, 2)});
        grf.add_point(pts.back());
    }
    for (int q = 0; q < 50; ++q) {
        const Point2 x{rng.uniform(-0.5, 2.5), rng.uniform(-0.5, 2.5)};
        const GrfSample s = grf.sample(x);
        EXPECT_NEAR(s.variance, exact_variance(pts, x, c), 1e-9);
        EXPECT_EQ(s.neighbours, 40u);
    }
}

TEST(NavigationGrfTest, VarianceIsLowNearReportsAndOneFarAway) {
    NavigationGrf grf;
    grf.add_point({0.5, 0.5});
    EXPECT_LT(grf.sample({0.5, 0.5}).variance, 0.01);
    EXPECT_GT(grf.sample({0.7, 0.5}).variance, grf.sample({0.55, 0.5}).variance);
    EXPECT_EQ(grf.sample({1.9, 1.9}).variance, 1.0);  // beyond the 3 l radius
}

TEST(NavigationGrfTest, GradientMatchesFiniteDifferencesAndPointsAwayFromReports) {
    GrfConfig c;
    c.radius_scales = 100.0;
    NavigationGrf grf(c);
    const std::vector<Point2> pts = {{0.4, 0.5}, {0.6, 0.55}, {0.5, 0.3}, {0.9, 0.9}};
    for (const Point2& p : pts) grf.add_point(p);
    const double h = 1e-6;
    for (const Point2 x : {Point2{0.7, 0.4}, Point2{0.3, 0.8}, Point2{1.2, 1.0}}) {
        const GrfSample s = grf.sample(x);
        const double fx = (grf.sample({x.x_m + h, x.y_m}).variance - grf.sample({x.x_m - h, x.y_m}).variance) / (2 * h);
        const double fy = (grf.sample({x.x_m, x.y_m + h}).variance - grf.sample({x.x_m, x.y_m - h}).variance) / (2 * h);
        EXPECT_NEAR(s.grad_x, fx, 1e-5);
        EXPECT_NEAR(s.grad_y, fy, 1e-5);
    }
    // East of a lone report the variance grows eastward.
    NavigationGrf one;
    one.add_point({1.0, 1.0});
    const GrfSample s = one.sample({1.2, 1.0});
    EXPECT_GT(s.grad_x, 0.0);
    EXPECT_NEAR(s.grad_y, 0.0, 1e-12);
}

/// The exact GP over all points, factorised once.
class ExactGp {
  public:
    ExactGp(std::vector<Point2> pts, const GrfConfig& c)
        : pts_(std::move(pts)), inv_(1.0 / (2.0 * c.length_scale_m * c.length_scale_m)) {
        const auto n = static_cast<Eigen::Index>(pts_.size());
        Eigen::MatrixXd cov(n, n);
        for (Eigen::Index i = 0; i < n; ++i) {
            for (Eigen::Index j = 0; j < n; ++j) {
                cov(i, j) = std::exp(-distance_sq(pts_[static_cast<size_t>(i)], pts_[static_cast<size_t>(j)]) * inv_);
            }
            cov(i, i) += c.noise_variance;
        }
        llt_.compute(cov);
    }

    /// Variance and gradient at x.
    GrfSample sample(Point2 x) const {
        const auto n = static_cast<Eigen::Index>(pts_.size());
        Eigen::VectorXd k(n);
        for (Eigen::Index i = 0; i < n; ++i) k(i) = std::exp(-distance_sq(x, pts_[static_cast<size_t>(i)]) * inv_);
        const Eigen::VectorXd a = llt_.solve(k);
        GrfSample s;
        s.variance = 1.0 - k.dot(a);
        for (Eigen::Index i = 0; i < n; ++i) {
            s.grad_x += 4.0 * inv_ * a(i) * k(i) * (x.x_m - pts_[static_cast<size_t>(i)].x_m);
            s.grad_y += 4.0 * inv_ * a(i) * k(i) * (x.y_m - pts_[static_cast<size_t>(i)].y_m);
        }
        return s;
    }

  private:
    std::vector<Point2> pts_;
    double inv_;
    Eigen::LLT<Eigen::MatrixXd> llt_;
};

struct LayoutCase {
    const char* name;
    double max_x_m;  ///< reports fill [0, max_x] x [0, 2]
    double variance_tolerance;
};

class LocalGpTest : public ::testing::TestWithParam<LayoutCase> {};

TEST_P(LocalGpTest, TracksTheExactGpOverAThousandReports) {
    const LayoutCase& tc = GetParam();
    const GrfConfig c;  // defaults: l = 0.3, 48 neighbours within 3 l
    NavigationGrf grf(c);
    Rng rng(8);
    std::vector<Point2> pts;
    for (int i = 0; i < 1000; ++i) {
        pts.push_back({rng.uniform(0, tc.max_x_m), rng.uniform(0, 2)});
        grf.add_point(pts.back());
    }
    const ExactGp exact(pts, c);
    double worst = 0.0;
    int steep = 0;
    for (int q = 0; q < 150; ++q) {
        const Point2 x{rng.uniform(0, 2), rng.uniform(0, 2)};
        const GrfSample s = grf.sample(x);
        const GrfSample e = exact.sample(x);
        EXPECT_LE(s.neighbours, c.max_neighbours);
        worst = std::max(worst, std::abs(s.variance - e.variance));
        const double norm = std::hypot(e.grad_x, e.grad_y);
        if (norm > 0.1) {
            ++steep;
            const double cosine = (e.grad_x * s.grad_x + e.grad_y * s.grad_y) / (norm * std::hypot(s.grad_x, s.grad_y));
            EXPECT_GT(cosine, 0.99) << "at (" << x.x_m << ", " << x.y_m << ")";
        }
    }
    EXPECT_LT(worst, tc.variance_tolerance);
    if (tc.max_x_m < 2.0) {
        EXPECT_GT(steep, 20);
    }
}

INSTANTIATE_TEST_SUITE_P(Layouts, LocalGpTest,
                         ::testing::Values(LayoutCase{"west_half", 1.0, 0.15}, LayoutCase{"whole_arena", 2.0, 1e-3}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(NavigationGrfTest, ResultDoesNotDependOnTheGridOrInsertionCoincidences) {
    // Two identical fields give bit-identical samples; a duplicate point is harmless (the nugget).
    NavigationGrf a, b;
    Rng rng(12);
    for (int i = 0; i < 300; ++i) {
        const Point2 p{rng.uniform(0, 2), rng.uniform(0, 2)};
        a.add_point(p);
        b.add_point(p);
    }
    a.add_point({1.0, 1.0});
    a.add_point({1.0, 1.0});
    b.add_point({1.0, 1.0});
    b.add_point({1.0, 1.0});
    for (int q = 0; q < 20; ++q) {
        const Point2 x{rng.uniform(0, 2), rng.uniform(0, 2)};
        const GrfSample sa = a.sample(x), sb = b.sample(x);
        EXPECT_EQ(sa.variance, sb.variance);
        EXPECT_EQ(sa.grad_x, sb.grad_x);
        EXPECT_TRUE(std::isfinite(sa.variance));
    }
}

}  // namespace
}  // namespace swarm::robots
