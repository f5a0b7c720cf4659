# Lowest first. Each folder is one library (swarm_chain_<sub>) and possibly a binary.
foreach(sub trie types state execution statetest block natives storage consensus blockchain mempool p2p rpc node ledger launcher)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
        add_subdirectory(${sub})
    endif()
endforeach()
