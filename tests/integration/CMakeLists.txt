# Integration tests: real processes (swarm-node, swarm-sim, swarm-robot, swarm, ledger) on loopback with
# ephemeral ports, each test bounded in time and stopping every process it starts. One folder per topic.
file(GLOB _swarm_integration_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _swarm_integration_dirs)
foreach(dir ${_swarm_integration_dirs})
    if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
    endif()
endforeach()
