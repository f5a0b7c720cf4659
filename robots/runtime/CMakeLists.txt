# robots/runtime: what turns the decision core into the swarm-robot process. The scenario -> configuration
# mapping, the simulator's robot role (simulator/protocol), the chain client, the W-MSR belief exchange, the
# per-robot CSV outputs and the tick loop. An edge (files, JSON, sockets), so built with exceptions, all caught
# inside.
swarm_library(NAME robots_runtime
    SOURCES setup.cpp belief_board.cpp outputs.cpp reward_model.cpp runner.cpp
    DEPS swarm::robots::controller swarm::robots::client swarm::simulator::protocol
         nlohmann_json::nlohmann_json
    EXCEPTIONS)
