# vm/precompiles: the Cancun precompiled contracts 0x01..0x0a (see precompiles.hpp). The prime fields, field
# towers, curves and pairings of bn254 and BLS12-381 are ours; SHA-256 and RIPEMD-160 come from vm/crypto
# (OpenSSL), ecrecover from libsecp256k1, modexp from OpenSSL's BIGNUM.
swarm_library(NAME vm_precompiles
    SOURCES precompiles.cpp modexp.cpp blake2f.cpp bn254.cpp bls12_381.cpp kzg.cpp
    DEPS swarm::vm::base swarm::vm::crypto OpenSSL::Crypto PkgConfig::SECP256K1)
