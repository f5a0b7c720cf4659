#include "robots/runtime/reward_model.hpp"

#include <map>

namespace swarm::robots {

void rebuild_bandit(TaskBandit& bandit, const std::vector<CanonicalReward>& rewards) {
    struct Net {
        Task task = Task::kLandmark;
        double amount = 0.0;
        bool settled = false;
    };
    std::map<uint64_t, Net> reports;
    for (const CanonicalReward& r : rewards) {
        if (!r.chosen_task) continue;
        Net& n = reports[r.report_id];
        n.task = *r.chosen_task;
        n.amount += r.amount;
        n.settled = n.settled || r.report_status >= 2;
    }
    double sum[2] = {0.0, 0.0};
    uint64_t count[2] = {0, 0};
    for (const auto& [id, n] : reports) {
        if (!n.settled) continue;
        const int i = n.task == Task::kLandmark ? 0 : 1;
        sum[i] += n.amount;
        ++count[i];
    }
    const double q0 = bandit.config().initial_q;
    bandit.set_state(Task::kLandmark, count[0] ? sum[0] / static_cast<double>(count[0]) : q0, count[0]);
    bandit.set_state(Task::kFreeSpace, count[1] ? sum[1] / static_cast<double>(count[1]) : q0, count[1]);
}

}  // namespace swarm::robots
