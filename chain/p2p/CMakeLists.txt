# chain/p2p: gossip over TCP with standalone Asio (frames, handshake, flooding, range sync, peer limits).
# Built with exceptions because Asio uses them; they are caught at the handler boundary.
swarm_library(NAME chain_p2p
    SOURCES messages.cpp gossip.cpp
    DEPS swarm::vm::base swarm::vm::crypto swarm::vm::rlp Threads::Threads
    EXCEPTIONS)
target_compile_definitions(swarm_chain_p2p PUBLIC ASIO_STANDALONE)
