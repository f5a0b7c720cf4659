# vm/native: the SDK for contracts written in C++ (README.md): Solidity-ABI dispatch, typed storage with
# Solidity's layout, typed events, reverts, EVM-priced gas, and the registry a host dispatches through.
swarm_library(NAME vm_native
    SOURCES storage.cpp event.cpp context.cpp contract.cpp execute.cpp registry.cpp
    DEPS swarm::vm::base swarm::vm::crypto swarm::vm::evm swarm::vm::abi)
