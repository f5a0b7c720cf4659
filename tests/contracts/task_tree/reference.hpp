#pragma once
/// A double-precision model of contracts/task_tree's definitions (test code only): the same kernel, noise,
/// neighbour sets, chain order and clamping, evaluated in floating point; plus the full (non-local) GP.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "contracts/task_tree/grf.hpp"

namespace swarm::contracts::task_tree::reference {

inline double to_double(Fixed48 f) { return static_cast<double>(f.raw()) / static_cast<double>(Fixed48::kOneRaw); }

inline double kernel(const GrfParams& p, Point a, Point b) {
    const double dx = static_cast<double>(a.x_um - b.x_um), dy = static_cast<double>(a.y_um - b.y_um);
    return std::exp(-(dx * dx + dy * dy) / (2.0 * static_cast<double>(p.l_um2)));
}

/// A Cholesky factor of K + noise I over pts (in the given order), with the library's clamp d >= sqrt(noise).
struct Chol {
    std::vector<Point> pts;
    std::vector<std::vector<double>> rows;

    std::vector<double> forward(const GrfParams& p, Point x, std::vector<double>* k_out = nullptr) const {
        const size_t n = pts.size();
        std::vector<double> k(n), v(n);
        for (size_t j = 0; j < n; ++j) k[j] = kernel(p, x, pts[j]);
        for (size_t j = 0; j < n; ++j) {
            double s = k[j];
            for (size_t i = 0; i < j; ++i) s -= rows[j][i] * v[i];
            v[j] = s / rows[j][j];
        }
        if (k_out) *k_out = k;
        return v;
    }
    void append(const GrfParams& p, Point q) {
        std::vector<double> v = forward(p, q);
        double s = 1.0 + to_double(p.noise);
        for (double vi : v) s -= vi * vi;
        const double floor = std::sqrt(to_double(p.noise));
        v.push_back(std::max(s > 0 ? std::sqrt(s) : floor, floor));
        rows.push_back(std::move(v));
        pts.push_back(q);
    }
    double variance(const GrfParams& p, Point x) const {
        double s = 1.0;
        for (double vi : forward(p, x)) s -= vi * vi;
        return std::max(s, 0.0);
    }
    double reduction(const GrfParams& p, Point x, Point q) const {
        const std::vector<double> vx = forward(p, x), vq = forward(p, q);
        double d2 = 1.0 + to_double(p.noise), c = kernel(p, x, q);
        for (size_t i = 0; i < vx.size(); ++i) {
            d2 -= vq[i] * vq[i];
            c -= vx[i] * vq[i];
        }
        d2 = std::max(d2, to_double(p.noise));
        return c * c / d2;
    }
    /// -l/2 grad variance(x) = sum alpha_i k_i (p_i - x), unrounded.
    std::pair<double, double> step(const GrfParams& p, Point x) const {
        std::vector<double> k;
        std::vector<double> a = forward(p, x, &k);
        const size_t n = a.size();
        for (size_t i = n; i-- > 0;) {
            a[i] /= rows[i][i];
            for (size_t j = 0; j < i; ++j) a[j] -= rows[i][j] * a[i];
        }
        double sx = 0, sy = 0;
        for (size_t i = 0; i < n; ++i) {
            sx += a[i] * k[i] * static_cast<double>(pts[i].x_um - x.x_um);
            sy += a[i] * k[i] * static_cast<double>(pts[i].y_um - x.y_um);
        }
        return {sx, sy};
    }
};

inline Chol build(const GrfParams& p, const std::vector<Point>& pts) {
    Chol c;
    for (const Point& q : pts) c.append(p, q);
    return c;
}

/// The library's local neighbour set of x (3 x 3 cells of side cell_um around x's cell), in chain order.
inline std::vector<Point> local_set(const GrfParams& p, const std::vector<Point>& all, Point x) {
    const auto cell = [&](int64_t v) {
        return static_cast<int64_t>(std::floor(static_cast<double>(v) / static_cast<double>(p.cell_um)));
    };
    std::vector<Point> out;
    for (const Point& q : all)
        if (std::llabs(cell(q.x_um) - cell(x.x_um)) <= 1 && std::llabs(cell(q.y_um) - cell(x.y_um)) <= 1)
            out.push_back(q);
    return out;
}

}  // namespace swarm::contracts::task_tree::reference
