swarm_test(NAME chain_p2p_test
    SOURCES messages_test.cpp gossip_test.cpp
    DEPS swarm::chain::p2p
    TIMEOUT 120)
swarm_fuzzer(NAME fuzz_p2p_frame
    SOURCES fuzz_p2p_frame.cpp
    DEPS swarm::chain::p2p)
