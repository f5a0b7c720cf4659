# chain/block: headers, blocks and bodies (RLP), roots and blooms, the receipt codec, chain config and genesis
# (JSON -> genesis block and state, parsed without exceptions), and block execution with root checks.
swarm_library(NAME chain_block
    SOURCES block.cpp genesis.cpp execute.cpp
    DEPS swarm::chain::execution swarm::chain::state swarm::chain::types swarm::chain::trie swarm::vm::rlp
         swarm::vm::crypto nlohmann_json::nlohmann_json)
