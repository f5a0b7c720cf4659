#include "contracts/task_tree/clustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

namespace swarm::contracts::task_tree {
namespace {

constexpr int64_t kL = 2'500'000'000;  // length scale 5 cm

GrfParams params() { return *make_grf_params(kL); }

/// Three clouds of 30 reports (1 cm Gaussian noise) around well-separated landmarks, interleaved as robots
/// would report them.
std::vector<Point> three_clouds(uint64_t seed) {
    const Point centres[3] = {{300'000, 300'000}, {1'500'000, 400'000}, {900'000, 1'600'000}};
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 10'000.0);
    std::vector<Point> pts;
    for (int i = 0; i < 30; ++i)
        for (const Point& c : centres)
            pts.push_back({c.x_um + static_cast<int64_t>(noise(rng)), c.y_um + static_cast<int64_t>(noise(rng))});
    return pts;
}

GrfClustering cluster_all(const std::vector<Point>& pts) {
    GrfClustering c(params());
    for (const Point& p : pts) EXPECT_TRUE(c.insert(p).has_value());
    return c;
}

TEST(GrfClusteringTest, ThreeSeparatedCloudsGiveThreeClusters) {
    const GrfClustering c = cluster_all(three_clouds(1));
    const auto clusters = c.clusters();
    ASSERT_EQ(clusters.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
        ASSERT_EQ(clusters[k].size(), 30u);
        for (uint32_t id : clusters[k]) EXPECT_EQ(id % 3, k);  // cloud k holds the ids with id % 3 == k
    }
    EXPECT_EQ(*c.cluster_of(4), clusters[1]);
}

TEST(GrfClusteringTest, DescentsConvergeInsideEachCloud) {
    const std::vector<Point> pts = three_clouds(1);
    const GrfClustering c = cluster_all(pts);
    int64_t spread_start = 0, spread_end = 0;
    for (uint32_t a = 0; a < pts.size(); ++a) {
        for (uint32_t b = a + 3; b < pts.size(); b += 3) {  // same cloud
            spread_start = std::max<int64_t>(spread_start, std::llabs(pts[a].x_um - pts[b].x_um));
            spread_end = std::max<int64_t>(spread_end, std::llabs(c.end_point(a).x_um - c.end_point(b).x_um));
        }
    }
    std::printf("cloud x-spread: reports %lld um, descent end points %lld um\n", static_cast<long long>(spread_start),
                static_cast<long long>(spread_end));
    // The descents pull each cloud together, to within the link tolerance. They do not meet in one point:
    // with a small noise term the variance has shallow local minima near individual reports.
    EXPECT_GT(spread_start, 20'000);
    EXPECT_LT(spread_end, spread_start / 2);
    EXPECT_LT(spread_end, c.tolerance_um());
}

TEST(GrfClusteringTest, ThreeCloudsForManySeeds) {
    for (uint64_t seed = 2; seed < 8; ++seed) EXPECT_EQ(cluster_all(three_clouds(seed)).clusters().size(), 3u) << seed;
}

TEST(GrfClusteringTest, SinglePointIsItsOwnCluster) {
    GrfClustering c(params());
    ASSERT_EQ(*c.insert({123, -456}), 0u);
    EXPECT_EQ(c.end_point(0), (Point{123, -456}));
    EXPECT_EQ(c.clusters(), (std::vector<std::vector<uint32_t>>{{0}}));
    EXPECT_EQ(c.cluster_of(1).error(), MathError::unknown_report);
}

TEST(GrfClusteringTest, IsolatedOutlierStaysApart) {
    std::vector<Point> pts = three_clouds(9);
    pts.push_back({1'900'000, 1'900'000});
    const GrfClustering c = cluster_all(pts);
    EXPECT_EQ(c.clusters().size(), 4u);
    EXPECT_EQ(*c.cluster_of(90), (std::vector<uint32_t>{90}));
}

TEST(GrfClusteringTest, DenseLineIsOneCluster) {
    // 25 reports 1 cm apart along a 24 cm segment: the field has one valley, every descent ends in it.
    std::vector<Point> pts;
    for (int i = 0; i < 25; ++i) pts.push_back({500'000 + i * 10'000, 500'000 + i * 5'000});
    const GrfClustering c = cluster_all(pts);
    EXPECT_EQ(c.clusters().size(), 1u);
}

TEST(GrfClusteringTest, SparseLineSplitsIntoSingletons) {
    // 10 reports 8 length scales apart along a line: nothing is shared, every report is its own cluster.
    std::vector<Point> pts;
    for (int i = 0; i < 10; ++i) pts.push_back({i * 400'000, 0});
    const GrfClustering c = cluster_all(pts);
    EXPECT_EQ(c.clusters().size(), 10u);
    for (uint32_t i = 0; i < 10; ++i) EXPECT_EQ(c.end_point(i), pts[i]);
}

// The contract's undo path: an insert followed by pop_back leaves exactly the state before it, also with the
// neighbour and redescent caps the contract uses; later inserts then give the same bits as never inserting.
TEST(GrfClusteringTest, PopBackUndoesAnInsertExactly) {
    GrfParams g = params();
    g.neighbour_cap = 16;
    const std::vector<Point> pts = three_clouds(9);
    GrfClustering a(g, 24, 12'500, 2), b(g, 24, 12'500, 2);
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
        ASSERT_TRUE(a.insert(pts[i]));
        ASSERT_TRUE(b.insert(pts[i]));
        if (i % 5 == 0) {
            GrfClustering::Undo u;
            ASSERT_TRUE(a.insert({pts[i].x_um + 3'000, pts[i].y_um - 2'000}, &u));
            a.pop_back(u);
        }
    }
    ASSERT_TRUE(a.insert(pts.back()));
    ASSERT_TRUE(b.insert(pts.back()));
    ASSERT_EQ(a.size(), b.size());
    for (uint32_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.end_point(i), b.end_point(i)) << i;
    EXPECT_EQ(a.clusters(), b.clusters());
    EXPECT_EQ(a.grf().variance({800'000, 800'000})->raw(), b.grf().variance({800'000, 800'000})->raw());
}

TEST(GrfClusteringTest, RetiredReportsLeaveTheLinkage) {
    const std::vector<Point> pts = three_clouds(10);
    GrfClustering c = cluster_all(pts);
    const auto before = *c.cluster_of(0);
    ASSERT_GT(before.size(), 10u);
    c.retire(0);
    EXPECT_TRUE(c.retired(0));
    EXPECT_EQ(*c.cluster_of(0), std::vector<uint32_t>{0});
    const auto without = *c.cluster_of(before[1]);
    EXPECT_EQ(std::count(without.begin(), without.end(), 0u), 0);
    c.unretire(0);
    EXPECT_EQ(*c.cluster_of(0), before);
}

TEST(GrfClusteringTest, SameSequenceIsBitIdentical) {
    const std::vector<Point> pts = three_clouds(5);
    GrfClustering a = cluster_all(pts), b = cluster_all(pts);
    for (uint32_t i = 0; i < pts.size(); ++i) EXPECT_EQ(a.end_point(i), b.end_point(i));
    EXPECT_EQ(a.clusters(), b.clusters());
    EXPECT_EQ(a.grf().variance({800'000, 800'000})->raw(), b.grf().variance({800'000, 800'000})->raw());
}

// Chain order is canonical: another order of the same points is a different chain. The end points may differ
// by rounding (the Cholesky order changes), but the partition of well-separated clouds does not, and each
// order is itself reproducible.
TEST(GrfClusteringTest, OtherInsertionOrderIsDeterministic) {
    const std::vector<Point> pts = three_clouds(6);
    std::vector<uint32_t> perm(pts.size());
    for (uint32_t i = 0; i < perm.size(); ++i) perm[i] = i;
    std::mt19937_64 rng(7);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Point> shuffled;
    for (uint32_t i : perm) shuffled.push_back(pts[i]);
    const GrfClustering a = cluster_all(pts), b = cluster_all(shuffled), b2 = cluster_all(shuffled);
    size_t moved = 0;
    int64_t worst = 0;
    for (uint32_t j = 0; j < perm.size(); ++j) {
        EXPECT_EQ(b.end_point(j), b2.end_point(j));
        const Point ea = a.end_point(perm[j]), eb = b.end_point(j);
        if (!(ea == eb)) ++moved;
        worst = std::max<int64_t>({worst, std::llabs(ea.x_um - eb.x_um), std::llabs(ea.y_um - eb.y_um)});
    }
    std::printf("insertion order: %zu of %zu end points differ, by at most %lld um\n", moved, perm.size(),
                static_cast<long long>(worst));
    // Same partition after mapping b's indices back to a's.
    std::vector<std::vector<uint32_t>> mapped;
    for (const auto& cl : b.clusters()) {
        std::vector<uint32_t> m;
        for (uint32_t j : cl) m.push_back(perm[j]);
        std::sort(m.begin(), m.end());
        mapped.push_back(m);
    }
    std::sort(mapped.begin(), mapped.end());
    EXPECT_EQ(mapped, a.clusters());
}

TEST(GrfClusteringTest, InsertRedescendsOnlyTheTouchedRegion) {
    GrfClustering c(params());
    for (const Point& p : three_clouds(3)) ASSERT_TRUE(c.insert(p).has_value());
    const Point before = c.end_point(1);  // cloud 1
    ASSERT_TRUE(c.insert({310'000, 290'000}).has_value());  // lands in cloud 0
    EXPECT_EQ(c.last_descents(), 31u);
    EXPECT_EQ(c.end_point(1), before);
    EXPECT_EQ(c.clusters().size(), 3u);
}

TEST(ClusterCentreTest, WeightedAverageEquationFive) {
    const std::vector<Point> o = {{0, 0}, {10, -10}, {100, 7}};
    const std::vector<uint256> w = {uint256{1}, uint256{1}, uint256{2}};
    // x = (0 + 10 + 200) / 4 = 52.5 -> 53 (ties away from zero); y = (0 - 10 + 14) / 4 = 1.
    EXPECT_EQ(*cluster_centre(o, w), (Point{53, 1}));
    const std::vector<Point> neg = {{-1, -3}, {-2, -4}};
    const std::vector<uint256> one = {uint256{1}, uint256{1}};
    EXPECT_EQ(*cluster_centre(neg, one), (Point{-2, -4}));  // -1.5 -> -2, -3.5 -> -4
}

TEST(ClusterCentreTest, LargeDepositsAreExact) {
    // Deposits near 2^127 (wei-sized amounts) with coordinates near the range limit: no overflow, exact.
    const uint256 big{0, uint64_t{1} << 62, 0, 0};
    const std::vector<Point> o = {{kMaxCoordinateUm, -kMaxCoordinateUm}, {kMaxCoordinateUm - 2, -kMaxCoordinateUm}};
    const std::vector<uint256> w = {big, big};
    EXPECT_EQ(*cluster_centre(o, w), (Point{kMaxCoordinateUm - 1, -kMaxCoordinateUm}));
}

TEST(ClusterCentreTest, RejectsBadInput) {
    const std::vector<Point> o = {{0, 0}};
    EXPECT_EQ(cluster_centre(o, std::vector<uint256>{uint256{0}}).error(), MathError::zero_weight);
    EXPECT_EQ(cluster_centre({}, {}).error(), MathError::zero_weight);
    EXPECT_EQ(cluster_centre(o, std::vector<uint256>{uint256{0, 0, 1, 0}}).error(), MathError::weight_too_large);
    EXPECT_EQ(cluster_centre(std::vector<Point>{{kMaxCoordinateUm + 1, 0}}, std::vector<uint256>{uint256{1}}).error(),
              MathError::coordinate_out_of_range);
}

}  // namespace
}  // namespace swarm::contracts::task_tree
