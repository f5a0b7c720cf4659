swarm_test(NAME chain_state_test
    SOURCES state_test.cpp slot_map_test.cpp
    DEPS swarm::chain::state nlohmann_json::nlohmann_json)
