// A double-precision model of the task tree's rules (test code only) against the contract, over randomized
// multi-robot sequences of at least 2,000 accepted reports: every Reward amount, every robot balance and
// the supply after every transaction, and every report's deposit and status at the end, agree within 1e-9
// relative.
//
// The model re-implements in floating point everything the contract computes: deposits, the supermajority,
// the voting game, eqs. (2)-(6), eq. (5) centres, the distance of eq. (4), penalties on AllAssets, the
// open-proposal cap and eq. (6)'s variance reduction (eq. 7 through a double Cholesky factor of the same
// local-GP neighbour set). Cluster membership is the one definition both share: the model runs its own
// GrfClustering instances (the clustering library is tested against its double model in clustering_test).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "contracts/task_tree/clustering.hpp"
#include "tests/contracts/task_tree/harness.hpp"
#include "tests/contracts/task_tree/reference.hpp"

namespace swarm::contracts::task_tree {
namespace {

using testing::Harness;
using testing::Submission;
using testing::to_ld;

GrfParams grf(int64_t sigma, const TaskTreeParams& p) {
    GrfParams g = *make_grf_params(sigma * sigma, Fixed48::from_raw(Fixed48::kOneRaw >> p.grf_noise_shift));
    g.neighbour_cap = p.neighbour_cap;
    return g;
}

class Model {
  public:
    struct Rep {
        size_t robot;
        Point p;
        uint8_t task;
        uint8_t status;
        double deposit;
        double varred = 0;
        uint32_t local = 0;
    };

    Model(const TaskTreeParams& p, const std::vector<double>& balances)
        : p_(p),
          wallets_(balances),
          root_(grf(p.root_length_scale_um, p), p.max_descent_steps, p.root_tolerance_um, kRedescentCap),
          n1_(grf(p.landmark_length_scale_um, p), p.max_descent_steps, p.landmark_tolerance_um, kRedescentCap),
          n2_(grf(p.free_length_scale_um, p), p.max_descent_steps, 0, kRedescentCap) {
        for (double b : balances) supply_ += b;
        il_ = to_ld(landmark_inflation(p));
        ie_ = p.mode == Mode::h
                  ? il_ * static_cast<double>(p.exploration_factor_num) /
                        (static_cast<double>(p.exploration_factor_den) * static_cast<double>(p.swarm_size))
                  : 0.0;
        if (p.mode == Mode::m) il_ = 0;
    }

    /// Applies a submission; returns false (state unchanged) when the contract must refuse it. `rewards`
    /// receives the net wallet change per report.
    bool submit(size_t robot, Point at, uint8_t task, std::map<uint64_t, double>& rewards, std::string& reason) {
        const double q = static_cast<double>(p_.q_r_num) / static_cast<double>(p_.q_r_den);
        const double deposit = std::floor(wallets_[robot] * q);
        if (deposit < 1) {
            reason = "TaskTree: nothing to deposit (zero token balance)";
            return false;
        }
        // Snapshot for a refusal.
        const auto saved_wallets = wallets_;
        const double saved_supply = supply_;
        const auto saved_reps = reps_;
        const size_t saved_n1 = n1_ids_.size(), saved_n2 = n2_ids_.size();
        GrfClustering::Undo ur, ul;
        std::vector<GrfClustering::Undo> n2_landmarks;
        retired_.clear();

        const double supply = supply_;
        wallets_[robot] -= deposit;
        const uint32_t id = static_cast<uint32_t>(reps_.size());
        Rep r{robot, at, task, kStatusPending, deposit};
        if (task == kTaskFreeSpace && p_.mode == Mode::h) r.varred = reduction(at);
        EXPECT_TRUE(root_.insert(at, &ur));
        if (task == kTaskLandmark) {
            r.local = static_cast<uint32_t>(n1_ids_.size());
            EXPECT_TRUE(n1_.insert(at, &ul));
            n1_ids_.push_back(id);
        } else {
            r.local = static_cast<uint32_t>(n2_ids_.size());
            EXPECT_TRUE(n2_.insert(at, &ul));
            n2_ids_.push_back(id);
        }
        reps_.push_back(r);
        rewards[id] -= deposit;

        std::set<uint32_t> done;
        for (uint32_t t : root_.last_touched()) {
            if (done.contains(t)) continue;
            const auto members = *root_.cluster_of(t);
            done.insert(members.begin(), members.end());
            evaluate(members, supply, rewards, n2_landmarks);
        }
        // The cap on open proposals.
        std::set<uint32_t> seen;
        uint64_t open = 0;
        for (uint32_t i = 0; i < reps_.size(); ++i) {
            if (reps_[i].status != kStatusPending || reps_[i].deposit <= 0 || seen.contains(i)) continue;
            const auto members = *root_.cluster_of(i);
            seen.insert(members.begin(), members.end());
            ++open;
        }
        if (open > p_.q_r_den / p_.q_r_num) {
            for (auto it = n2_landmarks.rbegin(); it != n2_landmarks.rend(); ++it) n2_.pop_back(*it);
            for (auto it = retired_.rbegin(); it != retired_.rend(); ++it) {
                root_.unretire(*it);
                if (reps_[*it].task == kTaskLandmark) n1_.unretire(reps_[*it].local);
            }
            if (task == kTaskLandmark)
                n1_.pop_back(ul);
            else
                n2_.pop_back(ul);
            root_.pop_back(ur);
            n1_ids_.resize(saved_n1);
            n2_ids_.resize(saved_n2);
            wallets_ = saved_wallets;
            supply_ = saved_supply;
            reps_ = saved_reps;
            rewards.clear();
            reason = "TaskTree: too many open proposals";
            return false;
        }
        return true;
    }

