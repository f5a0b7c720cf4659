# contracts/task_tree: the task-tree contract of the paper (issue 4). First the deterministic maths core:
# the local GRF (eqs. 7-8), clustering by descent on its variance field and cluster centres (eq. 5).
swarm_library(NAME contracts_task_tree_math
    SOURCES grf.cpp clustering.cpp
    DEPS swarm::vm::fixed swarm::vm::base)
