# The runner's own behaviour on hand-written fixtures (fast).
swarm_test(NAME statetest_runner_test
    SOURCES statetest_runner_test.cpp
    DEPS swarm::chain::statetest)

# The ethereum/tests state-test conformance run: about 1.5 CPU-minutes in Release, most of it one case
# (stTimeConsuming/CALLBlake2f_MaxRounds: 2^32 - 1 blake2f rounds).
swarm_test(NAME conformance_statetest_test
    SOURCES conformance_test.cpp
    DEPS swarm::chain::statetest
    LABELS conformance
    TIMEOUT 1200)
