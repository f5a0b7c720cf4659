#pragma once
/// The local Gaussian random field of a task-tree node (paper eqs. 7 and 8; DESIGN.md, "Numerics of the
/// contract"), computed only in integers and Q16.48 fixed point so that every node gets the same bits.
///
/// Definitions (part of the contract's definition, fixed at genesis):
///  - Positions are integer micrometres; squared distances are exact (__int128).
///  - Kernel, eq. 8: k(a, b) = exp(-|a - b|^2 / (2 l)). The paper divides by 2l, not 2l^2, so `l` is read as
///    a squared length scale (unit um^2); the length scale is sigma = sqrt(l).
///  - Noise: the covariance matrix is C = K + noise * I (noise, a jitter, keeps the factor positive definite
///    when reports coincide). The prior variance at a query point is k(x, x) = 1 (no noise: eq. 7).
///  - Local GP: space is cut into square cells of side c = ceil(6 sigma) (kLocalRadiusScales). The
///    neighbour set of a query x is every stored point in the 3 x 3 block of cells around x's cell, in chain
///    (insertion) order. It contains every point within 6 length scales of x (DESIGN.md: a radius of 5-6
///    length scales keeps the error of the local GP at 2e-4..2e-3). Because the set depends only on x's cell,
///    one Cholesky factor per cell serves every query in it; the factor of a cell is a pure function of the
///    stored points (appending a new point is bit-identical to rebuilding in chain order). The field is
///    therefore piecewise defined per cell; at a cell edge it can jump by about the local-GP error (measured
///    3e-5 against the full GP), which the descent's strict-decrease test tolerates.
///  - Cholesky rows: v = L^-1 k by forward substitution, d = sqrt(1 + noise - |v|^2), every entry through
///    one exact __int128 accumulation and one rounding. Mathematically d^2 >= noise (a Schur complement of
///    K + noise I); a computed d below sqrt(noise) (only rounding can do it) is clamped to sqrt(noise).
///  - variance(x) = 1 - |L^-1 k_x|^2 (eq. 7); the reduction of adding p, seen at x, is
///    (k(x, p) - v_x . v_p)^2 / d_p^2 with d_p p's new diagonal.

#include <cstdint>
#include <map>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "vm/base/result.hpp"
#include "vm/fixed/fixed.hpp"

namespace swarm::contracts::task_tree {

using vm::Fixed48;

/// A location in the arena, in integer micrometres.
struct Point {
    int64_t x_um = 0;
    int64_t y_um = 0;
    friend constexpr bool operator==(Point, Point) noexcept = default;
};

/// Why a task-tree maths operation has no result.
enum class [[nodiscard]] MathError : uint8_t {
    invalid_params,           ///< l or noise out of the supported range
    coordinate_out_of_range,  ///< |coordinate| > kMaxCoordinateUm
    fixed_point,              ///< a fixed-point operation overflowed (not reachable for valid parameters)
    unknown_report,           ///< a report index that is not stored
    zero_weight,              ///< a cluster centre with total deposit 0
    weight_too_large,         ///< a deposit >= 2^128
};

/// A short English description, suitable as a revert reason.
std::string_view to_string(MathError e) noexcept;

/// Largest supported |coordinate| in micrometres (about 1,100 km): keeps every difference and squared
/// distance exact in __int128.
inline constexpr int64_t kMaxCoordinateUm = int64_t{1} << 40;
/// Largest supported l in um^2 (2^60 um^2, a length scale of about 1 km).
inline constexpr int64_t kMaxLengthScaleSqUm2 = int64_t{1} << 60;
/// Local GP radius in length scales (DESIGN.md: 5-6 length scales; 3 is too small).
inline constexpr int64_t kLocalRadiusScales = 6;

/// The GRF's parameters, fixed at genesis. Build with make_grf_params.
struct GrfParams {
    int64_t l_um2 = 0;        ///< eq. 8's l, a squared length scale in um^2
    Fixed48 noise;            ///< diagonal jitter of C
    int64_t sigma_um = 0;     ///< round(sqrt(l)), the length scale
    int64_t cell_um = 0;      ///< ceil(kLocalRadiusScales * sqrt(l)), the local-GP cell side
    /// The local GP of a cell uses at most this many points: the most recent ones (largest indices) of its
    /// 3 x 3 block, in chain order. 0 means no cap.
    uint32_t neighbour_cap = 0;
};

/// Default noise: 2^-10 (about 1e-3), exact in binary; enough to keep the factor of 30 coincident reports
/// well conditioned in Q16.48 while changing a variance of an isolated point by only 1e-3.
inline constexpr Fixed48 kDefaultNoise = Fixed48::from_raw(Fixed48::kOneRaw >> 10);

/// Validated parameters. Returns invalid_params unless 1 <= l_um2 <= kMaxLengthScaleSqUm2 and
/// 2^-30 <= noise <= 1.
Result<GrfParams, MathError> make_grf_params(int64_t l_um2, Fixed48 noise = kDefaultNoise) noexcept;

/// eq. 8 for a and b (both inside the coordinate range; a programmer error otherwise). exp underflows to an
/// exact 0 for |a - b|^2 >= 80 l. Never fails for valid parameters.
Fixed48 rbf_kernel(const GrfParams& params, Point a, Point b) noexcept;

/// The variance and its descent direction at a point (LocalGrf::sample).
struct FieldSample {
    Fixed48 variance;
    __int128 down_x = 0;  ///< -(l / 2) d variance / dx, in um * 2^48
    __int128 down_y = 0;  ///< -(l / 2) d variance / dy, in um * 2^48
};

/// The integer coordinates of a local-GP cell.
using CellKey = std::pair<int64_t, int64_t>;

/// The local GRF over a growing set of points (chain order). Not thread-safe: queries fill a cache.
class LocalGrf {
public:
    explicit LocalGrf(const GrfParams& params) : params_(params) {}

