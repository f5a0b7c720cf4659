# Unit tests: pure, no ports, no sleeping.
swarm_test(NAME simulator_world_test
    SOURCES rng_test.cpp kinematics_test.cpp sensors_test.cpp world_test.cpp
    DEPS swarm::simulator::world swarm::simulator::scenario
    TIMEOUT 60)
swarm_test(NAME simulator_scenario_test
    SOURCES scenario_test.cpp
    DEPS swarm::simulator::scenario
    TIMEOUT 60)
swarm_test(NAME simulator_protocol_test
    SOURCES protocol_test.cpp auth_test.cpp
    DEPS swarm::simulator::protocol swarm::simulator::world
    TIMEOUT 60)
swarm_test(NAME simulator_truth_test
    SOURCES truth_test.cpp
    DEPS swarm::simulator::sim nlohmann_json::nlohmann_json
    TIMEOUT 60)

# Integration: the server in-process and the real swarm-sim binary, on ephemeral loopback ports; attacks on the real
# binary started with authentication (sim_attack_test.cpp, PROTOCOL.md "Authentication").
swarm_test(NAME simulator_integration_test
    SOURCES server_test.cpp sim_binary_test.cpp sim_attack_test.cpp
    DEPS swarm::simulator::sim swarm::simulator::protocol Threads::Threads
    LABELS integration
    TIMEOUT 180)
if(TARGET simulator_integration_test)
    target_compile_definitions(simulator_integration_test PRIVATE SWARM_SIM_BINARY="$<TARGET_FILE:swarm-sim>")
    add_dependencies(simulator_integration_test swarm-sim)
endif()

# Benchmarks (not run by CTest; figures in simulator/README.md).
swarm_benchmark(NAME sim_bench
    SOURCES sim_bench.cpp
    DEPS swarm::simulator::world swarm::simulator::scenario)
swarm_benchmark(NAME sim_protocol_bench PLAIN
    SOURCES sim_protocol_bench.cpp
    DEPS swarm::simulator::sim swarm::simulator::protocol Threads::Threads)

# Fuzzers (built only with -DSWARM_FUZZ=ON and clang).
swarm_fuzzer(NAME sim_protocol_fuzz SOURCES protocol_fuzz.cpp DEPS swarm::simulator::protocol)
swarm_fuzzer(NAME sim_scenario_fuzz SOURCES scenario_fuzz.cpp DEPS swarm::simulator::scenario)
