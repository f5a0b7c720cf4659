swarm_library(NAME robots_behaviour
    SOURCES bandit.cpp task_fsm.cpp wmsr.cpp
    DEPS swarm::robots::common)
