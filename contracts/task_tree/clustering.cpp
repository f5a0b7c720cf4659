#include "contracts/task_tree/clustering.hpp"

#include <algorithm>
#include <bit>
#include <cassert>

#include "vm/fixed/wide.hpp"

namespace swarm::contracts::task_tree {

namespace {

using vm::wide::i128;

int64_t floor_div(int64_t a, int64_t b) noexcept {
    const int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

i128 squared_distance(Point a, Point b) noexcept {
    const i128 dx = i128{a.x_um} - b.x_um;
    const i128 dy = i128{a.y_um} - b.y_um;
    return dx * dx + dy * dy;
}

/// round(n / d), ties away from zero; d > 0.
int64_t rounded_ratio(i128 n, vm::wide::u128 d) noexcept {
    const vm::wide::u128 m = vm::wide::uabs(n);
    vm::wide::u128 q = m / d;
    const vm::wide::u128 r = m % d;
    if (r >= d - r) ++q;
    return n < 0 ? -static_cast<int64_t>(q) : static_cast<int64_t>(q);
}

bool in_range(Point p) noexcept {
    return p.x_um >= -kMaxCoordinateUm && p.x_um <= kMaxCoordinateUm && p.y_um >= -kMaxCoordinateUm &&
           p.y_um <= kMaxCoordinateUm;
}

}  // namespace

GrfClustering::GrfClustering(const GrfParams& params, uint32_t max_steps, int64_t tolerance_um,
                             uint32_t redescent_cap)
    : grf_(params),
      max_steps_(max_steps),
      tolerance_um_(tolerance_um > 0 ? tolerance_um : params.sigma_um),
      redescent_cap_(redescent_cap) {
    if (tolerance_um_ < 1) tolerance_um_ = 1;
}

CellKey GrfClustering::end_cell(Point p) const noexcept {
    return {floor_div(p.x_um, tolerance_um_), floor_div(p.y_um, tolerance_um_)};
}

Result<Point, MathError> GrfClustering::descend(Point start) {
    const int64_t sigma = grf_.params().sigma_um;
    const int64_t stop = std::max<int64_t>(1, sigma / kStopDivisor);
    int64_t h = std::max<int64_t>(1, sigma / kInitialStepDivisor);
    Point x = start;
    Result<FieldSample, MathError> here = grf_.sample(x);
    if (!here) return fail(here.error());
    for (uint32_t eval = 0; eval < max_steps_ && h >= stop; ++eval) {
        // The unit descent direction, from the exact gradient scaled into 62 bits.
        const vm::wide::u128 ax = vm::wide::uabs(here->down_x), ay = vm::wide::uabs(here->down_y);
        const vm::wide::u128 big = ax > ay ? ax : ay;
        if (big == 0) break;
        const int bits = 128 - (static_cast<uint64_t>(big >> 64) != 0 ? std::countl_zero(static_cast<uint64_t>(big >> 64))
                                                                        : 64 + std::countl_zero(static_cast<uint64_t>(big)));
        const int shift = bits > 62 ? bits - 62 : 0;
        const i128 dx = here->down_x >> shift, dy = here->down_y >> shift;
        const vm::wide::u128 norm = vm::wide::isqrt(static_cast<vm::wide::u128>(dx * dx + dy * dy)).root;
        if (norm == 0) break;
        const Point cand{x.x_um + rounded_ratio(i128{h} * dx, norm), x.y_um + rounded_ratio(i128{h} * dy, norm)};
        if (cand == x || !in_range(cand)) {
            h /= 2;
            continue;
        }
        Result<FieldSample, MathError> there = grf_.sample(cand);
        if (!there) return fail(there.error());
        if (there->variance < here->variance) {
            x = cand;
            here = there;
        } else {
            h /= 2;
        }
    }
    return x;
}

void GrfClustering::place_end(uint32_t id, Point end) {
    if (id < ends_.size()) {
        auto& old = end_grid_[end_cell(ends_[id])];
        old.erase(std::lower_bound(old.begin(), old.end(), id));
        ends_[id] = end;
    } else {
        ends_.push_back(end);
    }
    auto& cell = end_grid_[end_cell(end)];
    cell.insert(std::lower_bound(cell.begin(), cell.end(), id), id);
}

Result<uint32_t, MathError> GrfClustering::insert(Point p, Undo* undo) {
    const Result<uint32_t, MathError> id = grf_.insert(p);
    if (!id) return id;
    const int64_t radius = kTouchRadiusScales * grf_.params().sigma_um;
    std::vector<uint32_t> touched = grf_.within(p, radius);
    retired_.push_back(0);
    std::erase_if(touched, [&](uint32_t r) { return retired_[r] != 0; });
    // touched is ascending and ends with the new report; the cap keeps the most recent ones.
    if (redescent_cap_ != 0 && touched.size() > size_t{redescent_cap_} + 1)
        touched.erase(touched.begin(), touched.end() - (redescent_cap_ + 1));
    last_descents_ = 0;
    if (undo) undo->old_ends.clear();
    for (uint32_t r : touched) {
        const Result<Point, MathError> end = descend(grf_.point(r));
        if (!end) return fail(end.error());
        if (undo && r < ends_.size()) undo->old_ends.emplace_back(r, ends_[r]);
        place_end(r, *end);
        ++last_descents_;
    }
    last_touched_ = std::move(touched);
    return id;
}

void GrfClustering::pop_back(const Undo& undo) {
    if (ends_.empty()) return;
    for (auto it = undo.old_ends.rbegin(); it != undo.old_ends.rend(); ++it) place_end(it->first, it->second);
    const uint32_t last = static_cast<uint32_t>(ends_.size() - 1);
    auto& cell = end_grid_[end_cell(ends_[last])];
    cell.erase(std::lower_bound(cell.begin(), cell.end(), last));
    ends_.pop_back();
    retired_.pop_back();
    grf_.pop_back();
    last_touched_.clear();
}

void GrfClustering::retire(uint32_t id) {
    if (id >= ends_.size() || retired_[id]) return;
    auto& cell = end_grid_[end_cell(ends_[id])];
    cell.erase(std::lower_bound(cell.begin(), cell.end(), id));
    retired_[id] = 1;
}

void GrfClustering::unretire(uint32_t id) {
    if (id >= ends_.size() || !retired_[id]) return;
    auto& cell = end_grid_[end_cell(ends_[id])];
    cell.insert(std::lower_bound(cell.begin(), cell.end(), id), id);
    retired_[id] = 0;
}

void GrfClustering::component(uint32_t seed, std::vector<uint8_t>& seen, std::vector<uint32_t>& out) const {
    const i128 tol2 = i128{tolerance_um_} * tolerance_um_;
    std::vector<uint32_t> stack{seed};
    seen[seed] = 1;
    while (!stack.empty()) {
        const uint32_t a = stack.back();
        stack.pop_back();
        out.push_back(a);
        ++visits_;
        const CellKey c = end_cell(ends_[a]);
        for (int64_t dx = -1; dx <= 1; ++dx) {
            for (int64_t dy = -1; dy <= 1; ++dy) {
                const auto it = end_grid_.find({c.first + dx, c.second + dy});
                if (it == end_grid_.end()) continue;
                for (uint32_t b : it->second) {
                    if (seen[b] || squared_distance(ends_[a], ends_[b]) > tol2) continue;
                    seen[b] = 1;
                    stack.push_back(b);
                }
            }
        }
    }
    std::sort(out.begin(), out.end());
}

Result<std::vector<uint32_t>, MathError> GrfClustering::cluster_of(uint32_t id) const {
    if (id >= ends_.size()) return fail(MathError::unknown_report);
    if (retired_[id]) return std::vector<uint32_t>{id};
    std::vector<uint8_t> seen(ends_.size(), 0);
    std::vector<uint32_t> out;
    component(id, seen, out);
    return out;
}

std::vector<std::vector<uint32_t>> GrfClustering::clusters() const {
    std::vector<uint8_t> seen(ends_.size(), 0);
    std::vector<std::vector<uint32_t>> out;
    for (uint32_t id = 0; id < ends_.size(); ++id) {
        if (seen[id] || retired_[id]) continue;
        out.emplace_back();
        component(id, seen, out.back());
    }
    return out;
}

namespace {

/// sum_i |o_i| w_i over positive and negative o_i separately, for one axis.
struct SignedSum {
    uint256 pos;
    uint256 neg;
};

/// round(num / den) for num = pos - neg, ties away from zero; den > 0.
int64_t rounded_quotient(const SignedSum& s, const uint256& den) {
    const bool negative = s.neg > s.pos;
    const uint256 mag = negative ? s.neg - s.pos : s.pos - s.neg;
    const DivResult qr = udivrem(mag, den);
    uint256 q = qr.quot;
    if (qr.rem >= den - qr.rem) q += 1;
    // A weighted average of in-range coordinates is in range, so q fits in int64.
    const int64_t v = static_cast<int64_t>(q.w[0]);
    return negative ? -v : v;
}

}  // namespace

Result<Point, MathError> cluster_centre(std::span<const Point> observations, std::span<const uint256> deposits) {
    assert(observations.size() == deposits.size());
    const size_t n = std::min(observations.size(), deposits.size());
    SignedSum sx, sy;
    uint256 total;
    for (size_t i = 0; i < n; ++i) {
        const uint256& w = deposits[i];
        if (w.w[2] != 0 || w.w[3] != 0) return fail(MathError::weight_too_large);
        const Point o = observations[i];
        if (!in_range(o)) return fail(MathError::coordinate_out_of_range);
        // |o| < 2^41, w < 2^128: each product < 2^169, and 2^32 of them < 2^201: no overflow.
        const uint256 px = uint256{static_cast<uint64_t>(o.x_um < 0 ? -o.x_um : o.x_um)} * w;
        const uint256 py = uint256{static_cast<uint64_t>(o.y_um < 0 ? -o.y_um : o.y_um)} * w;
        (o.x_um < 0 ? sx.neg : sx.pos) += px;
        (o.y_um < 0 ? sy.neg : sy.pos) += py;
        total += w;
    }
    if (!total) return fail(MathError::zero_weight);
    return Point{rounded_quotient(sx, total), rounded_quotient(sy, total)};
}

}  // namespace swarm::contracts::task_tree
