#include "robots/behaviour/task_fsm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace swarm::robots {

namespace {

/// Outcomes of requests older than this many are no longer awaited (a client that never answers must not
/// make the FSM grow without bound).
constexpr size_t kMaxOutstanding = 64;

/// Positions beyond this magnitude cannot be encoded in int64 micrometres with margin.
constexpr double kMaxCoordinateM = 1e9;

int64_t to_um(double m) noexcept {
    return static_cast<int64_t>(std::llround(m * 1e6));
}

MotionCommand walk(MotionMode mode) noexcept {
    return {mode, {}};
}

MotionCommand go_to(Point2 p) noexcept {
    return {MotionMode::kGoTo, p};
}

}  // namespace

std::string_view to_string(FsmState s) noexcept {
    switch (s) {
        case FsmState::kScout:
            return "scout";
        case FsmState::kLandmarkLocalization:
            return "landmark_localization";
        case FsmState::kFreeSpaceExploration:
            return "free_space_exploration";
        case FsmState::kReport:
            return "report";
    }
    return "unknown";
}

TaskFsm::TaskFsm(const FsmConfig& config, uint64_t seed) : config_(config), rng_(seed), bandit_(config.bandit) {}

void TaskFsm::enter(FsmState s) {
    state_ = s;
    transitioned_ = true;
    target_landmark_.reset();
    target_proposal_.reset();
}

FsmOutput TaskFsm::step(const FsmInput& in) {
    FsmOutput out;
    transitioned_ = false;
    apply_outcomes(in, out);
    switch (state_) {
        case FsmState::kScout:
            scout(out);
            break;
        case FsmState::kLandmarkLocalization:
            localize(in, out);
            break;
        case FsmState::kFreeSpaceExploration:
            explore(in, out);
            break;
        case FsmState::kReport:
            report(out);
            break;
    }
    out.state = state_;
    out.task = task_;
    ticks_in_state_ = transitioned_ ? 0 : ticks_in_state_ + 1;
    ++tick_;
    return out;
}

void TaskFsm::apply_outcomes(const FsmInput& in, FsmOutput& out) {
    for (const ReportOutcome& o : in.outcomes) {
        const auto it = outstanding_.find(o.request_id);
        if (it == outstanding_.end()) continue;
        if (o.status == ReportStatus::kIncluded) ledger_.record(o.report_id, it->second);
        outstanding_.erase(it);
        if (waiting_ && waiting_->request_id == o.request_id) waiting_outcome_ = o.status;
    }
    // Rewards after outcomes: a report's first Reward event can arrive in the same block as its inclusion.
    for (const RewardEvent& r : in.rewards) {
        const std::optional<Task> task = ledger_.task_of(r.report_id);
        if (task && bandit_.observe_reward(*task, r.amount)) {
            ++out.rewards_applied;
        } else {
            ++out.rewards_unattributed;
        }
    }
}

void TaskFsm::scout(FsmOutput& out) {
    out.motion = walk(MotionMode::kRandomWalk);
    if (ticks_in_state_ < config_.scout_ticks) return;
    task_ = bandit_.choose(rng_);
    enter(task_ == Task::kLandmark ? FsmState::kLandmarkLocalization : FsmState::kFreeSpaceExploration);
}

bool TaskFsm::landmark_known(Point2 p, std::span<const Point2> consensus) const {
    const double c2 = config_.consensus_exclusion_radius_m * config_.consensus_exclusion_radius_m;
    for (const Point2& g : consensus) {
        if (distance_sq(p, g) <= c2) return true;
    }
    const double o2 = config_.own_report_exclusion_radius_m * config_.own_report_exclusion_radius_m;
    for (const OwnReport& r : own_landmark_reports_) {
        if (tick_ - r.tick <= config_.own_report_memory_ticks && distance_sq(p, r.position) <= o2) return true;
    }
    return false;
}

bool TaskFsm::far_from_landmarks(Point2 p, const FsmInput& in) const {
    const double c2 = config_.free_space_clearance_m * config_.free_space_clearance_m;
    for (const LandmarkView& l : in.landmarks) {
        if (distance_sq(p, l.position) < c2) return false;
    }
    for (const Point2& g : in.consensus) {
        if (distance_sq(p, g) < c2) return false;
    }
    for (const ProposalView& pr : in.proposals) {
        if (pr.landmark && distance_sq(p, pr.centre) < c2) return false;
    }
    return true;
}

