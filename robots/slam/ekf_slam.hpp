#pragma once
/// EKF-SLAM of one robot (paper section V-A, eq. (9)): the state is the robot's pose (x, y, yaw) and the
/// world-frame positions of the landmarks it has seen; odometry (v, omega) drives the prediction, the
/// position sensor and landmark observations drive the updates, landmarks are associated by Mahalanobis
/// gating and a landmark that matches nothing starts a new one.
///
/// The simulator's sensors add white noise drawn from uniform distributions (paper V-B); the filter models
/// uniform noise of amplitude a (values in [-a, a]) by its variance a^2/3.
///
/// This header knows nothing of the simulator's wire format: a controller converts its sensor frames into the
/// small input structs below.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "robots/common/geometry.hpp"
#include "vm/base/result.hpp"

namespace swarm::robots {

/// Why an EKF call was refused. The filter is unchanged after any error.
enum class [[nodiscard]] SlamError : uint8_t{
    kNonFiniteInput,       ///< a NaN or infinite value in the input
    kInvalidInterval,      ///< dt_s < 0, or a noise amplitude / variance < 0
    kNotPositiveDefinite,  ///< an innovation covariance could not be inverted (a programmer or tuning bug)
    kUnknownLandmark,      ///< no landmark with that id
};

/// A short name for the error.
std::string_view to_string(SlamError e) noexcept;

/// Variance of the uniform distribution on [-a, a]: a^2 / 3.
constexpr double uniform_variance(double amplitude) noexcept {
    return amplitude * amplitude / 3.0;
}

/// The frame of a landmark observation's (dx, dy).
enum class ObservationFrame : uint8_t {
    kRobot,  ///< dx forward, dy to the left of the robot: R(yaw)^T (landmark - position)
    kWorld,  ///< world axes: landmark - position
};

/// Odometry of one tick: the measured forward speed and yaw rate over dt_s (paper: u_t).
struct OdometryInput {
    double v_mps = 0.0;
    double omega_radps = 0.0;
    double dt_s = 0.0;
    /// The robot was pushed back by a wall during the interval: its wheels turned but it slid, so the motion
    /// model is wrong by up to the commanded displacement; EkfConfig::collision_var_m2 is added to x and y.
    bool collided = false;
};

/// A position-sensor reading (paper: o_t^p), world frame, optionally with a heading.
struct PositionReading {
    double x_m = 0.0;
    double y_m = 0.0;
    std::optional<double> yaw_rad;  ///< when the sensor also measures the heading
};

/// Sentinel of LandmarkObservation::sensor_id: the sensor does not identify landmarks.
inline constexpr uint32_t kNoSensorId = UINT32_MAX;

/// What the sensor says about the noise of one landmark reading.
enum class LandmarkRange : uint8_t {
    kUnknown,    ///< infer it from the measured distance (LandmarkNoiseModel)
    kVisible,    ///< outside the landmark's scrutable range
    kScrutable,  ///< inside it
};

/// One landmark-sensor reading (paper: o_t^l): the landmark relative to the robot in the configured frame.
struct LandmarkObservation {
    double dx_m = 0.0;
    double dy_m = 0.0;
    /// The sensor's identity of the landmark, used only with AssociationMode::kSensorId.
    uint32_t sensor_id = kNoSensorId;
    LandmarkRange range = LandmarkRange::kUnknown;
};

/// How observations are matched to landmarks.
enum class AssociationMode : uint8_t {
    kMahalanobis,  ///< nearest within the chi^2 gate; landmark identities are unknown (the paper's sensor)
    kSensorId,     ///< by LandmarkObservation::sensor_id; an unknown id starts a landmark. Observations without
                   ///< an id fall back to Mahalanobis gating.
};

/// Noise of the landmark sensor: uniform amplitude inside the visible range, and a smaller one inside the
/// scrutable range (paper V-B). An observation flagged kVisible or kScrutable gets that amplitude. For a
/// kUnknown one the filter picks the scrutable amplitude only when the measured distance proves that the true
/// distance is inside the scrutable range (measured <= scrutable - sqrt(2) * visible amplitude); otherwise it
/// assumes the larger one, so it never under-estimates the noise.
struct LandmarkNoiseModel {
    double visible_amplitude_m = 0.02;    ///< per-axis amplitude in the visible range
    double scrutable_amplitude_m = 0.02;  ///< per-axis amplitude in the scrutable range
    double scrutable_range_m = 0.0;       ///< 0: no scrutable range
};

/// Filter parameters. Amplitudes are those of the simulator's uniform noise.
struct EkfConfig {
    /// Per-tick uniform noise amplitude on the measured forward speed.
    double odom_v_amplitude_mps = 0.005;
    /// Per-tick uniform noise amplitude on the measured yaw rate.
    double odom_omega_amplitude_radps = 0.05;
    /// Extra process noise on x, y (m^2/s) and yaw (rad^2/s) for unmodelled effects (wheel slip, collisions
    /// with walls, the simulator's integration scheme).
    double pose_process_var_per_s = 1e-6;
    /// Added to the x and y variances for a tick whose odometry says it collided (m^2).
    double collision_var_m2 = 1e-4;
    /// Per-axis uniform noise amplitude of the position sensor.
    double position_amplitude_m = 0.05;
    /// Uniform noise amplitude of the position sensor's heading, when it reports one.
    double heading_amplitude_rad = 0.2;
    /// Landmark sensor noise.
    LandmarkNoiseModel landmark_noise;
    /// Frame of landmark observations.
    ObservationFrame frame = ObservationFrame::kRobot;
    /// Data association.
    AssociationMode association = AssociationMode::kMahalanobis;
    /// An observation matches a landmark when its squared Mahalanobis distance is below this (chi^2, 2 degrees
    /// of freedom: 9.21 is the 99% quantile).
    double gate_chi2 = 9.21;
    /// An observation starts a new landmark only when its squared Mahalanobis distance to every landmark is at
    /// least this (chi^2 2 dof 99.99%: 18.42); in between it is ambiguous and discarded.
    double new_landmark_chi2 = 18.42;
    /// Observations that would create a landmark beyond this many are discarded.
    uint32_t max_landmarks = 64;
    /// Landmark pruning: a landmark whose estimate is within visible_range_m - prune_margin_m of the robot but
    /// is not observed in `miss_limit` consecutive landmark updates is removed (it moved or was spurious).
    /// miss_limit == 0 disables pruning.
    double visible_range_m = 0.0;
    double prune_margin_m = 0.05;
    uint32_t miss_limit = 0;
};

/// One landmark of the map, as returned by EkfSlam::landmarks().
struct LandmarkEstimate {
    uint32_t id = 0;                   ///< stable for the landmark's lifetime, never reused
    Point2 position;                   ///< world-frame mean
    Eigen::Matrix2d covariance;        ///< marginal covariance of the position
    uint32_t observations = 0;         ///< updates it received (its creation counts as one)
    uint32_t sensor_id = kNoSensorId;  ///< the sensor's id of it (kSensorId association), else kNoSensorId
    bool seen_last_update = false;     ///< matched or created by the latest update_landmarks()
    bool fixed = false;                ///< set by fix_landmark()
};

/// What update_landmarks() did with its observations.
struct LandmarkUpdateStats {
    uint32_t matched = 0;        ///< associated with an existing landmark and applied
    uint32_t created = 0;        ///< started a new landmark
    uint32_t ambiguous = 0;      ///< between the gate and the new-landmark threshold: discarded
    uint32_t over_capacity = 0;  ///< would have created a landmark beyond max_landmarks: discarded
    uint32_t pruned = 0;         ///< landmarks removed by the miss rule
};

/// The filter. A value type; not thread-safe. Every method is deterministic.
class EkfSlam {
  public:
    /// A filter with no landmarks, the pose `initial` with covariance `initial_cov` (3x3, x, y, yaw).
    EkfSlam(const EkfConfig& config, const Pose2& initial, const Eigen::Matrix3d& initial_cov);

