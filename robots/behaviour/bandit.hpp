#pragma once
/// The robot's two-arm bandit (paper V-A): one arm per task, Q-values learned from the rewards of its own
/// reports by eq. (10), tasks chosen epsilon-greedily (epsilon = 0.3 in the paper).

#include <array>
#include <cstdint>
#include <map>
#include <optional>

#include "robots/common/geometry.hpp"
#include "robots/common/rng.hpp"

namespace swarm::robots {

/// How a robot picks its next task.
enum class TaskPolicy : uint8_t {
    kEpsilonGreedy,     ///< the paper's bandit
    kEqualProbability,  ///< the W-MSR baseline (paper V-C): both tasks with probability 1/2
};

/// Bandit parameters.
struct BanditConfig {
    TaskPolicy policy = TaskPolicy::kEpsilonGreedy;
    double epsilon = 0.3;    ///< probability of exploring (paper V-A)
    double initial_q = 0.0;  ///< Q(a) before any reward
};

/// Q-learning for a two-arm bandit [Duff 1995], eq. (10):
///   Q(a) <- Q(a) + (m(r_a) - Q(a)) / num_t(a),
/// where num_t(a) counts the rewards received so far for task a (this one included), so Q(a) is the running
/// mean of the rewards of task a. A value type; not thread-safe.
class TaskBandit {
  public:
    explicit TaskBandit(const BanditConfig& config = {}) noexcept;

    /// Applies eq. (10) for one reward `amount` (tokens, may be negative) received for a report of `task`.
    /// Non-finite amounts are ignored and return false; otherwise returns true.
    bool observe_reward(Task task, double amount) noexcept;

    /// The next task. kEpsilonGreedy: one draw u; if u < epsilon, explore (each arm with probability 1/2, a
    /// second draw), else the arm with the larger Q (a second draw breaks an exact tie). kEqualProbability:
    /// one draw, each arm with probability 1/2.
    Task choose(Rng& rng) noexcept;

    /// Q(task).
    [[nodiscard]] double q(Task task) const noexcept { return q_[task_index(task)]; }

    /// num_t(task): rewards received for the task so far.
    [[nodiscard]] uint64_t reward_count(Task task) const noexcept { return count_[task_index(task)]; }

    /// Overrides the Q-values and counts (paper V-C: robots in the large arena inherit Q-values from the
    /// small-arena runs).
    void set_state(Task task, double q, uint64_t count) noexcept;

    [[nodiscard]] const BanditConfig& config() const noexcept { return config_; }

  private:
    BanditConfig config_;
    std::array<double, 2> q_;
    std::array<uint64_t, 2> count_{0, 0};
};

/// Which task each of the robot's own reports was for, so a Reward(reportId, robot, amount) event can be
/// attributed to an arm (DESIGN.md: "a robot can attribute every change of its balance to a report").
/// Deterministic (ordered map). Not thread-safe.
class ReportLedger {
  public:
    /// Records that report `report_id` was submitted for `task` (the arm the robot chose). Returns false and
    /// keeps the first entry if the id is already recorded.
    bool record(uint64_t report_id, Task task);

    /// The task of `report_id`, or nullopt if it is not one of ours.
    [[nodiscard]] std::optional<Task> task_of(uint64_t report_id) const;

    /// Number of recorded reports.
    [[nodiscard]] size_t size() const noexcept { return tasks_.size(); }

  private:
    std::map<uint64_t, Task> tasks_;
};

}  // namespace swarm::robots
