swarm_test(NAME chain_storage_test
    SOURCES chain_store_test.cpp
    DEPS swarm::chain::storage)
swarm_test(NAME chain_storage_crash_test
    SOURCES crash_safety_test.cpp
    DEPS swarm::chain::blockchain
    TIMEOUT 120)
