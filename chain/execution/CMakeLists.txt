# chain/execution: the vm::Host implementation and the transaction state transition (Cancun).
swarm_library(NAME chain_execution
    SOURCES host.cpp transition.cpp sender_cache.cpp
    DEPS swarm::chain::state swarm::chain::types swarm::vm::evm swarm::vm::precompiles swarm::vm::native swarm::vm::rlp
         swarm::vm::crypto)