    /// Prediction by the unicycle model over dt_s, integrated exactly (a circular arc; a straight line when
    /// omega is 0).
    /// Errors: kNonFiniteInput, kInvalidInterval (dt_s < 0).
    Result<void, SlamError> predict(const OdometryInput& u);

    /// Update with a position-sensor reading (x, y, and the heading when present; the heading innovation is
    /// wrapped into (-pi, pi]). Errors: kNonFiniteInput, kNotPositiveDefinite.
    Result<void, SlamError> update_position(const PositionReading& z);

    /// Associates this tick's landmark observations (kMahalanobis: one-to-one, nearest pairs first, within the
    /// gate; kSensorId: by id), applies the matched ones, starts landmarks for the unmatched ones (kMahalanobis:
    /// only beyond the new-landmark threshold), and applies the miss rule. Call it every tick the sensor reports, with
    /// an empty span when it saw nothing, so that the miss rule counts correctly. Errors: kNonFiniteInput (nothing
    /// applied), kNotPositiveDefinite.
    Result<LandmarkUpdateStats, SlamError> update_landmarks(std::span<const LandmarkObservation> observations);

    /// Pins landmark `id` at `p` with isotropic variance `variance_m2` and removes its correlations (paper
    /// V-C: once a landmark is in the consensus set, robots freeze its location). Later observations of it
    /// then correct the pose. Errors: kUnknownLandmark, kNonFiniteInput, kInvalidInterval (variance <= 0).
    Result<void, SlamError> fix_landmark(uint32_t id, Point2 p, double variance_m2);

