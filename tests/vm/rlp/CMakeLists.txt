swarm_test(NAME vm_rlp_test SOURCES rlp_test.cpp DEPS swarm::vm::rlp nlohmann_json::nlohmann_json)
# libFuzzer target (clang, -DSWARM_FUZZ=ON): the decoder never crashes, and decode(encode(x)) == x.
swarm_fuzzer(NAME fuzz_rlp SOURCES fuzz_rlp.cpp DEPS swarm::vm::rlp)
