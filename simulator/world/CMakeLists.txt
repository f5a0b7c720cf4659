swarm_library(NAME simulator_world
    SOURCES rng.cpp kinematics.cpp sensors.cpp placement.cpp world.cpp
    DEPS swarm::vm::base)
