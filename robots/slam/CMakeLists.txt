swarm_library(NAME robots_slam
    SOURCES ekf_slam.cpp
    DEPS swarm::robots::common swarm::vm::base Eigen3::Eigen)