std::optional<Point2> TaskFsm::clearance_goal(Point2 p, double yaw_rad, const FsmInput& in) const {
    // Every known landmark inside the clearance pushes away from itself, the closer the harder.
    const double clearance = config_.free_space_clearance_m;
    double px = 0.0, py = 0.0;
    auto push = [&](Point2 l) {
        const double dx = p.x_m - l.x_m, dy = p.y_m - l.y_m;
        const double d = std::hypot(dx, dy);
        if (!(d < clearance)) return;
        const double w = clearance - d;
        if (d > 1e-9) {
            px += w * dx / d;
            py += w * dy / d;
        } else {
            px += w * std::cos(yaw_rad);
            py += w * std::sin(yaw_rad);
        }
    };
    for (const LandmarkView& l : in.landmarks) push(l.position);
    for (const Point2& g : in.consensus) push(g);
    for (const ProposalView& pr : in.proposals) {
        if (pr.landmark) push(pr.centre);
    }
    const double base = (px == 0.0 && py == 0.0) ? yaw_rad : std::atan2(py, px);
    // The push direction first, then directions turned away from it by growing angles (alternating sides), so
    // a landmark near a wall is left along the wall rather than into it.
    const double reach = clearance + config_.free_space_escape_margin_m;
    constexpr int kTurns = 12;
    for (int i = 0; i <= kTurns; ++i) {
        const double turn = (i + 1) / 2 * (std::numbers::pi / 6.0) * (i % 2 == 0 ? 1.0 : -1.0);
        const double h = base + turn;
        const Point2 g{p.x_m + reach * std::cos(h), p.y_m + reach * std::sin(h)};
        if (!config_.arena.contains(g, config_.free_space_escape_wall_margin_m)) continue;
        if (far_from_landmarks(g, in)) return g;
    }
    return std::nullopt;
}

void TaskFsm::emit(Point2 position, Task chosen, Task observed, uint32_t attempt, FsmOutput& out) {
    ReportRequest r;
    r.request_id = next_request_id_++;
    r.x_um = to_um(position.x_m);
    r.y_um = to_um(position.y_m);
    r.chosen_task = chosen;
    // Paper V-B: the malicious robot misclassifies landmarks as free space and free space as landmarks.
    r.task = config_.misreport ? other(observed) : observed;
    r.attempt = attempt;
    if (outstanding_.size() >= kMaxOutstanding) outstanding_.erase(outstanding_.begin());
    outstanding_.emplace(r.request_id, chosen);
    waiting_ = r;
    waiting_outcome_.reset();
    out.report = r;
    ++reports_sent_;
}

void TaskFsm::localize(const FsmInput& in, FsmOutput& out) {
    if (ticks_in_state_ >= config_.task_timeout_ticks) {
        out.motion = walk(MotionMode::kRandomWalk);
        enter(FsmState::kScout);
        return;
    }
    const double o2 = config_.own_report_exclusion_radius_m * config_.own_report_exclusion_radius_m;
    std::erase_if(own_landmark_reports_, [&](const OwnReport& r) {
        if (tick_ - r.tick > config_.own_report_memory_ticks) return true;
        for (const Point2& g : in.consensus) {
            if (distance_sq(r.position, g) <= o2) return true;
        }
        return false;
    });
    const Point2 here = in.pose.position();

    // 1. A landmark the robot itself can see (or was driving to and still has in its map).
    const LandmarkView* target = nullptr;
    // Every proposal slot taken: a landmark away from the open proposals cannot be reported (it would open
    // another); verify the open ones instead.
    const bool slots_full = config_.max_open_proposals > 0 && in.proposals.size() >= config_.max_open_proposals;
    auto reportable = [&](const LandmarkView& l) {
        if (landmark_known(l.position, in.consensus)) return false;
        if (!slots_full) return true;
        const double j2 = config_.proposal_join_radius_m * config_.proposal_join_radius_m;
        return std::any_of(in.proposals.begin(), in.proposals.end(),
                           [&](const ProposalView& p) { return distance_sq(p.centre, l.position) <= j2; });
    };
    if (target_landmark_) {
        for (const LandmarkView& l : in.landmarks) {
            if (l.id == *target_landmark_ && reportable(l)) target = &l;
        }
    }
    if (target == nullptr) {
        double best = std::numeric_limits<double>::infinity();
        for (const LandmarkView& l : in.landmarks) {
            if (!l.visible || !reportable(l)) continue;
            const double d2 = distance_sq(here, l.position);
            if (d2 < best) {
                best = d2;
                target = &l;
            }
        }
    }
    if (target != nullptr) {
        target_landmark_ = target->id;
        target_proposal_.reset();
        const double d = distance(here, target->position);
        const double sigma = std::hypot(in.position_sigma_m, target->sigma_m);
        // Paper V-B: a rational robot gets inside the scrutable range, by its own estimate, before reporting.
        const bool inside = d + config_.report_confidence_sigmas * sigma <= config_.scrutable_range_m;
        if (target->visible && inside && target->observations >= config_.min_landmark_observations &&
            std::abs(target->position.x_m) < kMaxCoordinateM && std::abs(target->position.y_m) < kMaxCoordinateM) {
            own_landmark_reports_.push_back({target->position, tick_});
            emit(target->position, Task::kLandmark, Task::kLandmark, 0, out);
            out.reported_landmark = target->id;
            out.motion = walk(MotionMode::kRandomWalk);
            enter(FsmState::kReport);
            return;
        }
        out.motion = go_to(target->position);
        return;
    }
    target_landmark_.reset();

    // 2. An open landmark proposal not visited lately (paper V-A: "navigates to proposed landmarks").
    std::erase_if(visited_proposals_, [&](const auto& visit) {
        if (config_.proposal_revisit_ticks > 0 && tick_ - visit.second >= config_.proposal_revisit_ticks) return true;
        for (const ProposalView& p : in.proposals) {
            if (p.id == visit.first) return false;
        }
        return true;
    });
    const ProposalView* proposal = nullptr;
    auto eligible = [&](const ProposalView& p) {
        return p.landmark && !visited_proposals_.contains(p.id) && !landmark_known(p.centre, in.consensus);
    };
    if (target_proposal_) {
        for (const ProposalView& p : in.proposals) {
            if (p.id == *target_proposal_ && eligible(p)) proposal = &p;
        }
    }
    if (proposal == nullptr) {
        // Nearest first; with every slot taken, oldest first (lowest id), so that the swarm's votes gather on
        // one proposal until it settles and frees its slot instead of spreading over all of them.
        double best = std::numeric_limits<double>::infinity();
        for (const ProposalView& p : in.proposals) {
            if (!eligible(p)) continue;
            const double d2 = slots_full ? static_cast<double>(p.id) : distance_sq(here, p.centre);
            if (d2 < best || (d2 == best && proposal != nullptr && p.id < proposal->id)) {
                best = d2;
                proposal = &p;
            }
        }
    }
    if (proposal != nullptr) {
        if (distance(here, proposal->centre) <= config_.proposal_arrival_radius_m) {
            // Arrived and saw nothing to localize: the proposal is not ours to confirm.
            visited_proposals_[proposal->id] = tick_;
            target_proposal_.reset();
            const Point2 centre = proposal->centre;
            const double v2 = config_.proposal_vote_radius_m * config_.proposal_vote_radius_m;
            const bool landmark_near = std::any_of(in.landmarks.begin(), in.landmarks.end(), [&](const LandmarkView& l) {
                return distance_sq(l.position, centre) <= v2;
            });
            if (config_.vote_on_proposals && !landmark_near && std::abs(centre.x_m) < kMaxCoordinateM &&
                std::abs(centre.y_m) < kMaxCoordinateM) {
                // No landmark here: vote the proposal down with a free-space report at its centre.
                emit(centre, Task::kLandmark, Task::kFreeSpace, 0, out);
                out.motion = walk(MotionMode::kRandomWalk);
                enter(FsmState::kReport);
                return;
            }
            out.motion = walk(MotionMode::kGrfAscent);
            return;
        }
        target_proposal_ = proposal->id;
        out.motion = go_to(proposal->centre);
        return;
    }
    target_proposal_.reset();

    // 3. Search for new landmarks where the navigation GRF is most uncertain.
    out.motion = walk(MotionMode::kGrfAscent);
}

