#include "contracts/task_tree/grf.hpp"

#include <algorithm>

#include "vm/fixed/accumulator.hpp"
#include "vm/fixed/exp.hpp"
#include "vm/fixed/sqrt.hpp"
#include "vm/fixed/wide.hpp"

namespace swarm::contracts::task_tree {

namespace {

using vm::wide::i128;
using vm::wide::u128;

/// floor(a / b) for b > 0.
int64_t floor_div(int64_t a, int64_t b) noexcept {
    const int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

i128 squared_distance(Point a, Point b) noexcept {
    const i128 dx = i128{a.x_um} - b.x_um;
    const i128 dy = i128{a.y_um} - b.y_um;
    return dx * dx + dy * dy;
}

size_t row_offset(size_t i) noexcept { return i * (i + 1) / 2; }

}  // namespace

std::string_view to_string(MathError e) noexcept {
    switch (e) {
        case MathError::invalid_params:
            return "task tree: invalid GRF parameters";
        case MathError::coordinate_out_of_range:
            return "task tree: coordinate out of range";
        case MathError::fixed_point:
            return "task tree: fixed-point overflow";
        case MathError::unknown_report:
            return "task tree: unknown report";
        case MathError::zero_weight:
            return "task tree: cluster with zero total deposit";
        case MathError::weight_too_large:
            return "task tree: deposit too large";
    }
    return "task tree: error";
}

Result<GrfParams, MathError> make_grf_params(int64_t l_um2, Fixed48 noise) noexcept {
    if (l_um2 < 1 || l_um2 > kMaxLengthScaleSqUm2) return fail(MathError::invalid_params);
    if (noise.raw() < (Fixed48::kOneRaw >> 30) || noise > Fixed48::one()) return fail(MathError::invalid_params);
    GrfParams p;
    p.l_um2 = l_um2;
    p.noise = noise;
    p.sigma_um = static_cast<int64_t>(vm::detail::round_isqrt(static_cast<u128>(l_um2)));
    const u128 r2 = static_cast<u128>(kLocalRadiusScales * kLocalRadiusScales) * static_cast<u128>(l_um2);
    const vm::wide::SqrtRem sr = vm::wide::isqrt(r2);
    p.cell_um = static_cast<int64_t>(sr.rem != 0 ? sr.root + 1 : sr.root);
    return p;
}

Fixed48 rbf_kernel(const GrfParams& params, Point a, Point b) noexcept {
    const i128 d2 = squared_distance(a, b);
    const i128 two_l = i128{2} * params.l_um2;
    // exp(-40) < 2^-57 is below a quarter ulp of Q16.48: an exact 0, and the quotient below stays < 2^115.
    if (d2 >= two_l * 40) return Fixed48{};
    // -d2 / (2l) rounded once; |value| < 40 so it always fits.
    const vm::FixedResult<48> arg = vm::detail::from_wide_quotient<48>(-(d2 << 48), two_l);
    const vm::FixedResult<48> k = vm::exp(*arg);
    return k ? *k : Fixed48{};
}

bool LocalGrf::in_range(Point p) const noexcept {
    return p.x_um >= -kMaxCoordinateUm && p.x_um <= kMaxCoordinateUm && p.y_um >= -kMaxCoordinateUm &&
           p.y_um <= kMaxCoordinateUm;
}

CellKey LocalGrf::cell_of(Point x) const noexcept {
    return {floor_div(x.x_um, params_.cell_um), floor_div(x.y_um, params_.cell_um)};
}

std::vector<uint32_t> LocalGrf::neighbours(Point x) const {
    const CellKey c = cell_of(x);
    std::vector<uint32_t> out;
    for (int64_t dx = -1; dx <= 1; ++dx) {
        for (int64_t dy = -1; dy <= 1; ++dy) {
            const auto it = grid_.find({c.first + dx, c.second + dy});
            if (it != grid_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<uint32_t> LocalGrf::within(Point x, int64_t radius_um) const {
    const int64_t reach = radius_um / params_.cell_um + 1;
    const CellKey c = cell_of(x);
    const i128 r2 = i128{radius_um} * radius_um;
    std::vector<uint32_t> out;
    for (auto it = grid_.lower_bound({c.first - reach, INT64_MIN}); it != grid_.end() && it->first.first <= c.first + reach;
         ++it) {
        if (it->first.second < c.second - reach || it->first.second > c.second + reach) continue;
        for (uint32_t id : it->second)
            if (squared_distance(points_[id], x) <= r2) out.push_back(id);
    }
    std::sort(out.begin(), out.end());
    return out;
}

Result<void, MathError> LocalGrf::forward(const Factor& f, Point x, std::vector<Fixed48>& k,
                                          std::vector<Fixed48>& v) {
    const size_t n = f.ids.size();
    k.resize(n);
    v.resize(n);
    for (size_t j = 0; j < n; ++j) k[j] = rbf_kernel(params_, x, points_[f.ids[j]]);
    for (size_t j = 0; j < n; ++j) {
        const Fixed48* row = f.rows.data() + row_offset(j);
        vm::FixedAccumulator<48> acc;
        acc.add(k[j]);
        for (size_t i = 0; i < j; ++i) acc.sub_product(row[i], v[i]);
        const vm::FixedResult<48> r = acc.divided_by(row[j]);
        if (!r) return fail(MathError::fixed_point);
        v[j] = *r;
    }
    return {};
}

Result<void, MathError> LocalGrf::append(Factor& f, uint32_t id) {
    std::vector<Fixed48> k, v;
    if (auto r = forward(f, points_[id], k, v); !r) return r;
    vm::FixedAccumulator<48> acc;
    acc.add(Fixed48::one()).add(params_.noise);
    for (const Fixed48& vi : v) acc.sub_product(vi, vi);
    const Fixed48 floor = *vm::sqrt(params_.noise);
    Fixed48 d = floor;
    if (acc.raw_sum() > 0) {
        const vm::FixedResult<48> s = acc.sqrt();
        if (!s) return fail(MathError::fixed_point);
        d = vm::max(*s, floor);
    }
    f.ids.push_back(id);
    f.rows.insert(f.rows.end(), v.begin(), v.end());
    f.rows.push_back(d);
    return {};
}

LocalGrf::Factor& LocalGrf::factor_for(CellKey cell) {
    auto it = factors_.find(cell);
    if (it != factors_.end()) return it->second;
    Factor& f = factors_[cell];
    const Point corner{cell.first * params_.cell_um, cell.second * params_.cell_um};
    std::vector<uint32_t> ids = neighbours(corner);
    // The cap keeps the most recent points: the field follows what robots report now.
    if (params_.neighbour_cap != 0 && ids.size() > params_.neighbour_cap)
        ids.erase(ids.begin(), ids.end() - params_.neighbour_cap);
    for (uint32_t id : ids) {
        // Cannot fail for in-range points and valid parameters (all quantities stay below 2^31).
        if (!append(f, id)) break;
    }
    return f;
}

uint64_t LocalGrf::block_size(CellKey c) const {
    uint64_t n = 0;
    for (int64_t dx = -1; dx <= 1; ++dx) {
        for (int64_t dy = -1; dy <= 1; ++dy) {
            const auto it = grid_.find({c.first + dx, c.second + dy});
            if (it != grid_.end()) n += it->second.size();
        }
    }
    return params_.neighbour_cap != 0 ? std::min<uint64_t>(n, params_.neighbour_cap) : n;
}

void LocalGrf::count_query(uint64_t n, uint64_t passes) noexcept {
    exps_ += n;
    mads_ += passes * n * (n + 1) / 2 + n;
}

Result<uint32_t, MathError> LocalGrf::insert(Point p) {
    if (!in_range(p)) return fail(MathError::coordinate_out_of_range);
    const uint32_t id = static_cast<uint32_t>(points_.size());
    points_.push_back(p);
    const CellKey c = cell_of(p);
    grid_[c].push_back(id);
    // Charged as one new Cholesky row in each of the 9 factors whose block holds p, whether or not those
    // factors are cached: the charge depends on the points only.
    for (int64_t dx = -1; dx <= 1; ++dx)
        for (int64_t dy = -1; dy <= 1; ++dy) count_query(block_size({c.first + dx, c.second + dy}), 1);
    // The new point has the largest index, so it goes last in every cached factor whose block contains it.
    for (int64_t dx = -1; dx <= 1; ++dx) {
        for (int64_t dy = -1; dy <= 1; ++dy) {
            const auto it = factors_.find({c.first + dx, c.second + dy});
            if (it == factors_.end()) continue;
            // A full factor would drop its oldest point: rebuilt on its next use instead.
            if (params_.neighbour_cap != 0 && it->second.ids.size() >= params_.neighbour_cap) {
                factors_.erase(it);
                continue;
            }
            if (auto r = append(it->second, id); !r) return fail(r.error());
        }
    }
    return id;
}

void LocalGrf::pop_back() {
    if (points_.empty()) return;
    const Point p = points_.back();
    points_.pop_back();
    const CellKey c = cell_of(p);
    auto g = grid_.find(c);
    if (g != grid_.end()) {
        g->second.pop_back();
        if (g->second.empty()) grid_.erase(g);
    }
    // Every factor whose block held p is rebuilt on its next use (a pure function of the points).
    for (int64_t dx = -1; dx <= 1; ++dx)
        for (int64_t dy = -1; dy <= 1; ++dy) factors_.erase({c.first + dx, c.second + dy});
}

Result<Fixed48, MathError> LocalGrf::variance(Point x) {
    if (!in_range(x)) return fail(MathError::coordinate_out_of_range);
    const Factor& f = factor_for(cell_of(x));
    count_query(f.ids.size(), 1);
    std::vector<Fixed48> k, v;
    if (auto r = forward(f, x, k, v); !r) return fail(r.error());
    vm::FixedAccumulator<48> acc;
    acc.add(Fixed48::one());
    for (const Fixed48& vi : v) acc.sub_product(vi, vi);
    const vm::FixedResult<48> s = acc.value();
    if (!s) return fail(MathError::fixed_point);
    return vm::max(*s, Fixed48{});
}

Result<Fixed48, MathError> LocalGrf::variance_reduction(Point x, Point p) {
    if (!in_range(x) || !in_range(p)) return fail(MathError::coordinate_out_of_range);
    const CellKey cx = cell_of(x), cp = cell_of(p);
    if (cp.first < cx.first - 1 || cp.first > cx.first + 1 || cp.second < cx.second - 1 || cp.second > cx.second + 1)
        return Fixed48{};
    const Factor& f = factor_for(cx);
    count_query(f.ids.size(), 1);
    count_query(f.ids.size(), 1);
    std::vector<Fixed48> kx, vx, kp, vp;
    if (auto r = forward(f, x, kx, vx); !r) return fail(r.error());
    if (auto r = forward(f, p, kp, vp); !r) return fail(r.error());
    // d_p^2 = 1 + noise - |v_p|^2, clamped below at noise as in append.
    vm::FixedAccumulator<48> dacc;
    dacc.add(Fixed48::one()).add(params_.noise);
    for (const Fixed48& vi : vp) dacc.sub_product(vi, vi);
    const vm::FixedResult<48> d2r = dacc.value();
    if (!d2r) return fail(MathError::fixed_point);
    const Fixed48 d2 = vm::max(*d2r, params_.noise);
    vm::FixedAccumulator<48> cacc;
    cacc.add(rbf_kernel(params_, x, p));
    for (size_t i = 0; i < vx.size(); ++i) cacc.sub_product(vx[i], vp[i]);
    const vm::FixedResult<48> c = cacc.value();
    if (!c) return fail(MathError::fixed_point);
    const vm::FixedResult<48> red = vm::mul_div(*c, *c, d2);
    if (!red) return fail(MathError::fixed_point);
    return *red;
}

Result<FieldSample, MathError> LocalGrf::sample(Point x) {
    if (!in_range(x)) return fail(MathError::coordinate_out_of_range);
    const Factor& f = factor_for(cell_of(x));
    count_query(f.ids.size(), 2);
    std::vector<Fixed48> k, v;
    if (auto r = forward(f, x, k, v); !r) return fail(r.error());
    const size_t n = f.ids.size();
    FieldSample out;
    vm::FixedAccumulator<48> var;
    var.add(Fixed48::one());
    for (const Fixed48& vi : v) var.sub_product(vi, vi);
    const vm::FixedResult<48> s = var.value();
    if (!s) return fail(MathError::fixed_point);
    out.variance = vm::max(*s, Fixed48{});
    // alpha = L^-T v by back substitution: alpha_j = (v_j - sum_{i>j} L_ij alpha_i) / L_jj, one rounding each.
    std::vector<vm::FixedAccumulator<48>> acc(n);
    for (size_t j = 0; j < n; ++j) acc[j].add(v[j]);
    std::vector<Fixed48> alpha(n);
    for (size_t i = n; i-- > 0;) {
        const Fixed48* row = f.rows.data() + row_offset(i);
        const vm::FixedResult<48> a = acc[i].divided_by(row[i]);
        if (!a) return fail(MathError::fixed_point);
        alpha[i] = *a;
        for (size_t j = 0; j < i; ++j) acc[j].sub_product(row[j], alpha[i]);
    }
    // sum_i (alpha_i k_i) (p_i - x): exact products of a Q16.48 value and an integer.
    for (size_t i = 0; i < n; ++i) {
        const vm::FixedResult<48> w = vm::mul(alpha[i], k[i]);
        if (!w) return fail(MathError::fixed_point);
        const Point p = points_[f.ids[i]];
        if (__builtin_add_overflow(out.down_x, i128{w->raw()} * (i128{p.x_um} - x.x_um), &out.down_x) ||
            __builtin_add_overflow(out.down_y, i128{w->raw()} * (i128{p.y_um} - x.y_um), &out.down_y))
            return fail(MathError::fixed_point);
    }
    return out;
}

}  // namespace swarm::contracts::task_tree
