cmake_minimum_required(VERSION 3.25)
project(swarmchain VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SWARM_TESTS "Build the test binaries" ON)
option(SWARM_BENCHMARKS "Build the benchmark binaries" ON)
option(SWARM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(SWARM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
    set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(swarm)

# The repository root is the include root: #include "vm/base/bytes.hpp".
include_directories(${CMAKE_SOURCE_DIR})

# Fixtures are read from ../shared/fixtures beside the checkout, never copied in.
set(SWARM_FIXTURES_DIR "${CMAKE_SOURCE_DIR}/../shared/fixtures" CACHE PATH "ethereum/tests and evm-benchmarks fixtures")

find_package(OpenSSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SECP256K1 REQUIRED IMPORTED_TARGET libsecp256k1)
# Debian ships cpp-httplib as a compiled library whose pkg-config Cflags (OpenSSL/zlib/brotli support) change
# the class layouts, so every user takes them from this target.
pkg_check_modules(SWARM_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(tl-expected REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(leveldb REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
if(SWARM_TESTS)
    find_package(GTest REQUIRED)
    enable_testing()
endif()
# Benchmarks and fuzzers live beside the tests they belong to; GTest is needed to configure those folders.
if(NOT SWARM_TESTS AND (SWARM_FUZZ OR SWARM_BENCHMARKS))
    find_package(GTest QUIET)
endif()
if(SWARM_BENCHMARKS)
    find_package(benchmark REQUIRED)
endif()

# Layers, lowest first (DESIGN.md). A lower layer never links a higher one.
add_subdirectory(vm)
add_subdirectory(contracts)
add_subdirectory(chain)
add_subdirectory(simulator)
add_subdirectory(robots)
if(SWARM_TESTS OR SWARM_FUZZ OR SWARM_BENCHMARKS)
    add_subdirectory(tests)
endif()
