# vm/evm: the EVM interpreter (Cancun) behind the Host interface (host.hpp).
swarm_library(NAME vm_evm
    SOURCES analysis.cpp arithmetic.cpp baseline_execution.cpp instructions_calls.cpp instructions_env.cpp
            instructions_storage.cpp status.cpp
    DEPS swarm::vm::base swarm::vm::crypto)
