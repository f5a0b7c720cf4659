#include "robots/controller/robot_core.hpp"

#include <cmath>
#include <limits>

namespace swarm::robots {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

/// Seeds of the core's independent random streams, derived from the robot's one seed.
enum Stream : uint64_t { kFsmStream = 1, kNavigatorStream = 2 };

FsmConfig fsm_config(const RobotCoreConfig& c) {
    FsmConfig f = c.fsm;
    if (c.kind == RobotKind::kMalicious) f.misreport = true;
    f.arena = c.navigator.arena;
    return f;
}

double half_trace_sigma(const Eigen::Matrix2d& cov) noexcept {
    return std::sqrt(std::max(0.0, 0.5 * cov.trace()));
}

}  // namespace

RobotCore::RobotCore(const RobotCoreConfig& config, uint64_t seed, const Pose2& initial,
                     const Eigen::Matrix3d& initial_cov)
    : config_(config),
      ekf_(config.ekf, initial, initial_cov),
      fsm_(fsm_config(config), Rng(seed).fork(kFsmStream).next_u64()),
      grf_(config.grf),
      navigator_(config.navigator, Rng(seed).fork(kNavigatorStream).next_u64()) {}

void RobotCore::freeze_confirmed(std::span<const Point2> consensus) {
    if (!config_.freeze_confirmed_landmarks || consensus.empty()) return;
    ekf_.landmarks(landmarks_);
    const double r2 = config_.freeze_radius_m * config_.freeze_radius_m;
    for (const LandmarkEstimate& l : landmarks_) {
        if (l.fixed) continue;
        for (const Point2& g : consensus) {
            if (distance_sq(l.position, g) <= r2) {
                (void)ekf_.fix_landmark(l.id, g, config_.freeze_variance_m2);
                break;
            }
        }
    }
}

void RobotCore::add_known_landmarks(std::span<const ProposalView> proposals) {
    if (!config_.grf_known_landmarks) return;
    for (const ProposalView& p : proposals) {
        if (p.landmark && grf_proposals_.insert(p.id).second) grf_.add_point(p.centre);
    }
    for (const LandmarkEstimate& l : landmarks_) {
        if (l.observations >= config_.fsm.min_landmark_observations && !grf_landmarks_.contains(l.id)) {
            grf_landmarks_.insert(l.id);
            grf_.add_point(l.position);
        }
    }
}

void RobotCore::forget_unseen() {
    if (config_.landmark_memory_ticks == 0) return;
    ekf_.landmarks(landmarks_);
    std::map<uint32_t, uint64_t> seen;
    for (const LandmarkEstimate& l : landmarks_) {
        const auto it = last_seen_.find(l.id);
        const uint64_t last = l.seen_last_update || it == last_seen_.end() ? tick_ : it->second;
        if (!l.fixed && tick_ - last >= config_.landmark_memory_ticks) {
            (void)ekf_.remove_landmark(l.id);
            continue;
        }
        seen.emplace(l.id, last);
    }
    last_seen_ = std::move(seen);
}

void RobotCore::forget_reported(uint32_t id) {
    for (const LandmarkEstimate& l : landmarks_) {
        if (l.id == id && !l.fixed) {
            (void)ekf_.remove_landmark(id);
            last_seen_.erase(id);
            return;
        }
    }
}

TickResult RobotCore::tick(const SensorInput& sensors, const ChainInput& chain, const std::optional<Pose2>& truth) {
    TickResult out;

    // 1. EKF-SLAM, eq. (9): predict from odometry, then correct with the position sensor and the landmarks.
    if (auto r = ekf_.predict(sensors.odometry); !r) out.slam_error = r.error();
    if (sensors.position) {
        if (auto r = ekf_.update_position(*sensors.position); !r) out.slam_error = r.error();
    }
    if (sensors.landmark_sensor_ran) {
        if (auto r = ekf_.update_landmarks(sensors.landmarks); r) {
            out.slam = *r;
        } else {
            out.slam_error = r.error();
        }
    }
    freeze_confirmed(chain.consensus);
    if (sensors.landmark_sensor_ran) forget_unseen();

    // 2. The navigation GRF grows with every free-space report and confirmed landmark on chain.
    for (const Point2& p : chain.new_grf_points) grf_.add_point(p);

    // 3. FSM.
    ekf_.landmarks(landmarks_);
    add_known_landmarks(chain.proposals);
    views_.clear();
    for (const LandmarkEstimate& l : landmarks_) {
        views_.push_back({l.id, l.position, half_trace_sigma(l.covariance), l.observations, l.seen_last_update});
    }
    const Pose2 pose = ekf_.pose();
    const Eigen::Matrix3d pc = ekf_.pose_covariance();
    const double sigma = half_trace_sigma(pc.topLeftCorner<2, 2>());
    FsmInput in;
    in.pose = pose;
    in.position_sigma_m = sigma;
    in.landmarks = views_;
    in.proposals = chain.proposals;
    in.consensus = chain.consensus;
    in.outcomes = chain.outcomes;
    in.rewards = chain.rewards;
    out.fsm = fsm_.step(in);
    out.report = out.fsm.report;
    if (config_.fresh_landmark_reports && out.fsm.reported_landmark) forget_reported(*out.fsm.reported_landmark);

    // 4. Navigation.
    const NavigationStep nav = navigator_.step(out.fsm.motion, pose, grf_);
    out.command = nav.command;
    out.goal = nav.goal;

    // 5. Metrics.
    TickRecord& rec = out.record;
    rec.tick = tick_;
    rec.state = out.fsm.state;
    rec.task = out.fsm.task;
    rec.estimate = pose;
    rec.position_sigma_m = sigma;
    if (truth) {
        rec.truth = *truth;
        rec.pose_error_m = std::hypot(pose.x_m - truth->x_m, pose.y_m - truth->y_m);
        rec.yaw_error_rad = std::abs(wrap_angle(pose.yaw_rad - truth->yaw_rad));
    } else {
        rec.truth = {kNan, kNan, kNan};
        rec.pose_error_m = kNan;
        rec.yaw_error_rad = kNan;
    }
    const TaskBandit& bandit = fsm_.bandit();
    rec.q_landmark = bandit.q(Task::kLandmark);
    rec.q_free_space = bandit.q(Task::kFreeSpace);
    rec.rewards_landmark = bandit.reward_count(Task::kLandmark);
    rec.rewards_free_space = bandit.reward_count(Task::kFreeSpace);
    rec.balance = chain.balance;
    rec.reports_sent = fsm_.reports_sent();
    rec.landmarks_in_map = static_cast<uint32_t>(ekf_.landmark_count());
    rec.grf_points = static_cast<uint32_t>(grf_.size());
    rec.command = out.command;
    for (const RewardEvent& r : chain.rewards) {
        RewardRecord rr;
        rr.tick = tick_;
        rr.report_id = r.report_id;
        rr.amount = r.amount;
        if (const auto task = fsm_.task_of_report(r.report_id)) {
            rr.attributed = true;
            rr.task = *task;
        }
        out.rewards.push_back(rr);
    }
    ++tick_;
    return out;
}

}  // namespace swarm::robots
