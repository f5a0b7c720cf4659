#pragma once
/// Clustering of a task-tree node's reports by descent on the node's GRF variance field (paper §III-IV:
/// "clustering algorithms ... cluster reports using a gradient descent on the GRF"; DESIGN.md, "Where the
/// paper is vague"), and cluster centres by eq. 5.
///
/// Definitions (part of the contract's definition):
///  - Every report descends the variance from its own location by a backtracking line search in whole
///    micrometres: from x, try x + h * u with u the unit descent direction (LocalGrf::sample); accept when
///    the variance strictly decreases, else halve h. h starts at sigma / 4 and the descent stops when
///    h < max(1, sigma / 64) um (end points then agree to well
///    within the link tolerance), the direction vanishes, or after max_steps field evaluations. The last
///    accepted x is the report's end point. (A plain fixed-rate gradient step does not work: inside a dense
///    cluster the variance is ~noise / n, so its gradient, and such a step, is micrometres.)
///  - Two reports are linked when their end points are within `tolerance_um` (default: one length scale);
///    a cluster is a connected component of that relation (single linkage, so the result does not depend
///    on any visiting order). No cluster count is preset. A cluster is named by its smallest report index
///    and lists its members ascending.
///  - Incremental: inserting report p re-runs the descents of the reports within kTouchRadiusScales
///    length scales of p, p included; other end points are kept. The clustering therefore depends on the
///    insertion (chain) order, deterministically: replaying the same chain gives the same bits.

#include <cstdint>
#include <map>
#include <span>
#include <unordered_map>
#include <vector>

#include "contracts/task_tree/grf.hpp"
#include "vm/base/result.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::contracts::task_tree {

/// Default cap on the field evaluations of one descent.
inline constexpr uint32_t kDefaultMaxSteps = 64;
/// The first trial step of a descent is sigma / kInitialStepDivisor.
inline constexpr int64_t kInitialStepDivisor = 4;
/// A descent stops once its trial step is below sigma / kStopDivisor (and at 1 um).
inline constexpr int64_t kStopDivisor = 64;
/// Inserting a report re-runs the descents of the reports within this many length scales of it: beyond 3
/// the new report's kernel is below e^-4.5 (1 %) at the report's own location.
inline constexpr int64_t kTouchRadiusScales = 3;

/// A node's report locations with their descents and clusters. Not thread-safe.
class GrfClustering {
public:
    /// tolerance_um <= 0 selects the default, params.sigma_um. redescent_cap > 0 limits the re-run descents
    /// of an insert to the new report and the redescent_cap most recent touched reports (0: all touched).
    explicit GrfClustering(const GrfParams& params, uint32_t max_steps = kDefaultMaxSteps, int64_t tolerance_um = 0,
                           uint32_t redescent_cap = 0);

    /// What an insert changed, to undo it (pop_back).
    struct Undo {
        std::vector<std::pair<uint32_t, Point>> old_ends;  ///< re-descended reports and their previous ends
    };

    /// Adds a report at p and re-runs the descents its insertion touches. Returns the report's index (chain
    /// order), or coordinate_out_of_range / fixed_point. When `undo` is given it receives what pop_back needs.
    Result<uint32_t, MathError> insert(Point p, Undo* undo = nullptr);
    /// Undoes the last insert, given its Undo record (after unretiring what was retired since).
    void pop_back(const Undo& undo);
    /// Takes a report out of the linkage: its end point is frozen and links to nothing, so it is a cluster
    /// of its own and no longer re-descended; it still shapes the GRF. No-op when already retired.
    void retire(uint32_t id);
    /// Undoes retire(id).
    void unretire(uint32_t id);
    /// True when id is retired.
    bool retired(uint32_t id) const noexcept { return id < retired_.size() && retired_[id] != 0; }
    /// The ids of the reports whose descents the last insert re-ran (the new report included), ascending.
    const std::vector<uint32_t>& last_touched() const noexcept { return last_touched_; }
    /// Reports visited by cluster queries so far (for deterministic gas).
    uint64_t visits() const noexcept { return visits_; }

    /// The number of reports.
    size_t size() const noexcept { return ends_.size(); }
    /// The end point of report id's descent (precondition: id < size()).
    Point end_point(uint32_t id) const noexcept { return ends_[id]; }
    /// The members of id's cluster, ascending. Returns unknown_report when id >= size().
    Result<std::vector<uint32_t>, MathError> cluster_of(uint32_t id) const;
    /// Every cluster of reports that are not retired, ordered by smallest member; members ascending.
    std::vector<std::vector<uint32_t>> clusters() const;
    /// The number of descents the last insert ran.
    size_t last_descents() const noexcept { return last_descents_; }
    /// The underlying field (for variance queries and rewards).
    LocalGrf& grf() noexcept { return grf_; }
    const LocalGrf& grf() const noexcept { return grf_; }
    /// The end-point link tolerance in micrometres.
    int64_t tolerance_um() const noexcept { return tolerance_um_; }

private:
    Result<Point, MathError> descend(Point start);
    void place_end(uint32_t id, Point end);
    void component(uint32_t seed, std::vector<uint8_t>& seen, std::vector<uint32_t>& out) const;
    CellKey end_cell(Point p) const noexcept;

    LocalGrf grf_;
    uint32_t max_steps_;
    int64_t tolerance_um_;
    std::vector<Point> ends_;
    /// Hash of a cell key (splitmix64 of both coordinates).
    struct CellHash {
        size_t operator()(const CellKey& k) const noexcept {
            uint64_t z = static_cast<uint64_t>(k.first) * 0x9E3779B97F4A7C15ull ^ static_cast<uint64_t>(k.second);
            z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
            z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
            return static_cast<size_t>(z ^ (z >> 31));
        }
    };
    /// End points by tolerance cell. Only looked up, never iterated, so its hash order cannot reach a result.
    std::unordered_map<CellKey, std::vector<uint32_t>, CellHash> end_grid_;
    size_t last_descents_ = 0;
    uint32_t redescent_cap_ = 0;
    std::vector<uint32_t> last_touched_;
    std::vector<uint8_t> retired_;
    mutable uint64_t visits_ = 0;
};

/// eq. 5: the deposit-weighted average of the observations, rounded to the nearest micrometre (ties away
/// from zero), computed exactly in 256-bit integers. Precondition: the spans have equal length. Returns
/// zero_weight when the deposits sum to 0 (or the spans are empty), weight_too_large for a deposit >= 2^128,
/// coordinate_out_of_range for an observation outside the coordinate range.
Result<Point, MathError> cluster_centre(std::span<const Point> observations, std::span<const uint256> deposits);

}  // namespace swarm::contracts::task_tree
