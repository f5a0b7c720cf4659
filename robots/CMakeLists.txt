# Robot side (DESIGN.md, robots/): double precision and Eigen are fine here, nothing of it runs on chain.
# Everything stays deterministic given a seed (robots/common/rng.hpp).
find_package(Eigen3 REQUIRED NO_MODULE)

foreach(sub common slam behaviour navigation client controller runtime)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
        add_subdirectory(${sub})
    endif()
endforeach()
