# ABI codec tests. Golden vectors: ../shared/fixtures/ethereum-tests/ABITests and the ethers/solc vectors
# beside this file (regenerate them with gen_ethers_vectors.js; the tests need no npm).
swarm_test(NAME vm_abi_test
    SOURCES abi_type_test.cpp abi_codec_test.cpp abi_signature_test.cpp abi_vectors_test.cpp
    DEPS swarm::vm::abi nlohmann_json::nlohmann_json
    TIMEOUT 120)
swarm_test(NAME vm_abi_json_test SOURCES abi_json_test.cpp DEPS swarm::vm::abi_json TIMEOUT 60)
# libFuzzer target (clang, -DSWARM_FUZZ=ON): type and signature parsers and every decoder, with round trips.
swarm_fuzzer(NAME fuzz_abi SOURCES fuzz_abi.cpp DEPS swarm::vm::abi)
