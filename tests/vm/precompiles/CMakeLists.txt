swarm_test(NAME vm_precompiles_test
    SOURCES precompiles_test.cpp blake2f_test.cpp modexp_test.cpp bn254_test.cpp bls12_381_test.cpp kzg_test.cpp
    DEPS swarm::vm::precompiles swarm::vm::crypto nlohmann_json::nlohmann_json
    TIMEOUT 120)
swarm_benchmark(NAME vm_precompiles_bench
    SOURCES precompiles_bench.cpp
    DEPS swarm::vm::precompiles swarm::vm::crypto)
