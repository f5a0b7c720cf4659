# vm/precompiles: the Cancun precompiled contracts 0x01..0x09 (see precompiles.hpp). The bn254 field tower,
# curves and pairing are ours; SHA-256 and RIPEMD-160 come from vm/crypto (OpenSSL), ecrecover from
# libsecp256k1, modexp from OpenSSL's BIGNUM.
swarm_library(NAME vm_precompiles
    SOURCES precompiles.cpp modexp.cpp blake2f.cpp bn254.cpp
    DEPS swarm::vm::base swarm::vm::crypto OpenSSL::Crypto PkgConfig::SECP256K1)
