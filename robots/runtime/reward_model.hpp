#pragma once
/// How the robot's Reward events become the bandit's Q-values (paper eq. (10)).
///
/// The task tree pays through Reward(reportId, robot, amount) events that each change the robot's wallet: a
/// negative one for the deposit at submission, then refunds, rewards and penalties when the report's cluster
/// settles (contracts/task_tree). m(r_a) of eq. (10) is a report's net wallet change (the sum of its Reward
/// amounts), and a report enters its arm once it is settled (status refunded, won or lost, or at least read as
/// such), so num_t(a) counts the settled reports of arm a and Q(a) is the mean of their net rewards: eq. (10)
/// applied once per settled report. Rebuilding from the canonical rewards after every change is also what a
/// reorganisation needs (rewards recomputed from the canonical chain).

#include <vector>

#include "robots/behaviour/bandit.hpp"
#include "robots/client/chain_client.hpp"

namespace swarm::robots {

/// Sets both arms of `bandit` from `rewards` (canonical order) as described above. Rewards without a known arm
/// are ignored; an arm without settled reports gets the bandit's initial Q and count 0.
void rebuild_bandit(TaskBandit& bandit, const std::vector<CanonicalReward>& rewards);

}  // namespace swarm::robots
