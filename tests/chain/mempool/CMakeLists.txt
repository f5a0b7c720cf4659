swarm_test(NAME chain_mempool_test
    SOURCES mempool_test.cpp
    DEPS swarm::chain::mempool
    TIMEOUT 60)
