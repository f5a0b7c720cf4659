swarm_test(NAME chain_natives_test
    SOURCES natives_test.cpp
    DEPS swarm::chain::natives swarm::chain::execution
    TIMEOUT 60)
