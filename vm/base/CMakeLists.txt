swarm_library(NAME vm_base
    SOURCES bytes.cpp uint256.cpp
    DEPS tl::expected)
