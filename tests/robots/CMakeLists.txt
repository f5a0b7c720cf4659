# Tests of robots/ (EKF-SLAM, bandit, FSM, W-MSR, navigation GRF, walks, metrics, the robot core).
find_package(Eigen3 REQUIRED NO_MODULE)

swarm_test(NAME robots_common_test SOURCES rng_test.cpp geometry_test.cpp DEPS swarm::robots::common TIMEOUT 60)
swarm_test(NAME robots_slam_test SOURCES ekf_slam_test.cpp DEPS swarm::robots::slam TIMEOUT 120)
swarm_test(NAME robots_behaviour_test SOURCES bandit_test.cpp task_fsm_test.cpp wmsr_test.cpp
    DEPS swarm::robots::behaviour TIMEOUT 60)
swarm_test(NAME robots_navigation_test SOURCES navigation_grf_test.cpp walks_test.cpp
    DEPS swarm::robots::navigation TIMEOUT 60)
swarm_test(NAME robots_controller_test SOURCES metrics_test.cpp robot_core_test.cpp mini_world.cpp
    DEPS swarm::robots::controller TIMEOUT 120)

# Per-tick CPU time of EKF + FSM + navigation for a robot with 10 landmarks and 1,000 GRF points (issue 7:
# at most 0.5 ms per tick).
swarm_benchmark(NAME robot_bench SOURCES robot_bench.cpp mini_world.cpp DEPS swarm::robots::controller)

# The chain client (JSON-RPC, signing, report tracking, restarts, reorgs) against an in-memory fake node: no ports.
swarm_test(NAME robots_client_test SOURCES chain_client_test.cpp fake_node.cpp
    DEPS swarm::robots::client TIMEOUT 60)
# The swarm-robot wiring: scenario -> configuration, reward model, W-MSR belief directory, key files, outputs.
swarm_test(NAME robots_runtime_test SOURCES runtime_test.cpp DEPS swarm::robots::runtime TIMEOUT 60)
