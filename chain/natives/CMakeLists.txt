# chain/natives: the native-contract kinds of the chain (token, task tree), their registration in the registry
# and the genesis "native" entries (params JSON -> contract storage) installed into the genesis state.
# Parsing uses nlohmann-json without exceptions (every access is type-checked first).
set(_swarm_natives_deps swarm::chain::block swarm::chain::state swarm::contracts::token swarm::vm::native
    nlohmann_json::nlohmann_json)
# The task tree joins as soon as its library exists (contracts/ is configured before chain/).
if(TARGET swarm_contracts_task_tree)
    list(APPEND _swarm_natives_deps swarm::contracts::task_tree)
    set(_swarm_natives_task_tree 1)
else()
    set(_swarm_natives_task_tree 0)
endif()
swarm_library(NAME chain_natives
    SOURCES natives.cpp params.cpp
    DEPS ${_swarm_natives_deps})
target_compile_definitions(swarm_chain_natives PUBLIC SWARM_NATIVES_TASK_TREE=${_swarm_natives_task_tree})
