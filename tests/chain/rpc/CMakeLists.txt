swarm_test(NAME chain_rpc_test
    SOURCES dispatcher_test.cpp encode_test.cpp server_test.cpp
    DEPS swarm::chain::rpc
    TIMEOUT 120)
