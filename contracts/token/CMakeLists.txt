# contracts/token: the swarm's native ERC-20 (token.hpp), the first user of the native-contract SDK.
swarm_library(NAME contracts_token
    SOURCES token.cpp
    DEPS swarm::vm::native)
