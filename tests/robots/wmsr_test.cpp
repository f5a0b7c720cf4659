#include "robots/behaviour/wmsr.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace swarm::robots {
namespace {

TEST(WmsrTest, DiscardsTheFiveFurthestAndAveragesTheRestWithOwn) {
    const Point2 own{1.0, 1.0};
    std::vector<PeerBelief> peers = {
        {1, {1.02, 1.0}}, {2, {0.98, 1.0}}, {3, {1.0, 1.04}},                                    // close: kept
        {4, {5.0, 5.0}},  {5, {-3.0, 1.0}}, {6, {1.0, 9.0}},  {7, {2.0, 2.0}}, {8, {0.0, 3.0}},  // discarded
    };
    const Point2 m = wmsr_merge(own, peers, 5);
    EXPECT_NEAR(m.x_m, (1.0 + 1.02 + 0.98 + 1.0) / 4, 1e-12);
    EXPECT_NEAR(m.y_m, (1.0 + 1.0 + 1.0 + 1.04) / 4, 1e-12);
    // Order of the peers does not matter.
    std::reverse(peers.begin(), peers.end());
    const Point2 r = wmsr_merge(own, peers, 5);
    EXPECT_EQ(r.x_m, m.x_m);
    EXPECT_EQ(r.y_m, m.y_m);
}

TEST(WmsrTest, FiveOrFewerPeersLeaveOwnBelief) {
    const std::vector<PeerBelief> peers = {{1, {0, 0}}, {2, {1, 1}}, {3, {2, 2}}, {4, {3, 3}}, {5, {4, 4}}};
    const Point2 m = wmsr_merge({0.5, 0.5}, peers, 5);
    EXPECT_EQ(m.x_m, 0.5);
    EXPECT_EQ(m.y_m, 0.5);
    const Point2 none = wmsr_merge({0.5, 0.5}, {}, 5);
    EXPECT_EQ(none.x_m, 0.5);
}

TEST(WmsrTest, FiveColludingOutliersCannotMoveTheBelief) {
    // F = 5 malicious peers all reporting the same far position are all discarded.
    std::vector<PeerBelief> peers;
    for (uint32_t i = 0; i < 5; ++i) peers.push_back({i, {3.0, 3.0}});
    for (uint32_t i = 5; i < 10; ++i) peers.push_back({i, {1.0 + 0.01 * i, 1.0}});
    const Point2 m = wmsr_merge({1.0, 1.0}, peers, 5);
    EXPECT_LT(std::abs(m.x_m - 1.0), 0.1);
    EXPECT_LT(std::abs(m.y_m - 1.0), 1e-12);
}

TEST(WmsrTest, EqualDistancesDiscardLargerPeerIdsFirst) {
    // Six peers at exactly the same distance 5 (integer coordinates, exact squares); discarding five keeps
    // the smallest id whatever the input order.
    const Point2 where[] = {{-5, 0}, {0, 5}, {0, -5}, {3, 4}, {-3, 4}, {5, 0}};
    const uint32_t ids[] = {11, 12, 13, 14, 15, 10};
    std::vector<PeerBelief> peers;
    for (int i = 0; i < 6; ++i) peers.push_back({ids[i], where[i]});
    const Point2 m = wmsr_merge({0.0, 0.0}, peers, 5);
    EXPECT_EQ(m.x_m, 2.5);  // own (0, 0) and peer 10 at (5, 0)
    EXPECT_EQ(m.y_m, 0.0);
}

TEST(WmsrTest, NonFinitePeerBeliefsAreDropped) {
    const std::vector<PeerBelief> peers = {{1, {std::nan(""), 0}}, {2, {1, 1}}};
    const Point2 m = wmsr_merge({0, 0}, peers, 0);
    EXPECT_EQ(m.x_m, 0.5);
    EXPECT_EQ(m.y_m, 0.5);
}

TEST(WmsrTest, MapMergeAssociatesEachPeersNearestLandmarkWithinTheRadius) {
    const Point2 own[] = {{0.5, 0.5}, {1.5, 1.5}};
    const Point2 a[] = {{0.52, 0.5}, {1.5, 1.46}};
    const Point2 b[] = {{0.5, 0.56}};  // nothing near (1.5, 1.5)
    const Point2 c[] = {{1.0, 1.0}};   // nearer to neither within 0.3
    const PeerMap peers[] = {{1, a}, {2, b}, {3, c}};
    WmsrConfig cfg;
    cfg.discard = 0;
    cfg.association_radius_m = 0.3;
    const auto merged = wmsr_merge_map(own, peers, cfg);
    ASSERT_EQ(merged.size(), 2u);
    EXPECT_NEAR(merged[0].x_m, (0.5 + 0.52 + 0.5) / 3, 1e-12);
    EXPECT_NEAR(merged[0].y_m, (0.5 + 0.5 + 0.56) / 3, 1e-12);
    EXPECT_NEAR(merged[1].x_m, 1.5, 1e-12);
    EXPECT_NEAR(merged[1].y_m, (1.5 + 1.46) / 2, 1e-12);
    // With the default F = 5 and only two peer beliefs, every robot keeps its own.
    const auto kept = wmsr_merge_map(own, peers);
    EXPECT_EQ(kept[0].x_m, 0.5);
}

}  // namespace
}  // namespace swarm::robots
