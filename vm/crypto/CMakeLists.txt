# vm/crypto: Keccak-256 (ours), secp256k1 signatures (libsecp256k1 with recovery), SHA-256 and RIPEMD-160
# (OpenSSL) for the precompiles.
swarm_library(NAME vm_crypto
    SOURCES keccak.cpp secp256k1.cpp hashes.cpp
    DEPS swarm::vm::base OpenSSL::Crypto PkgConfig::SECP256K1)