void TaskFsm::explore(const FsmInput& in, FsmOutput& out) {
    if (ticks_in_state_ >= config_.task_timeout_ticks) {
        out.motion = walk(MotionMode::kRandomWalk);
        enter(FsmState::kScout);
        return;
    }
    out.motion = walk(MotionMode::kGrfAscent);
    const Point2 here = in.pose.position();
    if (!far_from_landmarks(here, in)) {
        // Paper V-A: free-space reports are made far from known landmarks, so leave their neighbourhood.
        if (const std::optional<Point2> g = clearance_goal(here, in.pose.yaw_rad, in)) out.motion = go_to(*g);
        return;
    }
    if (ticks_in_state_ < config_.free_space_walk_ticks) return;
    if (!(std::abs(here.x_m) < kMaxCoordinateM) || !(std::abs(here.y_m) < kMaxCoordinateM)) return;
    emit(here, Task::kFreeSpace, Task::kFreeSpace, 0, out);
    out.motion = walk(MotionMode::kRandomWalk);
    enter(FsmState::kReport);
}

void TaskFsm::report(FsmOutput& out) {
    out.motion = walk(MotionMode::kRandomWalk);
    if (!waiting_) {
        enter(FsmState::kScout);
        return;
    }
    std::optional<ReportStatus> outcome = waiting_outcome_;
    if (!outcome && config_.report_timeout_ticks > 0 && ticks_in_state_ >= config_.report_timeout_ticks) {
        // No answer in time: act as if dropped. The request stays outstanding, so a late inclusion is still
        // attributed to its task.
        outcome = ReportStatus::kDropped;
    }
    if (!outcome) return;
    waiting_outcome_.reset();
    if (*outcome == ReportStatus::kIncluded) {
        waiting_.reset();
        enter(FsmState::kScout);
        return;
    }
    if (waiting_->attempt < config_.max_resubmits) {
        // Resubmit the same observation as a new request; Report's timer restarts.
        const ReportRequest previous = *waiting_;
        ReportRequest r = previous;
        r.request_id = next_request_id_++;
        r.attempt = previous.attempt + 1;
        if (outstanding_.size() >= kMaxOutstanding) outstanding_.erase(outstanding_.begin());
        outstanding_.emplace(r.request_id, r.chosen_task);
        waiting_ = r;
        out.report = r;
        ++reports_sent_;
        enter(FsmState::kReport);
        return;
    }
    waiting_.reset();
    enter(FsmState::kScout);
}

}  // namespace swarm::robots
