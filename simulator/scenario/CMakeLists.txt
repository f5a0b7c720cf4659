# EXCEPTIONS: config parsing is an edge (STYLE.md); nlohmann-json reports errors by throwing, caught in this library.
swarm_library(NAME simulator_scenario
    SOURCES scenario.cpp
    DEPS swarm::simulator::world nlohmann_json::nlohmann_json
    EXCEPTIONS)
