#include "mini_world.hpp"

#include <cmath>
#include <limits>

namespace swarm::robots::testing {

MiniWorld::MiniWorld(const MiniWorldConfig& config, uint64_t seed, const Pose2& start)
    : config_(config), rng_(seed), truth_(start) {
    sense();
}

SensorNoise high_drift_noise() {
    return SensorNoise{};
}

SensorNoise low_drift_noise() {
    SensorNoise n;
    n.position_m = 0.01;
    n.heading_rad = 0.02;
    n.odometry_linear_mps = 0.003;
    n.odometry_angular_radps = 0.03;
    n.landmark_visible_m = 0.05;
    n.landmark_scrutable_m = 0.005;
    return n;
}

void MiniWorld::step(const VelocityCommand& cmd) {
    const double dt = config_.dt_s;
    const double yaw_mid = truth_.yaw_rad + 0.5 * cmd.omega_radps * dt;
    const Point2 free{truth_.x_m + cmd.v_mps * dt * std::cos(yaw_mid), truth_.y_m + cmd.v_mps * dt * std::sin(yaw_mid)};
    const Point2 next = config_.arena.clamp(free);  // walls stop the robot; its wheels still turn
    truth_ = {next.x_m, next.y_m, wrap_angle(truth_.yaw_rad + cmd.omega_radps * dt)};
    const SensorNoise& n = config_.noise;
    odometry_ = {cmd.v_mps + rng_.uniform(-1, 1) * n.odometry_linear_mps,
                 cmd.omega_radps + rng_.uniform(-1, 1) * n.odometry_angular_radps, dt,
                 next.x_m != free.x_m || next.y_m != free.y_m};
    sense();
}

void MiniWorld::sense() {
    const SensorNoise& n = config_.noise;
    position_ = {truth_.x_m + rng_.uniform(-1, 1) * n.position_m, truth_.y_m + rng_.uniform(-1, 1) * n.position_m,
                 wrap_angle(truth_.yaw_rad + rng_.uniform(-1, 1) * n.heading_rad)};
    observations_.clear();
    const double c = std::cos(truth_.yaw_rad), s = std::sin(truth_.yaw_rad);
    for (size_t i = 0; i < config_.landmarks.size(); ++i) {
        const Point2& l = config_.landmarks[i];
        const double dx = l.x_m - truth_.x_m, dy = l.y_m - truth_.y_m;
        const double d = std::hypot(dx, dy);
        if (d > config_.visible_range_m) continue;
        const bool scrutable = d <= config_.scrutable_range_m;
        const double a = scrutable ? n.landmark_scrutable_m : n.landmark_visible_m;
        observations_.push_back({c * dx + s * dy + rng_.uniform(-1, 1) * a, -s * dx + c * dy + rng_.uniform(-1, 1) * a,
                                 static_cast<uint32_t>(i),
                                 scrutable ? LandmarkRange::kScrutable : LandmarkRange::kVisible});
    }
}

SensorInput MiniWorld::sensors() const {
    SensorInput in;
    in.odometry = odometry_;
    in.position = position_;
    in.landmarks = observations_;
    return in;
}

MiniChain::MiniChain(std::vector<Point2> landmarks, double good_radius_m)
    : landmarks_(std::move(landmarks)), good_radius_m_(good_radius_m) {}

void MiniChain::submit(const std::optional<ReportRequest>& report) {
    if (!report) return;
    queued_.push_back(*report);
    history_.push_back(*report);
}

ChainInput MiniChain::next() {
    outcomes_.clear();
    rewards_.clear();
    grf_points_.clear();
    for (const ReportRequest& r : queued_) {
        const uint64_t id = next_report_id_++;
        outcomes_.push_back({r.request_id, ReportStatus::kIncluded, id});
        const Point2 p = from_um(r.x_um, r.y_um);
        const bool near = nearest_distance(p, landmarks_) <= good_radius_m_;
        double amount = 0.0;
        if (r.task == Task::kLandmark) {
            amount = near ? 10.0 : -5.0;
        } else {
            amount = near ? -5.0 : 2.0;
            grf_points_.push_back(p);
        }
        rewards_.push_back({id, amount});
        balance_ += amount;
    }
    queued_.clear();
    ChainInput in;
    in.outcomes = outcomes_;
    in.rewards = rewards_;
    in.new_grf_points = grf_points_;
    in.balance = balance_;
    return in;
}

double nearest_distance(Point2 p, const std::vector<Point2>& points) {
    double best = std::numeric_limits<double>::infinity();
    for (const Point2& q : points) best = std::min(best, distance(p, q));
    return best;
}

RobotCoreConfig core_config_for(const MiniWorldConfig& world, RobotKind kind) {
    RobotCoreConfig c;
    c.kind = kind;
    c.ekf = ekf_config_for(world.noise, {world.visible_range_m, world.scrutable_range_m});
    c.fsm.scrutable_range_m = world.scrutable_range_m;
    c.navigator.arena = world.arena;
    return c;
}

}  // namespace swarm::robots::testing
