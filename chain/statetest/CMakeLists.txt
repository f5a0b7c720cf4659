# chain/statetest: the ethereum/tests state-test runner (library, JSON loading with exceptions at this edge)
# and the swarm-statetest binary.
swarm_library(NAME chain_statetest
    SOURCES statetest.cpp
    DEPS swarm::chain::execution swarm::chain::state swarm::chain::types nlohmann_json::nlohmann_json
         Threads::Threads
    EXCEPTIONS)
swarm_executable(NAME swarm-statetest
    SOURCES main.cpp
    DEPS swarm::chain::statetest CLI11::CLI11 nlohmann_json::nlohmann_json)
