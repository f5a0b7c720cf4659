# chain/state: accounts, the journaled in-memory state over an optional committed StateReader, and the
# Merkle-Patricia state root.
swarm_library(NAME chain_state
    SOURCES slot_map.cpp state.cpp state_root.cpp
    DEPS swarm::vm::base swarm::vm::crypto swarm::vm::rlp swarm::vm::evm swarm::chain::trie)
