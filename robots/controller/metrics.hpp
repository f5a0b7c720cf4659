#pragma once
/// Per-robot outputs of the experiments (issue 7): a time series per tick (pose error, Q-values, chosen task,
/// balance, reports sent) and one row per report sent and per reward received, written as CSV.
///
/// CSV: a header line, then one line per record, comma-separated, no quoting (no field contains a comma).
/// Doubles use the shortest representation that reads back to the same value (std::to_chars), "nan" when
/// unknown, so files are byte-identical across runs with the same seed.

#include <cstdint>
#include <ostream>

#include "robots/behaviour/task_fsm.hpp"
#include "robots/common/geometry.hpp"

namespace swarm::robots {

/// One tick of one robot.
struct TickRecord {
    uint64_t tick = 0;
    FsmState state = FsmState::kScout;
    Task task = Task::kLandmark;    ///< the task last chosen
    Pose2 estimate;                 ///< EKF pose
    Pose2 truth;                    ///< ground truth if the simulator gave it, else NaN
    double pose_error_m = 0.0;      ///< |estimate - truth| (position), NaN without truth
    double yaw_error_rad = 0.0;     ///< |wrap(estimate - truth)|, NaN without truth
    double position_sigma_m = 0.0;  ///< sqrt of half the trace of the EKF position covariance
    double q_landmark = 0.0;
    double q_free_space = 0.0;
    uint64_t rewards_landmark = 0;    ///< num_t(landmark) of eq. (10)
    uint64_t rewards_free_space = 0;  ///< num_t(free space)
    double balance = 0.0;             ///< token balance as the chain reports it, NaN if unknown
    uint64_t reports_sent = 0;        ///< cumulative, resubmissions included
    uint32_t landmarks_in_map = 0;
    uint32_t grf_points = 0;
    VelocityCommand command;
};

/// One report the robot sent.
struct ReportRecord {
    uint64_t tick = 0;
    ReportRequest request;
};

/// One Reward event of one of the robot's reports.
struct RewardRecord {
    uint64_t tick = 0;
    uint64_t report_id = 0;
    bool attributed = false;      ///< the report is one of ours with a known task
    Task task = Task::kLandmark;  ///< its chosen task when attributed
    double amount = 0.0;
};

/// Writes the header line of the tick table.
void write_tick_header(std::ostream& out);
/// Writes one tick row.
void write_tick_row(std::ostream& out, const TickRecord& r);
/// Writes the header line of the report table.
void write_report_header(std::ostream& out);
/// Writes one report row.
void write_report_row(std::ostream& out, const ReportRecord& r);
/// Writes the header line of the reward table.
void write_reward_header(std::ostream& out);
/// Writes one reward row.
void write_reward_row(std::ostream& out, const RewardRecord& r);

}  // namespace swarm::robots
