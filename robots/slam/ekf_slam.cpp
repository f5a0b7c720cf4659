#include "robots/slam/ekf_slam.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

namespace swarm::robots {

namespace {

constexpr Eigen::Index kPoseDim = 3;

inline Eigen::Index slot_index(size_t j) noexcept {
    return kPoseDim + 2 * static_cast<Eigen::Index>(j);
}

bool finite(double v) noexcept {
    return std::isfinite(v);
}

}  // namespace

std::string_view to_string(SlamError e) noexcept {
    switch (e) {
        case SlamError::kNonFiniteInput:
            return "non-finite input";
        case SlamError::kInvalidInterval:
            return "negative interval or variance";
        case SlamError::kNotPositiveDefinite:
            return "innovation covariance not positive definite";
        case SlamError::kUnknownLandmark:
            return "unknown landmark";
    }
    return "unknown slam error";
}

EkfSlam::EkfSlam(const EkfConfig& config, const Pose2& initial, const Eigen::Matrix3d& initial_cov)
    : config_(config), x_(kPoseDim), p_(initial_cov) {
    x_ << initial.x_m, initial.y_m, wrap_angle(initial.yaw_rad);
    p_ = 0.5 * (p_ + p_.transpose()).eval();
}

Result<void, SlamError> EkfSlam::predict(const OdometryInput& u) {
    if (!finite(u.v_mps) || !finite(u.omega_radps) || !finite(u.dt_s)) return fail(SlamError::kNonFiniteInput);
    if (u.dt_s < 0.0) return fail(SlamError::kInvalidInterval);
    if (u.dt_s == 0.0) return {};

    const double dt = u.dt_s;
    const double v = u.v_mps;
    // Exact unicycle arc (as the simulator integrates it): the chord points along the midpoint heading and has
    // length v dt sinc(a) with a = omega dt / 2.
    const double a = 0.5 * u.omega_radps * dt;
    double sinc = 1.0 - a * a / 6.0;  // series below 1e-4: exact to double precision
    double dsinc = -a / 3.0;          // d sinc / d a
    if (std::abs(a) >= 1e-4) {
        sinc = std::sin(a) / a;
        dsinc = (a * std::cos(a) - std::sin(a)) / (a * a);
    }
    const double chord = v * dt * sinc;
    const double yaw_mid = x_(2) + a;
    const double c = std::cos(yaw_mid);
    const double s = std::sin(yaw_mid);

    x_(0) += chord * c;
    x_(1) += chord * s;
    x_(2) = wrap_angle(x_(2) + u.omega_radps * dt);

    // Jacobian of the motion model w.r.t. the pose, and w.r.t. the control (v, omega).
    Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
    f(0, 2) = -chord * s;
    f(1, 2) = chord * c;
    const double dchord_domega = v * dt * dsinc * 0.5 * dt;
    Eigen::Matrix<double, 3, 2> g;
    g << dt * sinc * c, dchord_domega * c - chord * s * 0.5 * dt,  //
        dt * sinc * s, dchord_domega * s + chord * c * 0.5 * dt,   //
        0.0, dt;
    // The odometry noise is uniform per tick on each of v and omega (paper V-B).
    const Eigen::Vector2d m(uniform_variance(config_.odom_v_amplitude_mps),
                            uniform_variance(config_.odom_omega_amplitude_radps));

    const Eigen::Index n = x_.size();
    Eigen::Matrix3d prr = f * p_.topLeftCorner<3, 3>() * f.transpose() + g * m.asDiagonal() * g.transpose();
    prr.diagonal().array() += config_.pose_process_var_per_s * dt;
    if (u.collided) {
        prr(0, 0) += config_.collision_var_m2;
        prr(1, 1) += config_.collision_var_m2;
    }
    p_.topLeftCorner<3, 3>() = 0.5 * (prr + prr.transpose());
    if (n > kPoseDim) {
        const Eigen::MatrixXd prl = f * p_.topRightCorner(3, n - kPoseDim);
        p_.topRightCorner(3, n - kPoseDim) = prl;
        p_.bottomLeftCorner(n - kPoseDim, 3) = prl.transpose();
    }
    return {};
}

template <int D>
Result<void, SlamError> EkfSlam::apply(const Eigen::Matrix<double, Eigen::Dynamic, D>& pht,
                                       const Eigen::Matrix<double, D, 1>& innovation,
                                       const Eigen::Matrix<double, D, D>& s) {
    const Eigen::LLT<Eigen::Matrix<double, D, D>> llt(s);
    if (llt.info() != Eigen::Success) return fail(SlamError::kNotPositiveDefinite);
    // K = P H^T S^-1, formed as (S^-1 (P H^T)^T)^T since S is symmetric.
    const Eigen::Matrix<double, Eigen::Dynamic, D> k = llt.solve(pht.transpose()).transpose();
    x_ += k * innovation;
    x_(2) = wrap_angle(x_(2));
    // P - K S K^T = P - (P H^T) S^-1 (P H^T)^T: symmetric by construction; averaging removes rounding skew.
    p_.noalias() -= k * pht.transpose();
    p_ = 0.5 * (p_ + p_.transpose()).eval();
    return {};
}

Result<void, SlamError> EkfSlam::update_position(const PositionReading& z) {
    if (!finite(z.x_m) || !finite(z.y_m) || (z.yaw_rad && !finite(*z.yaw_rad))) {
        return fail(SlamError::kNonFiniteInput);
    }
    if (!z.yaw_rad) {
        const Eigen::Matrix<double, Eigen::Dynamic, 2> pht = p_.leftCols<2>();  // H = [I2 0 ...]
        Eigen::Matrix2d s = p_.topLeftCorner<2, 2>();
        s.diagonal().array() += uniform_variance(config_.position_amplitude_m);
        return apply<2>(pht, Eigen::Vector2d(z.x_m - x_(0), z.y_m - x_(1)), s);
    }
    const Eigen::Matrix<double, Eigen::Dynamic, 3> pht = p_.leftCols<3>();  // H = [I3 0 ...]
    Eigen::Matrix3d s = p_.topLeftCorner<3, 3>();
    s(0, 0) += uniform_variance(config_.position_amplitude_m);
    s(1, 1) += uniform_variance(config_.position_amplitude_m);
    s(2, 2) += uniform_variance(config_.heading_amplitude_rad);
    const Eigen::Vector3d innovation(z.x_m - x_(0), z.y_m - x_(1), wrap_angle(*z.yaw_rad - x_(2)));
    return apply<3>(pht, innovation, s);
}

void EkfSlam::observe(size_t j, Eigen::Vector2d& h, Eigen::Matrix<double, 2, 3>& hr, Eigen::Matrix2d& hl) const {
    const Eigen::Index k = slot_index(j);
    const double dx = x_(k) - x_(0);
    const double dy = x_(k + 1) - x_(1);
    if (config_.frame == ObservationFrame::kWorld) {
        h << dx, dy;
        hr << -1.0, 0.0, 0.0, 0.0, -1.0, 0.0;
        hl.setIdentity();
        return;
    }
    // h = R(yaw)^T (l - p).
    const double c = std::cos(x_(2));
    const double s = std::sin(x_(2));
    h << c * dx + s * dy, -s * dx + c * dy;
    hr << -c, -s, h(1),  //
        s, -c, -h(0);
    hl << c, s,  //
        -s, c;
}

Eigen::Matrix2d EkfSlam::landmark_noise(const Eigen::Vector2d& z, LandmarkRange range) const {
    const LandmarkNoiseModel& model = config_.landmark_noise;
    double amplitude = model.visible_amplitude_m;
    if (range == LandmarkRange::kScrutable) {
        amplitude = model.scrutable_amplitude_m;
    } else if (range == LandmarkRange::kUnknown && model.scrutable_range_m > 0.0 &&
               z.norm() <= model.scrutable_range_m - std::numbers::sqrt2 * model.visible_amplitude_m) {
        amplitude = model.scrutable_amplitude_m;
    }
    // Isotropic: the same on both axes, so it does not matter in which frame the simulator adds it.
    return Eigen::Matrix2d::Identity() * uniform_variance(amplitude);
}

Result<void, SlamError> EkfSlam::update_one(size_t j, const LandmarkObservation& o) {
    const Eigen::Vector2d z(o.dx_m, o.dy_m);
    Eigen::Vector2d h;
    Eigen::Matrix<double, 2, 3> hr;
    Eigen::Matrix2d hl;
    observe(j, h, hr, hl);
    const Eigen::Index k = slot_index(j);
    // H has non-zeros only in the pose columns and the landmark's two columns.
    const Eigen::Matrix<double, Eigen::Dynamic, 2> pht =
        p_.leftCols<3>() * hr.transpose() + p_.middleCols(k, 2) * hl.transpose();
    const Eigen::Matrix2d s = hr * pht.topRows<3>() + hl * pht.middleRows(k, 2) + landmark_noise(z, o.range);
    return apply<2>(pht, z - h, s);
}

void EkfSlam::add_landmark(const LandmarkObservation& o) {
    const Eigen::Vector2d z(o.dx_m, o.dy_m);
    const Eigen::Index n = x_.size();
    Eigen::Matrix<double, 2, 3> gr;
    Eigen::Matrix2d gz;
    Eigen::Vector2d l;
    if (config_.frame == ObservationFrame::kWorld) {
        l << x_(0) + z(0), x_(1) + z(1);
        gr << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0;
        gz.setIdentity();
    } else {
        const double c = std::cos(x_(2));
        const double s = std::sin(x_(2));
        l << x_(0) + c * z(0) - s * z(1), x_(1) + s * z(0) + c * z(1);
        gr << 1.0, 0.0, -s * z(0) - c * z(1),  //
            0.0, 1.0, c * z(0) - s * z(1);
        gz << c, -s, s, c;
    }
    const Eigen::MatrixXd cross = gr * p_.topRows<3>();  // 2 x n
    const Eigen::Matrix2d pll =
        gr * p_.topLeftCorner<3, 3>() * gr.transpose() + gz * landmark_noise(z, o.range) * gz.transpose();

    x_.conservativeResize(n + 2);
    x_.tail<2>() = l;
    p_.conservativeResize(n + 2, n + 2);
    p_.bottomLeftCorner(2, n) = cross;
    p_.topRightCorner(n, 2) = cross.transpose();
    p_.bottomRightCorner<2, 2>() = 0.5 * (pll + pll.transpose());

    Track t;
    t.id = next_id_++;
    t.sensor_id = config_.association == AssociationMode::kSensorId ? o.sensor_id : kNoSensorId;
    t.observations = 1;
    t.seen = true;
    tracks_.push_back(t);
}

Result<LandmarkUpdateStats, SlamError> EkfSlam::update_landmarks(std::span<const LandmarkObservation> observations) {
    for (const auto& o : observations) {
        if (!finite(o.dx_m) || !finite(o.dy_m)) return fail(SlamError::kNonFiniteInput);
    }
    LandmarkUpdateStats stats;
    for (auto& t : tracks_) t.seen = false;

    const size_t num_obs = observations.size();
    const size_t num_lm = tracks_.size();
    std::vector<ptrdiff_t> assigned(num_obs, -1);
    std::vector<bool> new_by_id(num_obs, false);  // an identified observation of a landmark not in the map
    std::vector<bool> taken(num_lm, false);

    // kSensorId: identified observations match by id; only the others go through gating below.
    const bool by_id = config_.association == AssociationMode::kSensorId;
    if (by_id) {
        for (size_t i = 0; i < num_obs; ++i) {
            const uint32_t id = observations[i].sensor_id;
            if (id == kNoSensorId) continue;
            new_by_id[i] = true;
            for (size_t j = 0; j < num_lm; ++j) {
                if (tracks_[j].sensor_id == id && !taken[j]) {
                    assigned[i] = static_cast<ptrdiff_t>(j);
                    taken[j] = true;
                    new_by_id[i] = false;
                    break;
                }
            }
        }
    }
    auto gated = [&](size_t i) { return assigned[i] < 0 && !new_by_id[i]; };

    // Squared Mahalanobis distance of every (observation, landmark) pair at the predicted state.
    struct Pair {
        double d2;
        size_t obs;
        size_t lm;
    };
    std::vector<Pair> candidates;
    std::vector<double> min_d2(num_obs, std::numeric_limits<double>::infinity());
    const Eigen::Matrix3d prr = p_.topLeftCorner<3, 3>();
    for (size_t j = 0; j < num_lm; ++j) {
        if (taken[j]) continue;
        Eigen::Vector2d h;
        Eigen::Matrix<double, 2, 3> hr;
        Eigen::Matrix2d hl;
        observe(j, h, hr, hl);
        const Eigen::Index k = slot_index(j);
        const Eigen::Matrix<double, 3, 2> prl = p_.block<3, 2>(0, k);
        const Eigen::Matrix2d cross = hr * prl * hl.transpose();
        const Eigen::Matrix2d hph =
            hr * prr * hr.transpose() + cross + cross.transpose() + hl * p_.block<2, 2>(k, k) * hl.transpose();
        for (size_t i = 0; i < num_obs; ++i) {
            if (!gated(i)) continue;
            const Eigen::Vector2d z(observations[i].dx_m, observations[i].dy_m);
            const Eigen::Matrix2d s = hph + landmark_noise(z, observations[i].range);
            const double det = s.determinant();
            if (!(det > 0.0)) continue;
            const Eigen::Vector2d nu = z - h;
            // Closed-form 2x2 inverse: nu^T S^-1 nu.
            const double d2 = (s(1, 1) * nu(0) * nu(0) - 2.0 * s(0, 1) * nu(0) * nu(1) + s(0, 0) * nu(1) * nu(1)) / det;
            min_d2[i] = std::min(min_d2[i], d2);
            if (d2 < config_.gate_chi2) candidates.push_back({d2, i, j});
        }
    }
    // Nearest pairs first, one landmark per observation and one observation per landmark; index order breaks
    // ties so the result never depends on the sort's stability.
    std::sort(candidates.begin(), candidates.end(),
              [](const Pair& a, const Pair& b) { return std::tie(a.d2, a.obs, a.lm) < std::tie(b.d2, b.obs, b.lm); });
    for (const Pair& p : candidates) {
        if (assigned[p.obs] >= 0 || taken[p.lm]) continue;
        assigned[p.obs] = static_cast<ptrdiff_t>(p.lm);
        taken[p.lm] = true;
    }
    for (size_t i = 0; i < num_obs; ++i) {
        if (assigned[i] < 0) continue;
        const auto j = static_cast<size_t>(assigned[i]);
        if (auto r = update_one(j, observations[i]); !r) return fail(r.error());
        tracks_[j].seen = true;
        tracks_[j].misses = 0;
        ++tracks_[j].observations;
        ++stats.matched;
    }
    for (size_t i = 0; i < num_obs; ++i) {
        if (assigned[i] >= 0) continue;
        if (new_by_id[i]) {
            // The same new id twice in one frame: keep the first.
            bool duplicate = false;
            for (const Track& t : tracks_) duplicate = duplicate || t.sensor_id == observations[i].sensor_id;
            if (duplicate) {
                ++stats.ambiguous;
                continue;
            }
        } else if (min_d2[i] < config_.new_landmark_chi2) {
            ++stats.ambiguous;
            continue;
        }
        if (tracks_.size() >= config_.max_landmarks) {
            ++stats.over_capacity;
            continue;
        }
        add_landmark(observations[i]);
        ++stats.created;
    }

    if (config_.miss_limit > 0 && config_.visible_range_m > 0.0) {
        const Point2 robot{x_(0), x_(1)};
        const double expect_range = config_.visible_range_m - config_.prune_margin_m;
        for (size_t j = tracks_.size(); j-- > 0;) {
            Track& t = tracks_[j];
            if (t.seen || t.fixed) continue;
            const Eigen::Index k = slot_index(j);
            if (distance(robot, {x_(k), x_(k + 1)}) >= expect_range) continue;
            if (++t.misses >= config_.miss_limit) {
                erase_slot(j);
                ++stats.pruned;
            }
        }
    }
    return stats;
}

ptrdiff_t EkfSlam::slot_of(uint32_t id) const noexcept {
    for (size_t j = 0; j < tracks_.size(); ++j) {
        if (tracks_[j].id == id) return static_cast<ptrdiff_t>(j);
    }
    return -1;
}

void EkfSlam::erase_slot(size_t j) {
    const Eigen::Index n = x_.size();
    const Eigen::Index k = slot_index(j);
    const Eigen::Index tail = n - (k + 2);
    if (tail > 0) {
        x_.segment(k, tail) = x_.tail(tail).eval();
        p_.middleRows(k, tail) = p_.bottomRows(tail).eval();
        p_.middleCols(k, tail) = p_.rightCols(tail).eval();
    }
    x_.conservativeResize(n - 2);
    p_.conservativeResize(n - 2, n - 2);
    tracks_.erase(tracks_.begin() + static_cast<ptrdiff_t>(j));
}

Result<void, SlamError> EkfSlam::fix_landmark(uint32_t id, Point2 p, double variance_m2) {
    const ptrdiff_t j = slot_of(id);
    if (j < 0) return fail(SlamError::kUnknownLandmark);
    if (!finite(p.x_m) || !finite(p.y_m) || !finite(variance_m2)) return fail(SlamError::kNonFiniteInput);
    if (!(variance_m2 > 0.0)) return fail(SlamError::kInvalidInterval);
    const Eigen::Index k = slot_index(static_cast<size_t>(j));
    x_(k) = p.x_m;
    x_(k + 1) = p.y_m;
    // Zeroing a landmark's rows and columns leaves a principal submatrix and a diagonal block: still PSD.
    p_.middleRows(k, 2).setZero();
    p_.middleCols(k, 2).setZero();
    p_(k, k) = variance_m2;
    p_(k + 1, k + 1) = variance_m2;
    tracks_[static_cast<size_t>(j)].fixed = true;
    return {};
}

Result<void, SlamError> EkfSlam::remove_landmark(uint32_t id) {
    const ptrdiff_t j = slot_of(id);
    if (j < 0) return fail(SlamError::kUnknownLandmark);
    erase_slot(static_cast<size_t>(j));
    return {};
}

Pose2 EkfSlam::pose() const noexcept {
    return {x_(0), x_(1), x_(2)};
}

Eigen::Matrix3d EkfSlam::pose_covariance() const {
    return p_.topLeftCorner<3, 3>();
}

void EkfSlam::landmarks(std::vector<LandmarkEstimate>& out) const {
    out.clear();
    for (size_t j = 0; j < tracks_.size(); ++j) {
        const Eigen::Index k = slot_index(j);
        LandmarkEstimate e;
        e.id = tracks_[j].id;
        e.position = {x_(k), x_(k + 1)};
        e.covariance = p_.block<2, 2>(k, k);
        e.observations = tracks_[j].observations;
        e.sensor_id = tracks_[j].sensor_id;
        e.seen_last_update = tracks_[j].seen;
        e.fixed = tracks_[j].fixed;
        out.push_back(e);
    }
}

std::vector<LandmarkEstimate> EkfSlam::landmarks() const {
    std::vector<LandmarkEstimate> out;
    landmarks(out);
    return out;
}

}  // namespace swarm::robots
