#pragma once
/// The robot's local navigation GRF (paper V-A and V-C, Fig. 10): a Gaussian random field over the
/// free-space report locations on chain plus the confirmed landmarks, whose predictive variance (eq. (7))
/// is high where nothing has been reported yet. Robots climb that variance to find unexplored space.
///
/// Kernel (eq. (8)): k(a, b) = exp(-|a - b|^2 / (2 l^2)) with l = length_scale_m; the paper writes 2l for our
/// 2 l^2, i.e. its l is our l squared. Fig. 10: the robots' l is larger than the contract's.
///
/// Local GP: the variance at x conditions only on the max_neighbours points nearest to x within
/// radius_scales * l (a uniform grid finds them), so a query costs a small Cholesky solve whatever the
/// number of points. The field is then piecewise smooth; that is fine for a stochastic walk. Double
/// precision: nothing here runs on chain.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "robots/common/geometry.hpp"

namespace swarm::robots {

/// Navigation GRF parameters.
struct GrfConfig {
    double length_scale_m = 0.3;  ///< l of the kernel
    /// Added to the covariance matrix's diagonal: reports are noisy and may coincide, and it keeps the
    /// Cholesky factorisation well conditioned.
    double noise_variance = 1e-3;
    /// Points used per query; at most kMaxGrfNeighbours. Measured against the exact GP over 1,000 reports
    /// filling half of a 2 m x 2 m arena (l = 0.3 m): the variance is off by at most 0.10 (at the edge of the
    /// reported region, where the far reports the local GP leaves out still matter) and the gradient's
    /// direction agrees to cos > 0.99 wherever its norm exceeds 0.1 per metre; with reports everywhere the
    /// error is below 1e-3.
    uint32_t max_neighbours = 48;
    double radius_scales = 3.0;  ///< only points within radius_scales * l are used (k < 0.012 beyond 3 l)
};

/// Upper bound of GrfConfig::max_neighbours (fixed-capacity matrices, no heap allocation per query).
inline constexpr uint32_t kMaxGrfNeighbours = 64;

/// The field's value and gradient at a point.
struct GrfSample {
    double variance = 1.0;    ///< predictive variance in [0, 1]; 1 where no point is within the radius
    double grad_x = 0.0;      ///< d variance / d x, per metre
    double grad_y = 0.0;      ///< d variance / d y, per metre
    uint32_t neighbours = 0;  ///< points the query conditioned on
};

/// The field. Not thread-safe: queries reuse internal scratch buffers.
class NavigationGrf {
  public:
    explicit NavigationGrf(const GrfConfig& config = {});

    /// Adds an observation location (a free-space report or a confirmed landmark). Returns false and ignores
    /// it if a coordinate is not finite.
    bool add_point(Point2 p);

    /// Number of points added.
    [[nodiscard]] size_t size() const noexcept { return points_.size(); }

    /// The points, in order of addition.
    [[nodiscard]] const std::vector<Point2>& points() const noexcept { return points_; }

    /// Removes every point.
    void clear();

    /// Variance (eq. (7)) and its gradient at x. Deterministic: the neighbour set is chosen by distance, ties
    /// by insertion order. Non-finite x gives the prior (variance 1, zero gradient).
    [[nodiscard]] GrfSample sample(Point2 x) const;

    /// The variance alone at x, conditioned on at most `max_neighbours` points (clamped to
    /// [1, config().max_neighbours]): a cheaper, coarser look for comparing far-apart places.
    [[nodiscard]] double variance(Point2 x, uint32_t max_neighbours) const;

    [[nodiscard]] const GrfConfig& config() const noexcept { return config_; }

  private:
    struct Candidate {
        double d2;
        uint32_t index;
    };
    [[nodiscard]] GrfSample evaluate(Point2 x, uint32_t max_neighbours, bool gradient) const;
    [[nodiscard]] uint64_t cell_key(int64_t cx, int64_t cy) const noexcept;
    [[nodiscard]] int64_t cell_of(double v) const noexcept;

    GrfConfig config_;
    double cell_m_;
    double radius_m_;
    std::vector<Point2> points_;
    std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;  ///< looked up only, never iterated
    mutable std::vector<Candidate> scratch_;
};

}  // namespace swarm::robots
