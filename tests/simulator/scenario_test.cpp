#include "simulator/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

namespace swarm::sim {
namespace {

std::string path_of(const char* name) {
    return std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name;
}

// The error message for a scenario text, or "" when it parses.
std::string error_of(const std::string& json) {
    auto s = parse_scenario(json);
    return s ? "" : s.error().message;
}

TEST(ScenarioTest, EmptyObjectIsTheSmallArena) {
    auto s = parse_scenario("{}");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->robot_count(), 15u);
    EXPECT_EQ(s->robots.low_drift, 10u);
    EXPECT_EQ(s->robots.high_drift, 5u);
    EXPECT_EQ(s->robots.malicious, 0u);
    EXPECT_EQ(s->arena.shape, ArenaShape::kSquare);
    EXPECT_DOUBLE_EQ(s->arena.width_m, 2.0);
    EXPECT_EQ(s->landmarks.count, 3u);
    EXPECT_TRUE(s->landmarks.relocate_on_confirm);
    EXPECT_EQ(s->time.tick_rate_hz, 10u);
    EXPECT_EQ(s->time.block_period_ms, 2000u);
    EXPECT_EQ(s->ticks_per_slot(), 20u);
    EXPECT_EQ(s->clock.mode, ClockMode::kLockstep);
    EXPECT_EQ(s->chain.contract, "H");
    EXPECT_EQ(s->controller.navigation, "grf");
    EXPECT_DOUBLE_EQ(s->controller.speed_min_mps, 0.07);
    EXPECT_DOUBLE_EQ(s->controller.speed_max_mps, 0.18);
}

TEST(ScenarioTest, ShippedScenariosLoad) {
    struct Case {
        const char* file;
        uint32_t ld, hd, mal;
        ArenaShape shape;
        bool relocate;
    };
    for (const Case& c : {Case{"small-arena.json", 10, 5, 0, ArenaShape::kSquare, false},
                          Case{"small-arena-malicious.json", 10, 4, 1, ArenaShape::kSquare, false},
                          Case{"large-arena.json", 10, 5, 0, ArenaShape::kThreeAreas, false},
                          Case{"tiny.json", 2, 1, 0, ArenaShape::kSquare, true},
                          Case{"swarm-100.json", 67, 33, 0, ArenaShape::kSquare, false}}) {
        SCOPED_TRACE(c.file);
        auto s = load_scenario(path_of(c.file));
        ASSERT_TRUE(s) << s.error().message;
        EXPECT_EQ(s->robots.low_drift, c.ld);
        EXPECT_EQ(s->robots.high_drift, c.hd);
        EXPECT_EQ(s->robots.malicious, c.mal);
        EXPECT_EQ(s->arena.shape, c.shape);
        EXPECT_EQ(s->landmarks.relocate_on_confirm, c.relocate);
        EXPECT_TRUE(make_world_config(*s));
    }
}

TEST(ScenarioTest, ShippedSmallArenaIsTheDefault) {
    auto file = load_scenario(path_of("small-arena.json"));
    ASSERT_TRUE(file) << file.error().message;
    Scenario defaults;
    defaults.description = file->description;
    // The choices scenarios/README.md documents for the bundled small arena: its landmarks stay where they are
    // and leave the consensus set one block after each confirmation; eq. 4 penalizes reports beyond its 5 mm
    // scale; a 20 cm free-space length scale; a 10 s map memory; one visit's readings per landmark report; 40
    // landmark readings before a report; an initial Q of 15 tokens on both arms.
    defaults.landmarks.relocate_on_confirm = false;
    defaults.chain.consensus_removal_blocks = 1;
    defaults.chain.distance_scale_m = 0.005;
    defaults.chain.distance_penalty = true;
    defaults.chain.free_length_scale_m = 0.2;
    defaults.controller.landmark_memory_ticks = 100;
    defaults.controller.fresh_landmark_reports = true;
    defaults.controller.min_landmark_observations = 40;
    defaults.controller.initial_q = 15.0;
    EXPECT_EQ(to_json(*file), to_json(defaults));
}

TEST(ScenarioTest, UnknownFieldsAreNamed) {
    EXPECT_EQ(error_of(R"({"sead": 3})").rfind("sead: unknown field", 0), 0u);
    EXPECT_EQ(error_of(R"({"landmarks": {"visibel_range_m": 1}})").rfind("landmarks.visibel_range_m: unknown field", 0),
              0u);
    const std::string nested = error_of(R"({"robots": {"noise": {"high_drift": {"positon_m": 0.1}}}})");
    EXPECT_EQ(nested.rfind("robots.noise.high_drift.positon_m: unknown field", 0), 0u) << nested;
    EXPECT_NE(nested.find("position_m"), std::string::npos);  // the message lists the known fields
}

TEST(ScenarioTest, DuplicateFieldsAreErrors) {
    EXPECT_EQ(error_of(R"({"seed": 1, "seed": 2})"), "seed: duplicate field");
    EXPECT_EQ(error_of(R"({"time": {"tick_rate_hz": 10, "tick_rate_hz": 20}})"), "time.tick_rate_hz: duplicate field");
}

TEST(ScenarioTest, WrongTypesAreNamed) {
    EXPECT_EQ(error_of(R"({"seed": "1"})"), "seed: must be a non-negative integer, got \"1\"");
    EXPECT_EQ(error_of(R"({"seed": -1})"), "seed: must be a non-negative integer, got -1");
    EXPECT_EQ(error_of(R"({"time": {"tick_rate_hz": 10.5}})"),
              "time.tick_rate_hz: must be a non-negative integer, got 10.5");
    EXPECT_EQ(error_of(R"({"arena": {"width_m": "2"}})"), "arena.width_m: must be a number, got \"2\"");
    EXPECT_EQ(error_of(R"({"landmarks": {"relocate_on_confirm": 1}})"),
              "landmarks.relocate_on_confirm: must be true or false, got 1");
    EXPECT_EQ(error_of(R"({"arena": {"shape": "round"}})"),
              "arena.shape: must be one of \"square\", \"three_areas\", got \"round\"");
    EXPECT_EQ(error_of(R"({"arena": 3})"), "arena: must be an object, got 3");
    EXPECT_EQ(error_of(R"([1, 2])"), "(top level): must be an object, got [1,2]");
    EXPECT_EQ(error_of(R"({"time": {"tick_rate_hz": 99999999999}})"), "time.tick_rate_hz: must be at most 4294967295");
}

TEST(ScenarioTest, OutOfRangeValuesAreNamed) {
    EXPECT_EQ(error_of(R"({"landmarks": {"visible_range_m": -1}})"), "landmarks.visible_range_m: must be > 0 (got -1)");
    EXPECT_EQ(
        error_of(R"({"landmarks": {"scrutable_range_m": 0.5}})").rfind("landmarks.scrutable_range_m: must be <=", 0),
        0u);
    EXPECT_EQ(error_of(R"({"time": {"tick_rate_hz": 0}})").rfind("time.tick_rate_hz:", 0), 0u);
    EXPECT_EQ(error_of(R"({"time": {"tick_rate_hz": 7, "block_period_ms": 500}})")
                  .rfind("time.block_period_ms: must be a whole number", 0),
              0u);
    EXPECT_EQ(error_of(R"({"robots": {"low_drift": 0, "high_drift": 0}})").rfind("robots: needs at least one", 0), 0u);
    EXPECT_EQ(error_of(R"({"chain": {"contract": "X"}})").rfind("chain.contract: must be \"H\"", 0), 0u);
    EXPECT_EQ(error_of(R"({"controller": {"navigation": "gfr"}})").rfind("controller.navigation:", 0), 0u);
    EXPECT_EQ(error_of(R"({"controller": {"speed_max_mps": 0.5}})").rfind("controller.speed_max_mps:", 0), 0u);
    EXPECT_EQ(error_of(R"({"controller": {"epsilon": 1.5}})").rfind("controller.epsilon:", 0), 0u);
    EXPECT_EQ(error_of(R"({"controller": {"initial_q": 1e7}})").rfind("controller.initial_q: must be in", 0), 0u);
    EXPECT_EQ(error_of(R"({"controller": {"landmark_memory_ticks": 5000000000}})").rfind("controller.landmark_memory_ticks:", 0),
              0u);
    EXPECT_EQ(error_of(R"({"controller": {"min_landmark_observations": 0}})"),
              "controller.min_landmark_observations: must be in [1, 1000000]");
    EXPECT_EQ(error_of(R"({"truth": {"sample_every": 0}})"), "truth.sample_every: must be >= 1");
    EXPECT_EQ(error_of(R"({"robots": {"noise": {"low_drift": {"position_m": -0.1}}}})"),
              "robots.noise.low_drift.position_m: must be >= 0 (got -0.1)");
    EXPECT_EQ(error_of(R"({"version": 2})").rfind("version: unsupported version 2", 0), 0u);
}

TEST(ScenarioTest, AreasDependOnTheArenaShape) {
    EXPECT_EQ(error_of(R"({"robots": {"start_area": "start"}})").rfind("robots.start_area: unknown area \"start\"", 0),
              0u);
    EXPECT_EQ(error_of(R"({"arena": {"shape": "three_areas", "width_m": 6}, "robots": {"start_area": "start"},
                          "landmarks": {"area": "landmarks"}})"),
              "");
    EXPECT_EQ(error_of(R"({"landmarks": {"area": "lanmarks"}})").rfind("landmarks.area: unknown area", 0), 0u);
    Scenario::Arena large{ArenaShape::kThreeAreas, 6.0, 2.0};
    const auto areas = arena_areas(large);
    ASSERT_EQ(areas.size(), 4u);
    EXPECT_EQ(areas[1].name, "start");
    EXPECT_DOUBLE_EQ(areas[1].rect.x_max_m, 2.0);
    EXPECT_EQ(areas[3].name, "landmarks");
    EXPECT_DOUBLE_EQ(areas[3].rect.x_min_m, 4.0);
}

