# EXCEPTIONS: the networking and command-line edge (Asio, CLI11); errors are caught and logged here.
swarm_library(NAME simulator_sim
    SOURCES server.cpp truth.cpp cli.cpp
    DEPS swarm::simulator::scenario swarm::simulator::protocol swarm::simulator::world CLI11::CLI11 Threads::Threads
         nlohmann_json::nlohmann_json
    EXCEPTIONS)

swarm_executable(NAME swarm-sim SOURCES main.cpp DEPS swarm::simulator::sim)