    /// Appends p (chain order). Returns its index, or coordinate_out_of_range.
    Result<uint32_t, MathError> insert(Point p);
    /// Removes the last point (undoes the last insert). No-op when empty.
    void pop_back();
    /// Work charged so far, for deterministic gas: kernel evaluations (exp) and fixed-point multiply-adds,
    /// counted by formula from neighbour-set sizes (never from what the factor cache happened to hold), so
    /// both are pure functions of the sequence of calls made on the field.
    uint64_t exp_count() const noexcept { return exps_; }
    uint64_t mad_count() const noexcept { return mads_; }

    /// The number of stored points.
    size_t size() const noexcept { return points_.size(); }
    /// The point with index i (precondition: i < size()).
    Point point(uint32_t i) const noexcept { return points_[i]; }
    /// The parameters.
    const GrfParams& params() const noexcept { return params_; }

    /// The cell containing x.
    CellKey cell_of(Point x) const noexcept;
    /// The neighbour set of a query at x: indices of the points in the 3 x 3 block around x's cell, ascending.
    std::vector<uint32_t> neighbours(Point x) const;
    /// Indices of the stored points within `radius_um` of x, ascending.
    std::vector<uint32_t> within(Point x, int64_t radius_um) const;

    /// eq. 7 at x with the local GP of x. Returns coordinate_out_of_range or fixed_point.
    Result<Fixed48, MathError> variance(Point x);
    /// The variance at x that adding p (not stored) would remove, in the local GP of x (0 when p is outside
    /// x's block). Returns coordinate_out_of_range or fixed_point.
    Result<Fixed48, MathError> variance_reduction(Point x, Point p);

    /// The variance at x and the descent direction of the variance there, in the local GP of x:
    ///   down = -(l / 2) grad variance(x) = sum_i alpha_i k(x, p_i) (p_i - x),  alpha = C^-1 k_x,
    /// in micrometres scaled by 2^48 (each alpha_i k_i rounded once, the sum exact). Returns
    /// coordinate_out_of_range or fixed_point.
    Result<FieldSample, MathError> sample(Point x);

private:
    /// A Cholesky factor of C restricted to a cell's neighbour set, in chain order.
    struct Factor {
        std::vector<uint32_t> ids;
        std::vector<Fixed48> rows;      ///< packed lower triangle, row i at offset i (i + 1) / 2
    };

    Factor& factor_for(CellKey cell);
    /// The (capped) size of the neighbour set of queries in cell c.
    uint64_t block_size(CellKey c) const;
    /// Charges one query over n points with `passes` triangular solves.
    void count_query(uint64_t n, uint64_t passes) noexcept;
    Result<void, MathError> append(Factor& f, uint32_t id);
    /// v = L^-1 k_x for the factor's points. Returns fixed_point on overflow.
    Result<void, MathError> forward(const Factor& f, Point x, std::vector<Fixed48>& k, std::vector<Fixed48>& v);
    bool in_range(Point p) const noexcept;

    GrfParams params_;
    std::vector<Point> points_;
    std::map<CellKey, std::vector<uint32_t>> grid_;
    std::map<CellKey, Factor> factors_;
    uint64_t exps_ = 0;
    uint64_t mads_ = 0;
};

}  // namespace swarm::contracts::task_tree
