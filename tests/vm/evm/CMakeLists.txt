# Unit tests, benchmark and fuzz target of vm/evm.
swarm_test(NAME vm_evm_test
    SOURCES evm_arithmetic_test.cpp evm_calls_test.cpp evm_env_test.cpp evm_flow_test.cpp evm_memory_test.cpp
            evm_storage_test.cpp evm_analysis_test.cpp evm_division_test.cpp
    DEPS swarm::vm::evm Threads::Threads)

swarm_benchmark(NAME evm_bench
    SOURCES evm_bench.cpp
    DEPS swarm::vm::evm nlohmann_json::nlohmann_json)

swarm_fuzzer(NAME fuzz_evm
    SOURCES fuzz_evm.cpp
    DEPS swarm::vm::evm)
