# chain/node: the swarm-node binary and its wiring library (datadir, genesis, key file, mempool, gossip, JSON-RPC,
# Clique sealing by the wall clock or as a swarm-sim clock client). An edge: files, JSON and sockets, so built with exceptions (caught in Node::start).
swarm_library(NAME chain_node
    SOURCES node.cpp
    DEPS swarm::chain::blockchain swarm::chain::mempool swarm::chain::p2p swarm::chain::rpc swarm::simulator::protocol
         nlohmann_json::nlohmann_json Threads::Threads
    EXCEPTIONS)
swarm_executable(NAME swarm-node
    SOURCES main.cpp
    DEPS swarm::chain::node CLI11::CLI11 nlohmann_json::nlohmann_json)
