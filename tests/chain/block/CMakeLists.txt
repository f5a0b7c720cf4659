swarm_test(NAME chain_block_test
    SOURCES block_test.cpp genesis_test.cpp execute_test.cpp
    DEPS swarm::chain::block)
