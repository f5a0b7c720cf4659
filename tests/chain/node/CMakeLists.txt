# Three real swarm-node processes on loopback: sealing, gossip, a transaction over JSON-RPC, clean shutdown.
swarm_test(NAME chain_node_integration_test
    SOURCES node_integration_test.cpp
    DEPS swarm::chain::types swarm::vm::crypto nlohmann_json::nlohmann_json PkgConfig::SWARM_HTTPLIB
         Threads::Threads
    LABELS integration
    TIMEOUT 120)
if(TARGET chain_node_integration_test)
    add_dependencies(chain_node_integration_test swarm-node)
    target_compile_definitions(chain_node_integration_test PRIVATE SWARM_NODE_BINARY="$<TARGET_FILE:swarm-node>")
endif()
# The node's parsing helpers (peer lists, key files, log levels).
swarm_test(NAME chain_node_test
    SOURCES node_test.cpp
    DEPS swarm::chain::node
    TIMEOUT 30)
