# contracts/task_tree: the task-tree contract of the paper (issue 4). First the deterministic maths core:
# the local GRF (eqs. 7-8), clustering by descent on its variance field and cluster centres (eq. 5).
swarm_library(NAME contracts_task_tree_math
    SOURCES grf.cpp clustering.cpp
    DEPS swarm::vm::fixed swarm::vm::base)
# The contract: reports, the task tree N0/N1/N2, verification, the voting game and rewards (eqs. 2-6).
swarm_library(NAME contracts_task_tree
    SOURCES task_tree.cpp
    DEPS swarm::contracts::task_tree_math swarm::contracts::token swarm::vm::native swarm::vm::crypto)
# The ABI JSON (solc's shape) for other binaries: <build>/contracts/task_tree/TaskTree.abi.json. The committed
# copy beside this file is checked against it by tests/contracts/task_tree.
swarm_executable(NAME task_tree_abi
    SOURCES abi_main.cpp
    DEPS swarm::contracts::task_tree swarm::vm::abi_json)
add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/TaskTree.abi.json
    COMMAND task_tree_abi > ${CMAKE_CURRENT_BINARY_DIR}/TaskTree.abi.json
    DEPENDS task_tree_abi
    COMMENT "Writing the task tree's ABI JSON")
add_custom_target(task_tree_abi_json ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/TaskTree.abi.json)