TEST(ScenarioTest, FixedLandmarksNeedMatchingPositions) {
    EXPECT_EQ(error_of(R"({"landmarks": {"placement": "fixed", "count": 2, "positions": [[0.5, 0.5]]}})")
                  .rfind("landmarks.positions: placement \"fixed\" needs exactly", 0),
              0u);
    EXPECT_EQ(error_of(R"({"landmarks": {"placement": "fixed", "count": 1, "positions": [[2.5, 0.5]]}})"),
              "landmarks.positions[0]: lies outside the arena");
    EXPECT_EQ(error_of(R"({"landmarks": {"placement": "fixed", "count": 1, "positions": [[0.5]]}})")
                  .rfind("landmarks.positions[0]: must be [x_m, y_m]", 0),
              0u);
    EXPECT_EQ(error_of(R"({"landmarks": {"positions": [[0.5, 0.5]]}})"),
              "landmarks.positions: only allowed with placement \"fixed\"");
    auto ok = parse_scenario(R"({"landmarks": {"placement": "fixed", "count": 1, "positions": [[0.5, 0.75]]}})");
    ASSERT_TRUE(ok) << ok.error().message;
    auto c = make_world_config(*ok);
    ASSERT_TRUE(c);
    ASSERT_EQ(c->landmarks.size(), 1u);
    EXPECT_EQ(c->landmarks[0], (Vec2{0.5, 0.75}));
}

