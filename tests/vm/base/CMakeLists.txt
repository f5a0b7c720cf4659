swarm_test(NAME vm_base_test SOURCES bytes_test.cpp uint256_test.cpp DEPS swarm::vm::base)
