swarm_library(NAME robots_controller
    SOURCES robot_profile.cpp metrics.cpp robot_core.cpp
    DEPS swarm::robots::slam swarm::robots::behaviour swarm::robots::navigation swarm::robots::common)
# The robot controller process (BRIEF: swarm-robot lives here); the wiring is robots/runtime.
swarm_executable(NAME swarm-robot
    SOURCES main.cpp
    DEPS swarm::robots::runtime CLI11::CLI11)
