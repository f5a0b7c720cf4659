# 3-robot runs against real processes: swarm-sim, 3 swarm-node sealers (genesis from `swarm genesis`, with the native
# task tree; realtime and lockstep clocks) and 3 swarm-robot controllers, plus the chain-free W-MSR baseline. Bounded
# in time (about 3 minutes in all, little CPU); every process stopped.
if(TARGET swarm AND TARGET swarm-node AND TARGET swarm-sim AND TARGET swarm-robot)
    swarm_test(NAME robot_integration_test
        SOURCES robot_integration_test.cpp
        DEPS swarm::robots::client nlohmann_json::nlohmann_json PkgConfig::SWARM_HTTPLIB Threads::Threads
        LABELS integration
        TIMEOUT 300)
    if(TARGET robot_integration_test)
        add_dependencies(robot_integration_test swarm swarm-node swarm-sim swarm-robot)
        target_compile_definitions(robot_integration_test PRIVATE
            SWARM_BIN_SWARM="$<TARGET_FILE:swarm>"
            SWARM_BIN_NODE="$<TARGET_FILE:swarm-node>"
            SWARM_BIN_SIM="$<TARGET_FILE:swarm-sim>"
            SWARM_BIN_ROBOT="$<TARGET_FILE:swarm-robot>")
    endif()
endif()