    /// Removes landmark `id` and its rows of the state. Errors: kUnknownLandmark.
    Result<void, SlamError> remove_landmark(uint32_t id);

    /// The pose mean (yaw in (-pi, pi]).
    [[nodiscard]] Pose2 pose() const noexcept;

    /// The pose covariance (x, y, yaw).
    [[nodiscard]] Eigen::Matrix3d pose_covariance() const;

    /// Number of landmarks in the state.
    [[nodiscard]] size_t landmark_count() const noexcept { return tracks_.size(); }

    /// All landmarks, in order of creation. `out` is cleared first (it keeps its capacity).
    void landmarks(std::vector<LandmarkEstimate>& out) const;

    /// All landmarks, in order of creation.
    [[nodiscard]] std::vector<LandmarkEstimate> landmarks() const;

    /// The full state [x, y, yaw, l1x, l1y, ...] and its covariance, for tests and diagnostics.
    [[nodiscard]] const Eigen::VectorXd& state() const noexcept { return x_; }
    [[nodiscard]] const Eigen::MatrixXd& covariance() const noexcept { return p_; }

    /// The configuration in use.
    [[nodiscard]] const EkfConfig& config() const noexcept { return config_; }

  private:
    struct Track {
        uint32_t id = 0;
        uint32_t sensor_id = kNoSensorId;
        uint32_t observations = 0;
        uint32_t misses = 0;
        bool seen = false;
        bool fixed = false;
    };

    /// Predicted observation of landmark slot j and its Jacobians w.r.t. pose (2x3) and landmark (2x2).
    void observe(size_t j, Eigen::Vector2d& h, Eigen::Matrix<double, 2, 3>& hr, Eigen::Matrix2d& hl) const;
    /// Measurement noise for an observation with measured offset z.
    [[nodiscard]] Eigen::Matrix2d landmark_noise(const Eigen::Vector2d& z, LandmarkRange range) const;
    /// Applies one D-dimensional update given P H^T (n x D), the innovation and its covariance.
    template <int D>
    Result<void, SlamError> apply(const Eigen::Matrix<double, Eigen::Dynamic, D>& pht,
                                  const Eigen::Matrix<double, D, 1>& innovation, const Eigen::Matrix<double, D, D>& s);
    Result<void, SlamError> update_one(size_t j, const LandmarkObservation& o);
    void add_landmark(const LandmarkObservation& o);
    void erase_slot(size_t j);
    [[nodiscard]] ptrdiff_t slot_of(uint32_t id) const noexcept;

    EkfConfig config_;
    Eigen::VectorXd x_;
    Eigen::MatrixXd p_;
    std::vector<Track> tracks_;
    uint32_t next_id_ = 0;
};

}  // namespace swarm::robots
