# chain/consensus: Clique proof of authority (EIP-225) with the EIP-3436 fork choice.
swarm_library(NAME chain_consensus
    SOURCES clique.cpp fork_choice.cpp
    DEPS swarm::chain::block swarm::vm::crypto swarm::vm::rlp)
