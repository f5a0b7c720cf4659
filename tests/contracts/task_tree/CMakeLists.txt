# The task-tree maths core against a double-precision reference model of the same definitions (test-only).
swarm_test(NAME contracts_task_tree_math_test
    SOURCES grf_test.cpp clustering_test.cpp
    DEPS swarm::contracts::task_tree_math
    TIMEOUT 120)
# The contract through transactions (chain::transition): hand-computed branches, conservation, malicious
# robot, determinism, the committed ABI JSON.
swarm_test(NAME contracts_task_tree_test
    SOURCES task_tree_test.cpp
    DEPS swarm::contracts::task_tree swarm::chain::execution swarm::chain::state swarm::vm::abi_json
    TIMEOUT 120)
# A double-precision model of the same rules against the contract over >= 2,000 randomized reports.
swarm_test(NAME contracts_task_tree_model_test
    SOURCES reference_model_test.cpp
    DEPS swarm::contracts::task_tree swarm::chain::execution swarm::chain::state
    TIMEOUT 120)
# Insert + variance query + re-clustering cost at 100, 1,000 and 10,000 reports.
swarm_benchmark(NAME task_tree_math_bench
    SOURCES task_tree_math_bench.cpp
    DEPS swarm::contracts::task_tree_math)
# submitReport transactions into contracts holding 100, 1,000 and 10,000 reports: time and gas per report.
swarm_benchmark(NAME task_tree_bench
    SOURCES task_tree_bench.cpp
    DEPS swarm::contracts::task_tree swarm::chain::execution swarm::chain::state GTest::gtest)
