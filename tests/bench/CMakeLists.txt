# Whole-node benchmarks: real swarm-node processes on loopback. They print figures (README); only the short
# --smoke run is a CTest test.
swarm_benchmark(NAME node_throughput_bench PLAIN
    SOURCES node_throughput_bench.cpp
    DEPS swarm::chain::types swarm::vm::crypto nlohmann_json::nlohmann_json PkgConfig::SWARM_HTTPLIB CLI11::CLI11
         Threads::Threads)
if(TARGET node_throughput_bench)
    add_dependencies(node_throughput_bench swarm-node)
    target_compile_definitions(node_throughput_bench PRIVATE SWARM_NODE_BINARY="$<TARGET_FILE:swarm-node>")
    if(SWARM_TESTS)
        add_test(NAME node_throughput_smoke COMMAND node_throughput_bench --smoke)
        set_tests_properties(node_throughput_smoke PROPERTIES TIMEOUT 120 LABELS integration)
    endif()
endif()
# The chain core in one process (mempool, build, import with LevelDB): microseconds per transaction.
swarm_benchmark(NAME chain_core_bench PLAIN
    SOURCES chain_core_bench.cpp
    DEPS swarm::chain::blockchain swarm::chain::mempool)
