#include "simulator/sim/truth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace swarm::sim {
namespace {

TEST(TruthFormatTest, FixedSixDecimals) {
    EXPECT_EQ(format_fixed6(0.0), "0.000000");
    EXPECT_EQ(format_fixed6(-0.0), "0.000000");
    EXPECT_EQ(format_fixed6(-4e-7), "0.000000");
    EXPECT_EQ(format_fixed6(1.5), "1.500000");
    EXPECT_EQ(format_fixed6(-2.25), "-2.250000");
    EXPECT_EQ(format_fixed6(123.4567894), "123.456789");
    EXPECT_EQ(format_fixed6(0.0000016), "0.000002");
    EXPECT_EQ(format_fixed6(-3.1415926535), "-3.141593");
    EXPECT_EQ(format_fixed6(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(TruthFormatTest, FormatFollowsTheExtension) {
    EXPECT_EQ(truth_format_for_path("out/truth.csv"), TruthFormat::kCsv);
    EXPECT_EQ(truth_format_for_path("t.jsonl"), TruthFormat::kJsonl);
    EXPECT_FALSE(truth_format_for_path("t.json"));
    EXPECT_FALSE(truth_format_for_path(".csv"));
    EXPECT_FALSE(truth_format_for_path("truth"));
}

Scenario tiny_scenario(uint64_t seed) {
    Scenario s;
    s.seed = seed;
    s.name = "unit";
    s.robots.low_drift = 2;
    s.robots.high_drift = 1;
    s.landmarks.count = 2;
    s.time.duration_ticks = 30;
    return s;
}

// Drives a world the way the server does and returns the ground truth text.
std::string run_truth(const Scenario& s, TruthFormat format, uint64_t sample_every) {
    auto cfg = make_world_config(s);
    EXPECT_TRUE(cfg);
    auto w = World::create(*cfg);
    EXPECT_TRUE(w);
    std::ostringstream out;
    TruthWriter t(out, format, s, sample_every);
    t.header(*w);
    t.events(*w, w->events());
    w->clear_events();
    t.sample(*w, true);
    std::vector<SensorReading> r;
    std::vector<Velocity> cmd(s.robot_count(), Velocity{0.15, 0.4});
    for (uint64_t tick = 0; tick < s.time.duration_ticks; ++tick) {
        if (tick == 12) {
            EXPECT_TRUE(w->confirm_landmark(1));
            t.events(*w, w->events());
            w->clear_events();
        }
        w->sense_all(r);
        w->step(cmd);
        t.events(*w, w->events());
        w->clear_events();
        t.sample(*w, w->tick() == s.time.duration_ticks);
    }
    t.robot_disconnected(*w, w->tick(), 1);
    t.end(*w, protocol::EndReason::kCompleted);
    EXPECT_TRUE(t.flush());
    return out.str();
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
}

TEST(TruthWriterTest, CsvHasHeaderSamplesAndEvents) {
    const auto lines = lines_of(run_truth(tiny_scenario(1), TruthFormat::kCsv, 10));
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines[0], "tick,time_ms,record,id,index,x_m,y_m,yaw_rad");
    int robot_rows = 0, landmark_rows = 0, placed = 0, confirmed = 0, removed = 0;
    for (const auto& l : lines) {
        if (l.find(",robot,") != std::string::npos) ++robot_rows;
        if (l.find(",landmark,") != std::string::npos) ++landmark_rows;
        if (l.find(",landmark_placed,") != std::string::npos) ++placed;
        if (l.find(",landmark_confirmed,") != std::string::npos) ++confirmed;
        if (l.find(",landmark_removed,") != std::string::npos) ++removed;
        // Fixed columns: every row has 8 fields.
        EXPECT_EQ(std::count(l.begin(), l.end(), ','), 7) << l;
    }
    EXPECT_EQ(robot_rows, 3 * 4);  // ticks 0, 10, 20, 30
    EXPECT_EQ(landmark_rows, 2 * 4);
    EXPECT_EQ(placed, 3);  // two initial, one relocation
    EXPECT_EQ(confirmed, 1);
    EXPECT_EQ(removed, 1);
    EXPECT_EQ(lines[lines.size() - 2], "30,3000,robot_disconnected,1,,,,");
    EXPECT_EQ(lines.back(), "30,3000,end,,,,,");
    EXPECT_EQ(lines[1].rfind("0,0,landmark_placed,0,0,", 0), 0u);
}

TEST(TruthWriterTest, JsonlLinesAreJsonRecords) {
    const auto lines = lines_of(run_truth(tiny_scenario(1), TruthFormat::kJsonl, 5));
    ASSERT_GT(lines.size(), 3u);
    const auto header = nlohmann::json::parse(lines[0]);
    EXPECT_EQ(header["record"], "header");
    EXPECT_EQ(header["scenario"], "unit");
    EXPECT_EQ(header["robots"].size(), 3u);
    EXPECT_EQ(header["robots"][2]["type"], "high_drift");
    int samples = 0;
    for (const auto& l : lines) {
        const auto j = nlohmann::json::parse(l);
        if (j["record"] == "sample") {
            ++samples;
            EXPECT_EQ(j["robots"].size(), 3u);
            EXPECT_EQ(j["landmarks"].size(), 2u);
            EXPECT_EQ(j["tick"].get<uint64_t>() % 5, 0u);
        }
    }
    EXPECT_EQ(samples, 7);  // ticks 0, 5, ..., 30
    const auto end = nlohmann::json::parse(lines.back());
    EXPECT_EQ(end["record"], "end");
    EXPECT_EQ(end["reason"], "completed");
}

TEST(TruthWriterTest, SameSeedSameBytesOtherSeedOtherBytes) {
    for (TruthFormat f : {TruthFormat::kCsv, TruthFormat::kJsonl}) {
        const std::string a = run_truth(tiny_scenario(4), f, 1);
        const std::string b = run_truth(tiny_scenario(4), f, 1);
        const std::string c = run_truth(tiny_scenario(5), f, 1);
        EXPECT_EQ(a, b);
        EXPECT_NE(a, c);
    }
}

TEST(TruthWriterTest, SampleIsWrittenOncePerTick) {
    const Scenario s = tiny_scenario(1);
    auto w = World::create(*make_world_config(s));
    ASSERT_TRUE(w);
    std::ostringstream out;
    TruthWriter t(out, TruthFormat::kCsv, s, 10);
    EXPECT_TRUE(t.sample(*w));
    EXPECT_FALSE(t.sample(*w, true));
    w->step({});
    EXPECT_FALSE(t.sample(*w));
    EXPECT_TRUE(t.sample(*w, true));
}

}  // namespace
}  // namespace swarm::sim