    double wallet(size_t robot) const { return wallets_[robot]; }
    double supply() const { return supply_; }
    const std::vector<Rep>& reps() const { return reps_; }

  private:
    /// eq. 6-7: sigma^2(o | O_F) - sigma^2(o | O_F + o) over the local-GP neighbour set, in doubles.
    double reduction(Point at) const {
        const GrfParams& g = n2_.grf().params();
        std::vector<uint32_t> ids = n2_.grf().neighbours(at);
        if (g.neighbour_cap != 0 && ids.size() > g.neighbour_cap) ids.erase(ids.begin(), ids.end() - g.neighbour_cap);
        reference::Chol c;
        for (uint32_t i : ids) c.append(g, n2_.grf().point(i));
        return c.reduction(g, at, at);
    }

    double deposits_of(size_t robot) const {
        double s = 0;
        for (const Rep& r : reps_)
            if (r.robot == robot && r.status == kStatusPending) s += r.deposit;
        return s;
    }

    void evaluate(const std::vector<uint32_t>& members, double supply, std::map<uint64_t, double>& rewards,
                  std::vector<GrfClustering::Undo>& n2_landmarks) {
        bool all_free = true;
        double w = 0;
        std::vector<uint32_t> live;
        for (uint32_t id : members) {
            const Rep& r = reps_[id];
            if (r.task != kTaskFreeSpace) all_free = false;
            if (r.status == kStatusPending || r.status == kStatusRefunded) live.push_back(id);
            if (r.status == kStatusPending) w += r.deposit;
        }
        if (all_free) {
            for (uint32_t id : live) {
                Rep& r = reps_[id];
                if (r.status != kStatusPending || r.deposit <= 0) continue;
                const double task = ie_ * r.varred;
                wallets_[r.robot] += r.deposit + task;
                supply_ += task;
                rewards[id] += r.deposit + task;
                r.deposit = 0;
                r.status = kStatusRefunded;
            }
            return;
        }
        const double q = static_cast<double>(p_.q_r_num) / static_cast<double>(p_.q_r_den);
        if (w > 0 && w >= 2.0 / 3.0 * q * supply) settle(live, rewards, n2_landmarks);
    }

