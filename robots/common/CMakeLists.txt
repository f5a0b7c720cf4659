swarm_library(NAME robots_common
    SOURCES rng.cpp geometry.cpp)
