# chain/mempool: the per-sender, nonce-ordered transaction pool with replacement and limits.
swarm_library(NAME chain_mempool
    SOURCES mempool.cpp
    DEPS swarm::chain::types swarm::chain::execution swarm::vm::crypto swarm::vm::base)
