#include "robots/controller/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "robots/controller/robot_profile.hpp"

namespace swarm::robots {
namespace {

std::vector<std::string> lines(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

std::vector<std::string> fields(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    for (char ch : line) {
        if (ch == ',') {
            out.push_back(cur);
            cur.clear();
        } else {
            cur += ch;
        }
    }
    out.push_back(cur);
    return out;
}

TEST(MetricsTest, TickRowsMatchTheHeaderAndRoundTripDoubles) {
    std::ostringstream out;
    write_tick_header(out);
    TickRecord r;
    r.tick = 12;
    r.state = FsmState::kReport;
    r.task = Task::kFreeSpace;
    r.estimate = {0.1, 1.0 / 3.0, -2.5};
    r.truth = {std::nan(""), std::nan(""), std::nan("")};
    r.pose_error_m = std::nan("");
    r.q_landmark = 12.75;
    r.balance = 1e21;
    r.reports_sent = 4;
    write_tick_row(out, r);
    const auto ls = lines(out.str());
    ASSERT_EQ(ls.size(), 2u);
    const auto head = fields(ls[0]);
    const auto row = fields(ls[1]);
    ASSERT_EQ(head.size(), row.size());
    auto col = [&](const std::string& name) {
        const auto it = std::find(head.begin(), head.end(), name);
        EXPECT_NE(it, head.end()) << name;
        return row[static_cast<size_t>(it - head.begin())];
    };
    EXPECT_EQ(col("tick"), "12");
    EXPECT_EQ(col("state"), "report");
    EXPECT_EQ(col("task"), "free_space");
    EXPECT_EQ(col("true_x_m"), "nan");
    EXPECT_EQ(col("q_landmark"), "12.75");
    EXPECT_EQ(col("reports_sent"), "4");
    const std::string y = col("est_y_m");
    double back = 0.0;
    std::from_chars(y.data(), y.data() + y.size(), back);
    EXPECT_EQ(back, 1.0 / 3.0);
}

TEST(MetricsTest, ReportAndRewardRowsMatchTheirHeaders) {
    std::ostringstream reports, rewards;
    write_report_header(reports);
    ReportRecord rep;
    rep.tick = 3;
    rep.request.request_id = 9;
    rep.request.x_um = -1500;
    rep.request.y_um = 2000000;
    rep.request.task = Task::kFreeSpace;
    rep.request.chosen_task = Task::kLandmark;
    rep.request.attempt = 1;
    write_report_row(reports, rep);
    EXPECT_EQ(lines(reports.str())[1], "3,9,-1500,2000000,free_space,landmark,1");
    EXPECT_EQ(fields(lines(reports.str())[0]).size(), 7u);

    write_reward_header(rewards);
    write_reward_row(rewards, {5, 77, true, Task::kLandmark, -2.5});
    write_reward_row(rewards, {6, 78, false, Task::kLandmark, 1.0});
    const auto ls = lines(rewards.str());
    EXPECT_EQ(ls[0], "tick,report_id,task,amount");
    EXPECT_EQ(ls[1], "5,77,landmark,-2.5");
    EXPECT_EQ(ls[2], "6,78,unknown,1");
}

TEST(RobotProfileTest, NamesAndWireValuesRoundTrip) {
    for (RobotKind k : {RobotKind::kLowDrift, RobotKind::kHighDrift, RobotKind::kMalicious}) {
        EXPECT_EQ(robot_kind_from_string(to_string(k)), k);
        EXPECT_EQ(robot_kind_from_wire(static_cast<uint8_t>(k)), k);
    }
    EXPECT_EQ(robot_kind_from_string("byzantine"), std::nullopt);
    EXPECT_EQ(robot_kind_from_wire(3), std::nullopt);
}

TEST(RobotProfileTest, EkfConfigModelsTheSensorNoise) {
    SensorNoise n;
    n.position_m = 0.01;
    n.heading_rad = 0.02;
    n.odometry_linear_mps = 0.003;
    n.odometry_angular_radps = 0.03;
    n.landmark_visible_m = 0.05;
    n.landmark_scrutable_m = 0.005;
    const EkfConfig c = ekf_config_for(n, {0.4, 0.15});
    EXPECT_EQ(c.position_amplitude_m, 0.01);
    EXPECT_EQ(c.heading_amplitude_rad, 0.02);
    EXPECT_EQ(c.odom_v_amplitude_mps, 0.003);
    EXPECT_EQ(c.odom_omega_amplitude_radps, 0.03);
    EXPECT_EQ(c.landmark_noise.visible_amplitude_m, 0.05);
    EXPECT_EQ(c.landmark_noise.scrutable_amplitude_m, 0.005);
    EXPECT_EQ(c.landmark_noise.scrutable_range_m, 0.15);
    EXPECT_EQ(c.visible_range_m, 0.4);
    EXPECT_EQ(c.frame, ObservationFrame::kRobot);
    EXPECT_GT(c.miss_limit, 0u);
}

}  // namespace
}  // namespace swarm::robots
