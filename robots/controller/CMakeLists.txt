swarm_library(NAME robots_controller
    SOURCES robot_profile.cpp metrics.cpp robot_core.cpp
    DEPS swarm::robots::slam swarm::robots::behaviour swarm::robots::navigation swarm::robots::common)
