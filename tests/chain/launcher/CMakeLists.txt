swarm_test(NAME chain_launcher_test
    SOURCES launcher_test.cpp
    DEPS swarm::chain::launcher swarm::chain::blockchain
    TIMEOUT 60)
