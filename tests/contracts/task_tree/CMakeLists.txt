# The task-tree maths core against a double-precision reference model of the same definitions (test-only).
swarm_test(NAME contracts_task_tree_math_test
    SOURCES grf_test.cpp clustering_test.cpp
    DEPS swarm::contracts::task_tree_math
    TIMEOUT 120)
# Insert + variance query + re-clustering cost at 100, 1,000 and 10,000 reports.
swarm_benchmark(NAME task_tree_math_bench
    SOURCES task_tree_math_bench.cpp
    DEPS swarm::contracts::task_tree_math)
