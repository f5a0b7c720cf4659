swarm_library(NAME robots_navigation
    SOURCES navigation_grf.cpp walks.cpp goal_controller.cpp navigator.cpp
    DEPS swarm::robots::common Eigen3::Eigen)
