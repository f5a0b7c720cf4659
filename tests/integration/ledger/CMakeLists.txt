# Three real swarm-node processes (1 s period) on loopback with transactions sent over JSON-RPC; `ledger` reads
# them live (datadir read-only and --rpc), then, after they stop, verify and replay pass on every datadir and
# diff finds the chains the same. Bounded in time; every process is stopped on every path.
swarm_test(NAME ledger_integration_test
    SOURCES ledger_integration_test.cpp
    DEPS swarm::chain::types swarm::chain::execution swarm::vm::crypto nlohmann_json::nlohmann_json PkgConfig::SWARM_HTTPLIB leveldb::leveldb
         Threads::Threads
    LABELS integration
    TIMEOUT 180)
if(TARGET ledger_integration_test)
    add_dependencies(ledger_integration_test swarm-node ledger)
    target_compile_definitions(ledger_integration_test PRIVATE SWARM_NODE_BINARY="$<TARGET_FILE:swarm-node>"
                                                               SWARM_LEDGER_BINARY="$<TARGET_FILE:ledger>")
endif()
