#include "contracts/task_tree/grf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "tests/contracts/task_tree/reference.hpp"

namespace swarm::contracts::task_tree {
namespace {

using reference::to_double;

// A clustering-scale field: length scale 5 cm (l = 2.5e9 um^2), local cells of 30 cm.
constexpr int64_t kL = 2'500'000'000;

GrfParams params() { return *make_grf_params(kL); }

std::vector<Point> random_points(size_t n, int64_t side_um, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int64_t> u(0, side_um);
    std::vector<Point> pts;
    for (size_t i = 0; i < n; ++i) pts.push_back({u(rng), u(rng)});
    return pts;
}

TEST(GrfParamsTest, DerivesLengthScaleAndCell) {
    const GrfParams p = params();
    EXPECT_EQ(p.sigma_um, 50'000);
    EXPECT_EQ(p.cell_um, 300'000);
    EXPECT_EQ(p.noise, kDefaultNoise);
    // A non-square l rounds the cell side up: ceil(6 sqrt(2)) = 9.
    EXPECT_EQ(make_grf_params(2)->cell_um, 9);
}

TEST(GrfParamsTest, RejectsOutOfRange) {
    EXPECT_EQ(make_grf_params(0).error(), MathError::invalid_params);
    EXPECT_EQ(make_grf_params(-5).error(), MathError::invalid_params);
    EXPECT_EQ(make_grf_params(kMaxLengthScaleSqUm2 + 1).error(), MathError::invalid_params);
    EXPECT_EQ(make_grf_params(kL, Fixed48{}).error(), MathError::invalid_params);
    EXPECT_EQ(make_grf_params(kL, Fixed48::from_raw(Fixed48::kOneRaw + 1)).error(), MathError::invalid_params);
    EXPECT_TRUE(make_grf_params(kMaxLengthScaleSqUm2).has_value());
}

TEST(RbfKernelTest, MatchesEquationEight) {
    const GrfParams p = params();
    EXPECT_EQ(rbf_kernel(p, {7, 9}, {7, 9}), Fixed48::one());
    double worst = 0;
    for (int64_t d = 0; d <= 600'000; d += 997) {
        const Point a{-123'456, 10}, b{-123'456 + d, 10 + d / 3};
        const double got = to_double(rbf_kernel(p, a, b));
        worst = std::max(worst, std::abs(got - reference::kernel(p, a, b)));
        EXPECT_EQ(rbf_kernel(p, a, b), rbf_kernel(p, b, a));
    }
    std::printf("kernel max abs error vs exp(): %.3g\n", worst);
    EXPECT_LT(worst, 1e-14);
    // Beyond sqrt(80 l) the kernel is an exact 0 (exp(-40) is below Q16.48's resolution).
    EXPECT_EQ(rbf_kernel(p, {0, 0}, {kMaxCoordinateUm, -kMaxCoordinateUm}), Fixed48{});
    EXPECT_EQ(rbf_kernel(p, {0, 0}, {450'000, 0}), Fixed48{});
}

TEST(LocalGrfTest, EmptyFieldHasUnitVariance) {
    LocalGrf g(params());
    EXPECT_EQ(*g.variance({1, 2}), Fixed48::one());
    const FieldSample s = *g.sample({1, 2});
    EXPECT_EQ(s.variance, Fixed48::one());
    EXPECT_EQ(s.down_x, 0);
    EXPECT_EQ(s.down_y, 0);
}

TEST(LocalGrfTest, SinglePointVariance) {
    const GrfParams p = params();
    LocalGrf g(p);
    ASSERT_EQ(*g.insert({100, 200}), 0u);
    const double n = to_double(p.noise);
    EXPECT_NEAR(to_double(*g.variance({100, 200})), 1 - 1 / (1 + n), 1e-14);
    const double k = std::exp(-0.5);
    EXPECT_NEAR(to_double(*g.variance({100 + 50'000, 200})), 1 - k * k / (1 + n), 1e-13);
}

TEST(LocalGrfTest, RejectsOutOfRangeCoordinates) {
    LocalGrf g(params());
    EXPECT_EQ(g.insert({kMaxCoordinateUm + 1, 0}).error(), MathError::coordinate_out_of_range);
    EXPECT_EQ(g.variance({0, -kMaxCoordinateUm - 1}).error(), MathError::coordinate_out_of_range);
    EXPECT_EQ(g.variance_reduction({0, 0}, {INT64_MAX, 0}).error(), MathError::coordinate_out_of_range);
    EXPECT_EQ(g.size(), 0u);
    EXPECT_TRUE(g.insert({kMaxCoordinateUm, -kMaxCoordinateUm}).has_value());
}

TEST(LocalGrfTest, NeighbourSetCoversTheLocalRadius) {
    const GrfParams p = params();
    LocalGrf g(p);
    for (const Point& q : random_points(400, 2'000'000, 3)) ASSERT_TRUE(g.insert(q).has_value());
    for (const Point& x : random_points(50, 2'000'000, 4)) {
        const std::vector<uint32_t> nb = g.neighbours(x);
        ASSERT_TRUE(std::is_sorted(nb.begin(), nb.end()));
        for (uint32_t id : g.within(x, p.cell_um))
            EXPECT_TRUE(std::binary_search(nb.begin(), nb.end(), id));
    }
}

// The fixed-point field against the double model of the same definition (same neighbour sets and order).
TEST(LocalGrfTest, VarianceMatchesSameDefinitionReference) {
    const GrfParams p = params();
    const std::vector<Point> pts = random_points(2000, 2'000'000, 11);
    LocalGrf g(p);
    for (const Point& q : pts) ASSERT_TRUE(g.insert(q).has_value());
    double worst = 0;
    for (const Point& x : random_points(100, 2'000'000, 12)) {
        const reference::Chol c = reference::build(p, reference::local_set(p, pts, x));
        worst = std::max(worst, std::abs(to_double(*g.variance(x)) - c.variance(p, x)));
    }
    std::printf("local GP variance, Q16.48 vs double (same definition), 2000 points: max abs error %.3g\n", worst);
    EXPECT_LT(worst, 1e-11);
}

// The local GP against the full GP over every point (DESIGN.md: 2e-4..2e-3 for a 5-6 length-scale radius).
TEST(LocalGrfTest, LocalGpApproximatesFullGp) {
    const GrfParams p = params();
    const std::vector<Point> pts = random_points(800, 1'200'000, 21);
    LocalGrf g(p);
    for (const Point& q : pts) ASSERT_TRUE(g.insert(q).has_value());
    const reference::Chol full = reference::build(p, pts);
    double worst = 0;
    for (const Point& x : random_points(200, 1'200'000, 22))
        worst = std::max(worst, std::abs(to_double(*g.variance(x)) - full.variance(p, x)));
    std::printf("local GP vs full GP, 800 points: max abs variance error %.3g\n", worst);
    EXPECT_LT(worst, 2e-3);
}

TEST(LocalGrfTest, VarianceReductionMatchesReferenceAndInsert) {
    const GrfParams p = params();
    std::vector<Point> pts = random_points(600, 1'000'000, 31);
    LocalGrf g(p);
    for (const Point& q : pts) ASSERT_TRUE(g.insert(q).has_value());
    double worst_ref = 0, worst_insert = 0;
    std::mt19937_64 rng(32);
    std::uniform_int_distribution<int64_t> off(-200'000, 200'000);
    for (const Point& x : random_points(40, 1'000'000, 33)) {
        const Point q{x.x_um + off(rng), x.y_um + off(rng)};
        const double red = to_double(*g.variance_reduction(x, q));
        const reference::Chol c = reference::build(p, reference::local_set(p, pts, x));
        worst_ref = std::max(worst_ref, std::abs(red - c.reduction(p, x, q)));
        // Inserting q appends it last to x's factor, so the reduction is exactly before - after (up to rounding).
        const double before = to_double(*g.variance(x));
        ASSERT_TRUE(g.insert(q).has_value());
        pts.push_back(q);
        const double after = to_double(*g.variance(x));
        worst_insert = std::max(worst_insert, std::abs(red - (before - after)));
    }
    std::printf("variance reduction: max abs error vs double %.3g, vs before-after %.3g\n", worst_ref, worst_insert);
    EXPECT_LT(worst_ref, 1e-11);
    EXPECT_LT(worst_insert, 1e-11);
}

TEST(LocalGrfTest, ReductionOutsideTheBlockIsZero) {
    LocalGrf g(params());
    ASSERT_TRUE(g.insert({0, 0}).has_value());
    EXPECT_EQ(*g.variance_reduction({0, 0}, {1'000'000, 0}), Fixed48{});
    EXPECT_GT(*g.variance_reduction({0, 0}, {10'000, 0}), Fixed48{});
}

TEST(LocalGrfTest, DescentDirectionMatchesReference) {
    const GrfParams p = params();
    const std::vector<Point> pts = random_points(300, 800'000, 41);
    LocalGrf g(p);
    for (const Point& q : pts) ASSERT_TRUE(g.insert(q).has_value());
    double worst = 0, worst_var = 0;
    const double scale = static_cast<double>(Fixed48::kOneRaw);
    for (const Point& x : random_points(60, 800'000, 42)) {
        const FieldSample s = *g.sample(x);
        const reference::Chol c = reference::build(p, reference::local_set(p, pts, x));
        const auto [rx, ry] = c.step(p, x);
        worst = std::max({worst, std::abs(static_cast<double>(s.down_x) / scale - rx),
                          std::abs(static_cast<double>(s.down_y) / scale - ry)});
        worst_var = std::max(worst_var, std::abs(to_double(s.variance) - c.variance(p, x)));
    }
    std::printf("descent direction (-l/2 grad variance): max abs difference vs double %.3g um\n", worst);
    EXPECT_LT(worst, 1e-6);
    EXPECT_LT(worst_var, 1e-11);
}

TEST(LocalGrfTest, DescentPointsTowardsAnIsolatedReport) {
    LocalGrf g(params());
    ASSERT_TRUE(g.insert({0, 0}).has_value());
    const FieldSample s = *g.sample({30'000, -40'000});
    EXPECT_LT(s.down_x, 0);
    EXPECT_GT(s.down_y, 0);
    // -(l/2) grad of 1 - k^2 / (1 + noise) is k^2 (p - x) / (1 + noise).
    const double k2 = std::exp(-(30'000.0 * 30'000 + 40'000.0 * 40'000) / 2'500'000'000.0);
    EXPECT_NEAR(static_cast<double>(s.down_x) / static_cast<double>(Fixed48::kOneRaw),
                -30'000 * k2 / (1 + to_double(kDefaultNoise)), 1e-6);
}

// The cache is a pure function of the stored points: a field queried while it grew gives the same bits as
// one built without queries.
TEST(LocalGrfTest, CacheIsAPureFunctionOfThePoints) {
    const GrfParams p = params();
    const std::vector<Point> pts = random_points(500, 1'000'000, 51);
    const std::vector<Point> queries = random_points(30, 1'000'000, 52);
    LocalGrf a(p), b(p);
    for (size_t i = 0; i < pts.size(); ++i) {
        ASSERT_TRUE(a.insert(pts[i]).has_value());
        if (i % 37 == 0) (void)a.variance(queries[i % queries.size()]);
    }
    for (const Point& q : pts) ASSERT_TRUE(b.insert(q).has_value());
    for (const Point& x : queries) {
        EXPECT_EQ(a.variance(x)->raw(), b.variance(x)->raw());
        const FieldSample sa = *a.sample(x), sb = *b.sample(x);
        EXPECT_EQ(sa.down_x, sb.down_x);
        EXPECT_EQ(sa.down_y, sb.down_y);
    }
}

}  // namespace
}  // namespace swarm::contracts::task_tree
