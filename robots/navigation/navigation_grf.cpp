#include "robots/navigation/navigation_grf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <tuple>

namespace swarm::robots {

namespace {

constexpr int64_t kMaxCell = int64_t{1} << 30;

using LocalMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxGrfNeighbours, kMaxGrfNeighbours>;
using LocalVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxGrfNeighbours, 1>;

}  // namespace

NavigationGrf::NavigationGrf(const GrfConfig& config) : config_(config) {
    if (!(config_.length_scale_m > 0.0)) config_.length_scale_m = 0.3;
    if (!(config_.noise_variance > 0.0)) config_.noise_variance = 1e-6;
    if (!(config_.radius_scales > 0.0)) config_.radius_scales = 3.0;
    config_.max_neighbours = std::clamp<uint32_t>(config_.max_neighbours, 1, kMaxGrfNeighbours);
    radius_m_ = config_.radius_scales * config_.length_scale_m;
    // Cells of one length scale: a dense field answers from the 3 x 3 cells around the query, a sparse one
    // widens the search up to the radius.
    cell_m_ = config_.length_scale_m;
}

int64_t NavigationGrf::cell_of(double v) const noexcept {
    const double c = std::floor(v / cell_m_);
    if (c > static_cast<double>(kMaxCell)) return kMaxCell;
    if (c < -static_cast<double>(kMaxCell)) return -kMaxCell;
    return static_cast<int64_t>(c);
}

uint64_t NavigationGrf::cell_key(int64_t cx, int64_t cy) const noexcept {
    return (static_cast<uint64_t>(static_cast<uint32_t>(cx)) << 32) | static_cast<uint32_t>(cy);
}

bool NavigationGrf::add_point(Point2 p) {
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) return false;
    const auto index = static_cast<uint32_t>(points_.size());
    points_.push_back(p);
    cells_[cell_key(cell_of(p.x_m), cell_of(p.y_m))].push_back(index);
    return true;
}

void NavigationGrf::clear() {
    points_.clear();
    cells_.clear();
}

GrfSample NavigationGrf::sample(Point2 x) const {
    return evaluate(x, config_.max_neighbours, true);
}

double NavigationGrf::variance(Point2 x, uint32_t max_neighbours) const {
    return evaluate(x, std::clamp<uint32_t>(max_neighbours, 1, config_.max_neighbours), false).variance;
}

GrfSample NavigationGrf::evaluate(Point2 x, uint32_t max_neighbours, bool gradient) const {
    GrfSample out;
    if (!std::isfinite(x.x_m) || !std::isfinite(x.y_m) || points_.empty()) return out;

    // Collect every point within r, for r growing from one cell to the full radius: once at least
    // max_neighbours points lie within r, the max_neighbours nearest are among them.
    double r = std::min(cell_m_, radius_m_);
    for (;;) {
        scratch_.clear();
        const double r2 = r * r;
        const int64_t x0 = cell_of(x.x_m - r), x1 = cell_of(x.x_m + r);
        const int64_t y0 = cell_of(x.y_m - r), y1 = cell_of(x.y_m + r);
        for (int64_t cx = x0; cx <= x1; ++cx) {
            for (int64_t cy = y0; cy <= y1; ++cy) {
                const auto it = cells_.find(cell_key(cx, cy));
                if (it == cells_.end()) continue;
                for (uint32_t i : it->second) {
                    const double d2 = distance_sq(x, points_[i]);
                    if (d2 <= r2) scratch_.push_back({d2, i});
                }
            }
        }
        if (scratch_.size() >= max_neighbours || r >= radius_m_) break;
        r = std::min(2.0 * r, radius_m_);
    }
    if (scratch_.empty()) return out;
    auto nearer = [](const Candidate& a, const Candidate& b) {
        return std::tie(a.d2, a.index) < std::tie(b.d2, b.index);
    };
    size_t n = scratch_.size();
    if (n > max_neighbours) {
        std::nth_element(scratch_.begin(), scratch_.begin() + max_neighbours, scratch_.end(), nearer);
        n = max_neighbours;
    }
    // Insertion order inside the set, so the factorisation (and its rounding) depends only on the points.
    std::sort(scratch_.begin(), scratch_.begin() + static_cast<ptrdiff_t>(n),
              [](const Candidate& a, const Candidate& b) { return a.index < b.index; });

    const double inv_2l2 = 1.0 / (2.0 * config_.length_scale_m * config_.length_scale_m);
    const auto m = static_cast<Eigen::Index>(n);
    // Squared distances of the strict lower triangle and of the query, packed, then one vectorised exp over
    // them all (the kernel of eq. (8)), then unpacked into the symmetric matrix.
    constexpr int kPacked = kMaxGrfNeighbours * (kMaxGrfNeighbours + 1) / 2;
    using Packed = Eigen::Array<double, Eigen::Dynamic, 1, 0, kPacked, 1>;
    Packed d2(m * (m - 1) / 2 + m);
    Eigen::Index at = 0;
    for (Eigen::Index i = 0; i < m; ++i) {
        const Point2& pi = points_[scratch_[static_cast<size_t>(i)].index];
        for (Eigen::Index j = 0; j < i; ++j)
            d2(at++) = distance_sq(pi, points_[scratch_[static_cast<size_t>(j)].index]);
    }
    for (Eigen::Index i = 0; i < m; ++i) d2(at++) = scratch_[static_cast<size_t>(i)].d2;
    const Packed kern = (d2 * -inv_2l2).exp();
    LocalMatrix c(m, m);
    LocalVector k(m);
    at = 0;
    for (Eigen::Index i = 0; i < m; ++i) {
        c(i, i) = 1.0 + config_.noise_variance;
        for (Eigen::Index j = 0; j < i; ++j) {
            c(i, j) = kern(at);
            c(j, i) = kern(at);
            ++at;
        }
    }
    for (Eigen::Index i = 0; i < m; ++i) k(i) = kern(at++);
    const Eigen::LLT<LocalMatrix> llt(c);
    if (llt.info() != Eigen::Success) return out;  // cannot happen with a positive nugget; keep the prior
    const LocalVector alpha = llt.solve(k);        // C^-1 k
    // Eq. (7) with Cov(x, x) = 1.
    out.variance = std::clamp(1.0 - k.dot(alpha), 0.0, 1.0);
    out.neighbours = static_cast<uint32_t>(n);
    if (!gradient) return out;
    // d/dx (1 - k^T C^-1 k) = -2 alpha^T dk/dx, dk_i/dx = -k_i (x - p_i) / l^2.
    double gx = 0.0, gy = 0.0;
    for (Eigen::Index i = 0; i < m; ++i) {
        const Point2& pi = points_[scratch_[static_cast<size_t>(i)].index];
        const double w = alpha(i) * k(i);
        gx += w * (x.x_m - pi.x_m);
        gy += w * (x.y_m - pi.y_m);
    }
    out.grad_x = 4.0 * inv_2l2 * gx;  // 2 / l^2 = 4 * (1 / (2 l^2))
    out.grad_y = 4.0 * inv_2l2 * gy;
    return out;
}

}  // namespace swarm::robots
