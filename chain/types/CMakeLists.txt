# chain/types: transactions (legacy/EIP-155, EIP-2930, EIP-1559, EIP-4844), logs, blooms and receipts.
swarm_library(NAME chain_types
    SOURCES transaction.cpp log.cpp receipt.cpp
    DEPS swarm::vm::base swarm::vm::crypto swarm::vm::rlp)
