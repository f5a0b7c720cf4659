# Multi-process tests of swarm-node on loopback (ephemeral ports, sub-second blocks, every process stopped):
# agreement of 5 nodes on 200 transactions, faults (SIGKILL, late join, signer quorum, partition), misbehaving
# peers speaking the raw frame format, and the external (lockstep) clock driven by a real swarm-sim.
set(_swarm_node_it_deps swarm::chain::types swarm::vm::crypto nlohmann_json::nlohmann_json PkgConfig::SWARM_HTTPLIB
    Threads::Threads)
foreach(_t agreement faults)
    swarm_test(NAME integration_node_${_t}_test
        SOURCES ${_t}_test.cpp
        DEPS ${_swarm_node_it_deps}
        LABELS integration
        TIMEOUT 120)
endforeach()
swarm_test(NAME integration_node_bad_peer_test
    SOURCES bad_peer_test.cpp
    DEPS ${_swarm_node_it_deps} swarm::chain::blockchain swarm::chain::p2p
    LABELS integration
    TIMEOUT 90)
swarm_test(NAME integration_node_lockstep_test
    SOURCES lockstep_test.cpp
    DEPS ${_swarm_node_it_deps} swarm::simulator::protocol
    LABELS integration
    TIMEOUT 90)
foreach(_t agreement faults bad_peer lockstep)
    if(TARGET integration_node_${_t}_test)
        add_dependencies(integration_node_${_t}_test swarm-node swarm-sim)
        target_compile_definitions(integration_node_${_t}_test PRIVATE
            SWARM_NODE_BINARY="$<TARGET_FILE:swarm-node>" SWARM_SIM_BINARY="$<TARGET_FILE:swarm-sim>")
    endif()
endforeach()
