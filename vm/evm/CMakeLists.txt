# vm/evm: the EVM interpreter (Cancun) behind the Host interface (host.hpp).
swarm_library(NAME vm_evm
    SOURCES analysis.cpp arithmetic.cpp baseline_execution.cpp instructions_calls.cpp instructions_env.cpp
            instructions_storage.cpp status.cpp
    DEPS swarm::vm::base swarm::vm::crypto)
# GCC manual (-fgcse): global CSE hurts computed-goto dispatch loops; without it the loop keeps pc, stack
# top and gas in registers.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_source_files_properties(baseline_execution.cpp PROPERTIES COMPILE_OPTIONS "-fno-gcse")
endif()
