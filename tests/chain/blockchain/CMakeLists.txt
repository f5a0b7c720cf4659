swarm_test(NAME chain_blockchain_test
    SOURCES blockchain_test.cpp
    DEPS swarm::chain::blockchain)
