#include "simulator/world/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "simulator/scenario/scenario.hpp"
#include "simulator/world/placement.hpp"

namespace swarm::sim {
namespace {

WorldConfig small_world(uint64_t seed) {
    Scenario s;
    s.seed = seed;
    auto c = make_world_config(s);
    EXPECT_TRUE(c) << c.error().message;
    return *c;
}

// A fixed command script: every robot turns with its own rate and keeps moving.
std::vector<Velocity> script(size_t robots, uint64_t tick) {
    std::vector<Velocity> v(robots);
    for (size_t i = 0; i < robots; ++i)
        v[i] = {0.07 + 0.01 * static_cast<double>(i % 10), 0.5 * std::sin(0.01 * static_cast<double>(tick + 7 * i))};
    return v;
}

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

void run_and_record(World& w, int ticks, std::vector<double>& out) {
    std::vector<SensorReading> r;
    for (int t = 0; t < ticks; ++t) {
        w.sense_all(r);
        for (const auto& s : r) {
            out.insert(out.end(), {s.odometry.linear_mps, s.odometry.angular_radps, s.position.x_m, s.position.y_m,
                                   s.position.yaw_rad});
            for (const auto& l : s.landmarks) out.insert(out.end(), {l.dx_m, l.dy_m});
        }
        w.step(script(w.robots().size(), w.tick()));
        for (const auto& rb : w.robots()) out.insert(out.end(), {rb.pose.x_m, rb.pose.y_m, rb.pose.yaw_rad});
    }
}

TEST(WorldTest, SameSeedGivesBitIdenticalRuns) {
    auto a = World::create(small_world(5));
    auto b = World::create(small_world(5));
    ASSERT_TRUE(a && b);
    std::vector<double> ra, rb;
    run_and_record(*a, 500, ra);
    run_and_record(*b, 500, rb);
    ASSERT_EQ(ra.size(), rb.size());
    for (size_t i = 0; i < ra.size(); ++i) ASSERT_TRUE(same_bits(ra[i], rb[i])) << "value " << i;
}

TEST(WorldTest, DifferentSeedsGiveDifferentWorlds) {
    auto a = World::create(small_world(5));
    auto b = World::create(small_world(6));
    ASSERT_TRUE(a && b);
    EXPECT_NE(a->robots()[0].pose, b->robots()[0].pose);
    EXPECT_NE(a->landmarks()[0].position, b->landmarks()[0].position);
}

TEST(WorldTest, EachRobotHasItsOwnNoiseStream) {
    // Robot 0's readings do not depend on how many other robots there are.
    WorldConfig one;
    one.walls = {0, 0, 2, 2};
    one.ranges = {0.4, 0.15};
    one.seed = 9;
    NoiseParams n;
    n.position_m = 0.1;
    one.robots.push_back({RobotType::kHighDrift, n, {1, 1, 0}});
    WorldConfig two = one;
    two.robots.push_back({RobotType::kHighDrift, n, {0.5, 0.5, 0}});
    auto a = World::create(one);
    auto b = World::create(two);
    ASSERT_TRUE(a && b);
    std::vector<SensorReading> ra, rb;
    for (int i = 0; i < 50; ++i) {
        a->sense_all(ra);
        b->sense_all(rb);
        ASSERT_TRUE(same_bits(ra[0].position.x_m, rb[0].position.x_m));
        a->step({});
        b->step({});
    }
}

TEST(WorldTest, OdometryReportsTheExecutedVelocityOfTheLastStep) {
    WorldConfig c;
    c.walls = {0, 0, 2, 2};
    c.ranges = {0.4, 0.15};
    c.robots.push_back({RobotType::kLowDrift, NoiseParams{}, {1, 1, 0}});
    auto w = World::create(c);
    ASSERT_TRUE(w);
    SensorReading s;
    w->sense(0, s);
    EXPECT_EQ(s.tick, 0u);
    EXPECT_EQ(s.odometry, (Velocity{0.0, 0.0}));
    const Velocity cmd{0.1, 0.2};
    w->step({&cmd, 1});
    w->sense(0, s);
    EXPECT_EQ(s.tick, 1u);
    EXPECT_EQ(s.odometry, cmd);
}

WorldConfig relocating(uint64_t delay, bool relocate = true) {
    WorldConfig c;
    c.walls = {0, 0, 2, 2};
    c.ranges = {0.4, 0.15};
    c.landmarks = {{0.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}};
    c.relocation_area = Rect{0, 0, 2, 2}.shrunk(0.2);
    c.landmark_min_separation_m = 0.5;
    c.relocate_on_confirm = relocate;
    c.relocation_delay_ticks = delay;
    c.seed = 3;
    c.robots.push_back({RobotType::kLowDrift, NoiseParams{}, {1, 1, 0}});
    return c;
}

TEST(WorldTest, InitialLandmarksArePlacedEvents) {
    auto w = World::create(relocating(0));
    ASSERT_TRUE(w);
    ASSERT_EQ(w->events().size(), 3u);
    for (uint32_t k = 0; k < 3; ++k) {
        EXPECT_EQ(w->events()[k].kind, WorldEventKind::kLandmarkPlaced);
        EXPECT_EQ(w->events()[k].landmark_id, k);
        EXPECT_EQ(w->events()[k].tick, 0u);
    }
}

TEST(WorldTest, ConfirmedLandmarkMovesWithANewId) {
    auto w = World::create(relocating(0));
    ASSERT_TRUE(w);
    w->clear_events();
    for (int i = 0; i < 4; ++i) w->step({});
    ASSERT_TRUE(w->confirm_landmark(1));
    const auto& ev = w->events();
    ASSERT_EQ(ev.size(), 3u);
    EXPECT_EQ(ev[0].kind, WorldEventKind::kLandmarkConfirmed);
    EXPECT_EQ(ev[1].kind, WorldEventKind::kLandmarkRemoved);
    EXPECT_EQ(ev[1].position, (Vec2{1.5, 1.5}));
    EXPECT_EQ(ev[2].kind, WorldEventKind::kLandmarkPlaced);
    EXPECT_EQ(ev[2].landmark_id, 3u);
    EXPECT_EQ(ev[2].index, 1u);
    for (const auto& e : ev) EXPECT_EQ(e.tick, 4u);
    const Landmark& moved = w->landmarks()[1];
    EXPECT_EQ(moved.id, 3u);
    EXPECT_EQ(moved.placed_tick, 4u);
    EXPECT_FALSE(moved.confirmed);
    EXPECT_TRUE(w->config().relocation_area.contains(moved.position));
    for (size_t k : {0u, 2u}) EXPECT_GE(std::sqrt(distance_sq(moved.position, w->landmarks()[k].position)), 0.5);
    // The old id is gone.
    auto again = w->confirm_landmark(1);
    ASSERT_FALSE(again);
    EXPECT_EQ(again.error(), WorldError::kUnknownLandmark);
}

TEST(WorldTest, RelocationWaitsForItsDelay) {
    auto w = World::create(relocating(5));
    ASSERT_TRUE(w);
    w->clear_events();
    ASSERT_TRUE(w->confirm_landmark(0));
    EXPECT_EQ(w->events().size(), 1u);
    auto twice = w->confirm_landmark(0);
    ASSERT_FALSE(twice);
    EXPECT_EQ(twice.error(), WorldError::kAlreadyConfirmed);
    for (int i = 0; i < 4; ++i) w->step({});
    EXPECT_EQ(w->landmarks()[0].id, 0u);
    w->step({});
    EXPECT_EQ(w->tick(), 5u);
    EXPECT_EQ(w->landmarks()[0].id, 3u);
    ASSERT_EQ(w->events().size(), 3u);
    EXPECT_EQ(w->events()[1].tick, 5u);
}

TEST(WorldTest, WithoutRelocationAConfirmedLandmarkStays) {
    auto w = World::create(relocating(0, false));
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->confirm_landmark(2));
    EXPECT_TRUE(w->landmarks()[2].confirmed);
    EXPECT_EQ(w->landmarks()[2].position, (Vec2{0.5, 1.5}));
    EXPECT_FALSE(w->confirm_landmark(2));
}

TEST(WorldTest, RelocationIsSeeded) {
    auto a = World::create(relocating(0));
    auto b = World::create(relocating(0));
    ASSERT_TRUE(a && b);
    for (uint32_t id : {0u, 3u, 4u, 5u}) {
        ASSERT_TRUE(a->confirm_landmark(id));
        ASSERT_TRUE(b->confirm_landmark(id));
    }
    for (size_t k = 0; k < 3; ++k) EXPECT_EQ(a->landmarks()[k].position, b->landmarks()[k].position);
}

TEST(WorldTest, CreateRejectsUnrunnableConfigs) {
    WorldConfig c = relocating(0);
    c.dt_s = 0;
    EXPECT_FALSE(World::create(c));
    c = relocating(0);
    c.ranges = {0.1, 0.2};
    EXPECT_FALSE(World::create(c));
    c = relocating(0);
    c.robots[0].start = {3, 1, 0};
    EXPECT_FALSE(World::create(c));
    c = relocating(0);
    c.landmarks.push_back({-1, 0});
    EXPECT_FALSE(World::create(c));
    c = relocating(0);
    c.robots[0].noise.position_m = -1;
    EXPECT_FALSE(World::create(c));
}

TEST(PlacementTest, StartPosesRespectAreaAndSeparation) {
    Scenario s;
    s.robots.low_drift = 40;
    s.robots.high_drift = 0;
    auto c = make_world_config(s);
    ASSERT_TRUE(c) << c.error().message;
    const double margin = s.robots.body.radius_m + s.robots.wall_margin_m;
    for (size_t i = 0; i < c->robots.size(); ++i) {
        const Pose& p = c->robots[i].start;
        const Rect inside = Rect{0, 0, 2, 2}.shrunk(margin);
        EXPECT_TRUE(inside.contains(Vec2{p.x_m, p.y_m}));
        for (size_t j = 0; j < i; ++j) {
            const Pose& q = c->robots[j].start;
            EXPECT_GE(std::hypot(p.x_m - q.x_m, p.y_m - q.y_m), s.robots.start_min_separation_m);
        }
    }
}

TEST(PlacementTest, LargeArenaStartsLeftAndPutsLandmarksRight) {
    auto s = load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/large-arena.json");
    ASSERT_TRUE(s) << s.error().message;
    for (uint64_t seed = 1; seed <= 5; ++seed) {
        s->seed = seed;
        auto c = make_world_config(*s);
        ASSERT_TRUE(c) << c.error().message;
        for (const auto& r : c->robots) EXPECT_LT(r.start.x_m, 2.0);
        for (const auto& l : c->landmarks) {
            EXPECT_GE(l.x_m, 4.0 + s->landmarks.wall_margin_m);
            EXPECT_LE(l.x_m, 6.0 - s->landmarks.wall_margin_m);
        }
        EXPECT_GE(c->relocation_area.x_min_m, 4.0);
    }
}

TEST(PlacementTest, ImpossibleSeparationFails) {
    Rng rng(1);
    EXPECT_FALSE(place_separated(rng, {0, 0, 1, 1}, 3, 5.0, {}, 100));
    EXPECT_FALSE(sample_separated(rng, {1, 1, 0, 0}, {}, 0.0));
    auto ok = place_separated(rng, {0, 0, 1, 1}, 3, 0.2);
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->size(), 3u);
}

}  // namespace
}  // namespace swarm::sim
