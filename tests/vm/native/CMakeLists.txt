swarm_test(NAME vm_native_test
    SOURCES abi_types_test.cpp storage_test.cpp execute_test.cpp
    DEPS swarm::vm::native swarm::vm::abi_json nlohmann_json::nlohmann_json)
# Bytecode and native contracts calling each other through one host (uses the interpreter and the token).
swarm_test(NAME vm_native_evm_test
    SOURCES evm_interop_test.cpp
    DEPS swarm::vm::native swarm::vm::evm swarm::contracts::token)
# An empty call, a storage write and a fixed-point exp: native vs the same in EVM bytecode (README.md).
swarm_benchmark(NAME native_bench
    SOURCES native_bench.cpp
    DEPS swarm::vm::native swarm::vm::evm swarm::vm::fixed)
