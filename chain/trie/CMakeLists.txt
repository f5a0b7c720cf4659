# chain/trie: the in-memory Merkle-Patricia trie (Yellow Paper appendix D) for state, storage,
# transaction and receipt roots.
swarm_library(NAME chain_trie
    SOURCES trie.cpp
    DEPS swarm::vm::crypto swarm::vm::rlp)