    void settle(const std::vector<uint32_t>& live, std::map<uint64_t, double>& rewards,
                std::vector<GrfClustering::Undo>& n2_landmarks) {
        double wl = 0, we = 0;
        std::vector<uint32_t> cl, ce;
        for (uint32_t id : live) {
            (reps_[id].task == kTaskLandmark ? cl : ce).push_back(id);
            (reps_[id].task == kTaskLandmark ? wl : we) += reps_[id].deposit;
        }
        const bool lw = 2 * wl >= wl + we;
        std::vector<uint32_t> winners;
        for (uint32_t id : lw ? cl : ce)
            if (reps_[id].status == kStatusPending) winners.push_back(id);
        const std::vector<uint32_t>& losers = lw ? ce : cl;
        const double share = (lw ? we : wl) / static_cast<double>(winners.size());
        const double q = static_cast<double>(p_.q_r_num) / static_cast<double>(p_.q_r_den);
        std::map<uint32_t, double> burns;
        std::map<size_t, double> left;
        for (uint32_t id : losers) {
            const Rep& r = reps_[id];
            if (r.task != kTaskFreeSpace || r.status != kStatusRefunded) continue;
            if (!left.contains(r.robot)) left[r.robot] = wallets_[r.robot];
            const double wal = left[r.robot];
            burns[id] = std::min(std::floor((wal + deposits_of(r.robot)) * q), wal);
            left[r.robot] -= burns[id];
        }
        std::vector<double> task(winners.size(), 0.0);
        std::vector<double> penalty(winners.size(), 0.0);
        if (lw && il_ > 0) {
            for (size_t i = 0; i < winners.size(); ++i) {
                const auto members = *n1_.cluster_of(reps_[winners[i]].local);
                std::vector<uint32_t> ids;
                for (uint32_t local : members)
                    if (reps_[n1_ids_[local]].status == kStatusPending) ids.push_back(n1_ids_[local]);
                const Point c = centre(ids);
                double sum = 0, own = 0;
                for (uint32_t id : ids) {
                    const double dx = static_cast<double>(reps_[id].p.x_um - c.x_um);
                    const double dy = static_cast<double>(reps_[id].p.y_um - c.y_um);
                    const double d = std::sqrt(dx * dx + dy * dy) / static_cast<double>(p_.distance_scale_um);
                    const double v = 1.0 - std::min(d, p_.distance_penalty ? 64.0 : 1.0);
                    if (v > 0) sum += v;
                    if (id == winners[i]) own = v;
                }
                if (sum > 0 && own > 0) task[i] = il_ * own / sum;
                if (sum > 0 && own < 0) penalty[i] = il_ * -own / sum;
            }
        } else if (!lw) {
            for (size_t i = 0; i < winners.size(); ++i) task[i] = ie_ * reps_[winners[i]].varred;
        }
        Point lm{};
        if (lw) lm = centre(cl);
        for (size_t i = 0; i < winners.size(); ++i) {
            Rep& r = reps_[winners[i]];
            const double m0 = r.deposit + share;
            const double t = m0 > 0 ? task[i] : 0.0;
            const double pen = std::min(penalty[i], m0);
            wallets_[r.robot] += m0 - pen + t;
            supply_ += t - pen;
            rewards[winners[i]] += m0 - pen + t;
            r.deposit = 0;
            r.status = kStatusWon;
            retire(winners[i]);
        }
        for (uint32_t id : losers) {
            Rep& r = reps_[id];
            const double b = burns.contains(id) ? burns[id] : 0.0;
            wallets_[r.robot] -= b;
            supply_ -= b;
            rewards[id] += -b;
            r.deposit = 0;
            r.status = kStatusLost;
            retire(id);
        }
        if (lw) {
            GrfClustering::Undo u;
            EXPECT_TRUE(n2_.insert(lm, &u));
            n2_landmarks.push_back(std::move(u));
        }
    }

    /// Settled reports leave the N0 and N1 linkage.
    void retire(uint32_t id) {
        root_.retire(id);
        if (reps_[id].task == kTaskLandmark) n1_.retire(reps_[id].local);
        retired_.push_back(id);
    }

    /// eq. 5 over the pending deposits, rounded to the nearest micrometre.
    Point centre(const std::vector<uint32_t>& ids) const {
        double sx = 0, sy = 0, sw = 0;
        for (uint32_t id : ids) {
            sx += static_cast<double>(reps_[id].p.x_um) * reps_[id].deposit;
            sy += static_cast<double>(reps_[id].p.y_um) * reps_[id].deposit;
            sw += reps_[id].deposit;
        }
        return {std::llround(sx / sw), std::llround(sy / sw)};
    }

