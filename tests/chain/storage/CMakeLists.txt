swarm_test(NAME chain_storage_test
    SOURCES chain_store_test.cpp
    DEPS swarm::chain::storage)
