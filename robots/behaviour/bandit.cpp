#include "robots/behaviour/bandit.hpp"

#include <cmath>

namespace swarm::robots {

TaskBandit::TaskBandit(const BanditConfig& config) noexcept : config_(config), q_{config.initial_q, config.initial_q} {}

bool TaskBandit::observe_reward(Task task, double amount) noexcept {
    if (!std::isfinite(amount)) return false;
    const int a = task_index(task);
    ++count_[a];
    // Paper eq. (10).
    q_[a] += (amount - q_[a]) / static_cast<double>(count_[a]);
    return true;
}

Task TaskBandit::choose(Rng& rng) noexcept {
    auto coin = [&rng] { return rng.below(2) == 0 ? Task::kLandmark : Task::kFreeSpace; };
    if (config_.policy == TaskPolicy::kEqualProbability) return coin();
    if (rng.uniform01() < config_.epsilon) return coin();
    if (q_[0] > q_[1]) return Task::kLandmark;
    if (q_[1] > q_[0]) return Task::kFreeSpace;
    return coin();
}

void TaskBandit::set_state(Task task, double q, uint64_t count) noexcept {
    q_[task_index(task)] = q;
    count_[task_index(task)] = count;
}

bool ReportLedger::record(uint64_t report_id, Task task) {
    return tasks_.emplace(report_id, task).second;
}

std::optional<Task> ReportLedger::task_of(uint64_t report_id) const {
    const auto it = tasks_.find(report_id);
    if (it == tasks_.end()) return std::nullopt;
    return it->second;
}

}  // namespace swarm::robots
