swarm_test(NAME chain_consensus_test
    SOURCES clique_test.cpp fork_choice_test.cpp
    DEPS swarm::chain::consensus)
