swarm_test(NAME vm_crypto_test
    SOURCES keccak_test.cpp secp256k1_test.cpp hashes_test.cpp
    DEPS swarm::vm::crypto swarm::vm::rlp nlohmann_json::nlohmann_json)