TEST(ScenarioTest, StartPosesNeedOnePerRobot) {
    EXPECT_EQ(error_of(R"({"robots": {"low_drift": 1, "high_drift": 0, "start_poses": [[1, 1, 0], [1, 1, 0]]}})")
                  .rfind("robots.start_poses: needs one pose per robot", 0),
              0u);
    EXPECT_EQ(error_of(R"({"robots": {"low_drift": 1, "high_drift": 0, "start_poses": [[0.01, 1, 0]]}})"),
              "robots.start_poses[0]: puts the robot through a wall");
}

TEST(ScenarioTest, InvalidJsonIsReported) {
    EXPECT_EQ(error_of(R"({"seed": })").rfind("invalid JSON: ", 0), 0u);
    EXPECT_EQ(error_of("").rfind("invalid JSON: ", 0), 0u);
}

TEST(ScenarioTest, MissingFileNamesThePath) {
    auto s = load_scenario("/nonexistent/dir/scenario.json");
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().message, "/nonexistent/dir/scenario.json: cannot open file");
}

TEST(ScenarioTest, NormalizedJsonRoundTrips) {
    for (const char* f : {"small-arena.json", "large-arena.json", "tiny.json"}) {
        auto s = load_scenario(path_of(f));
        ASSERT_TRUE(s) << s.error().message;
        const std::string j = to_json(*s);
        auto again = parse_scenario(j);
        ASSERT_TRUE(again) << again.error().message;
        EXPECT_EQ(to_json(*again), j);
    }
}

