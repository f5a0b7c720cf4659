# `swarm run` with the real swarm-sim, swarm-node and swarm-robot: lockstep reproducibility, a realtime run, errors.
if(NOT SWARM_TESTS OR NOT TARGET swarm OR NOT TARGET swarm-sim OR NOT TARGET swarm-node OR NOT TARGET swarm-robot)
    return()
endif()
swarm_test(NAME integration_run_test
    SOURCES run_test.cpp
    DEPS swarm::chain::launcher nlohmann_json::nlohmann_json
    LABELS integration
    TIMEOUT 300)
target_compile_definitions(integration_run_test PRIVATE
    SWARM_BIN="$<TARGET_FILE:swarm>"
    SWARM_SIM_BIN="$<TARGET_FILE:swarm-sim>"
    SWARM_NODE_BIN="$<TARGET_FILE:swarm-node>"
    SWARM_ROBOT_BIN="$<TARGET_FILE:swarm-robot>"
    SWARM_RUN_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/runs")
add_dependencies(integration_run_test swarm swarm-sim swarm-node swarm-robot)
