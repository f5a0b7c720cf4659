swarm_test(NAME chain_execution_test
    SOURCES transition_test.cpp
    DEPS swarm::chain::execution)