    TaskTreeParams p_;
    std::vector<double> wallets_;
    double supply_ = 0;
    double il_ = 0, ie_ = 0;
    GrfClustering root_, n1_, n2_;
    std::vector<uint32_t> n1_ids_, n2_ids_;
    std::vector<Rep> reps_;
    std::vector<uint32_t> retired_;
};

bool close(long double got, long double want) {
    return std::fabs(got - want) <= 1e-9L * std::fabs(want) + 1e4L;  // 1e4 base units: integer floors
}

void run(Mode mode, uint64_t seed, size_t target, int64_t penalty_scale_um = 0) {
    TaskTreeParams p;
    p.mode = mode;
    p.swarm_size = 10;
    if (penalty_scale_um > 0) {
        p.distance_penalty = true;
        p.distance_scale_um = penalty_scale_um;
    }
    std::mt19937_64 rng(seed);
    std::vector<uint256> balances;
    std::vector<double> dbl;
    for (size_t i = 0; i < p.swarm_size; ++i) {
        balances.push_back(uint256{50 + rng() % 100} * uint256{1'000'000'000'000'000'000u});
        dbl.push_back(static_cast<double>(to_ld(balances.back())));
    }
    Harness h(p, balances);
    Model m(p, dbl);
    const std::vector<Point> landmarks{{400'000, 400'000}, {1'600'000, 500'000}, {1'000'000, 1'600'000}};
    std::uniform_int_distribution<int64_t> u(0, 2'000'000);
    std::normal_distribution<double> noise(0.0, 8'000.0);
    size_t accepted = 0, refused = 0, confirmations = 0;
    for (int k = 0; accepted < target && k < 4 * static_cast<int>(target); ++k) {
        const size_t robot = rng() % p.swarm_size;
        Point at;
        uint8_t task;
        const uint64_t kind = rng() % 10;
        if (kind < 5) {
            const Point c = landmarks[rng() % 3];
            at = {c.x_um + static_cast<int64_t>(noise(rng)), c.y_um + static_cast<int64_t>(noise(rng))};
            task = kind == 0 ? kTaskFreeSpace : kTaskLandmark;  // a fifth misreported
        } else if (kind < 9) {
            at = {u(rng), u(rng)};
            task = kTaskFreeSpace;
        } else if (rng() % 3 == 0) {
            at = {u(rng), u(rng)};
            task = kTaskLandmark;  // a false landmark
        } else {
            // Free space at an open proposal: refutes false landmarks, and is penalised at real ones.
            const auto ps = h.proposals();
            at = ps.empty() ? Point{u(rng), u(rng)} : ps[rng() % ps.size()].centre;
            task = kTaskFreeSpace;
        }
        std::map<uint64_t, double> want;
        std::string reason;
        const bool ok = m.submit(robot, at, task, want, reason);
        const Submission s = h.submit(h.robots()[robot], at.x_um, at.y_um, task);
        ASSERT_EQ(s.ok, ok) << "report " << k << ": contract " << s.reason << " / model " << reason;
        if (!ok) {
            EXPECT_EQ(s.reason, reason);
            ++refused;
            continue;
        }
        ++accepted;
        confirmations += s.confirmed.size();
        std::map<uint64_t, long double> got;
        for (const auto& e : s.rewards) got[e.report] += to_ld(e.amount);
        ASSERT_EQ(got.size(), want.size()) << "report " << k << ": reports with a Reward event";
        for (const auto& [id, amount] : want)
            ASSERT_TRUE(close(got[id], amount)) << "report " << k << " reward of " << id << ": contract "
                                                << static_cast<double>(got[id]) << " model " << amount;
        for (size_t i = 0; i < p.swarm_size; ++i)
            ASSERT_TRUE(close(to_ld(h.token_balance(h.robots()[i])), m.wallet(i)))
                << "report " << k << " balance of robot " << i;
        ASSERT_TRUE(close(to_ld(h.supply()), m.supply())) << "report " << k << " supply";
        if (k % 5 == 4) h.next_block();
    }
    EXPECT_GE(accepted, target);
    EXPECT_GT(confirmations, 10u);
    EXPECT_GT(refused, 0u) << "the sequence should exercise the open-proposal cap";
    for (uint32_t id = 0; id < m.reps().size(); ++id) {
        const auto v = h.report(id);
        ASSERT_EQ(v.status, m.reps()[id].status) << id;
        ASSERT_TRUE(close(to_ld(v.deposit), m.reps()[id].deposit)) << id;
    }
    std::cout << "[ model    ] mode " << (mode == Mode::h ? "H" : "M") << ": " << accepted << " reports, " << refused
              << " refused, " << confirmations << " landmarks confirmed\n";
}

TEST(TaskTreeReferenceModelTest, ModeHAgreesOnEveryRewardAndBalance) {
    run(Mode::h, 42, 2000);
}
// Eq. 4 with d uncapped at a scale below the reports' 8 mm noise: most clusters hold penalized reports.
TEST(TaskTreeReferenceModelTest, ModeHWithDistancePenaltyAgreesOnEveryRewardAndBalance) {
    run(Mode::h, 44, 1500, 8'000);
}
TEST(TaskTreeReferenceModelTest, ModeMAgreesOnEveryRewardAndBalance) {
    run(Mode::m, 43, 600);
}

}  // namespace
}  // namespace swarm::contracts::task_tree
