swarm_test(NAME chain_types_test
    SOURCES transaction_test.cpp transaction_fixtures_test.cpp log_test.cpp
    DEPS swarm::chain::types nlohmann_json::nlohmann_json)