TEST(ScenarioTest, NoiseOverridesChainThroughDefaults) {
    auto s = parse_scenario(R"({"robots": {"noise": {"high_drift": {"position_m": 0.2},
                                                       "low_drift": {"heading_rad": 0.001}}}})");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_DOUBLE_EQ(s->robots.noise_high_drift.position_m, 0.2);
    EXPECT_DOUBLE_EQ(s->robots.noise_low_drift.position_m, 0.02);  // derived from the override
    EXPECT_DOUBLE_EQ(s->robots.noise_low_drift.heading_rad, 0.001);
    EXPECT_EQ(s->robots.noise_malicious, s->robots.noise_low_drift);
}

TEST(ScenarioTest, MaliciousSmallArenaDiffersOnlyInItsRobots) {
    // Fig. 8's swarm must carry every setting of the small arena (tuned there), with one high-drift robot
    // replaced by a malicious one.
    auto small = load_scenario(path_of("small-arena.json"));
    auto mal = load_scenario(path_of("small-arena-malicious.json"));
    ASSERT_TRUE(small) << small.error().message;
    ASSERT_TRUE(mal) << mal.error().message;
    EXPECT_EQ(mal->robots.high_drift + 1, small->robots.high_drift);
    EXPECT_EQ(mal->robots.malicious, 1u);
    mal->name = small->name;
    mal->description = small->description;
    mal->robots.high_drift = small->robots.high_drift;
    mal->robots.malicious = small->robots.malicious;
    EXPECT_EQ(to_json(*mal), to_json(*small));
}

TEST(ScenarioTest, RobotIdsAreAssignedByType) {
    auto s = load_scenario(path_of("small-arena-malicious.json"));
    ASSERT_TRUE(s);
    EXPECT_EQ(s->robot_type(0), RobotType::kLowDrift);
    EXPECT_EQ(s->robot_type(9), RobotType::kLowDrift);
    EXPECT_EQ(s->robot_type(10), RobotType::kHighDrift);
    EXPECT_EQ(s->robot_type(13), RobotType::kHighDrift);
    EXPECT_EQ(s->robot_type(14), RobotType::kMalicious);
}

TEST(ScenarioTest, PlacementIsSeededAndCanFail) {
    Scenario s;
    auto a = make_world_config(s);
    auto b = make_world_config(s);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->landmarks, b->landmarks);
    EXPECT_EQ(a->robots[3].start, b->robots[3].start);
    s.seed = 2;
    auto c = make_world_config(s);
    ASSERT_TRUE(c);
    EXPECT_NE(a->landmarks, c->landmarks);
    s.landmarks.min_separation_m = 5.0;
    auto bad = make_world_config(s);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().message.rfind("landmarks.min_separation_m: cannot place 3 landmarks", 0), 0u);
}

TEST(ScenarioTest, TimeHelpers) {
    Scenario s;
    EXPECT_DOUBLE_EQ(s.dt_s(), 0.1);
    EXPECT_EQ(s.sim_time_ms(25), 2500u);
    s.time.tick_rate_hz = 3;
    s.time.block_period_ms = 1000;
    EXPECT_TRUE(validate(s));
    EXPECT_EQ(s.ticks_per_slot(), 3u);
    EXPECT_EQ(s.sim_time_ms(1), 333u);
}

}  // namespace
}  // namespace swarm::sim
