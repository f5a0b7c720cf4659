# Tests mirror the tree: tests/vm/evm tests vm/evm, and so on; plus conformance (ethereum/tests) and integration.
set(SWARM_TEST_DIRS
    vm/base vm/crypto vm/rlp vm/evm vm/precompiles vm/abi vm/fixed vm/native
    contracts/token contracts/task_tree
    chain/trie chain/types chain/state chain/execution chain/statetest chain/block chain/storage
    chain/consensus chain/blockchain chain/mempool chain/p2p chain/rpc chain/node chain/ledger chain/natives chain/launcher
    simulator robots
    conformance solidity integration lint bench fuzz)
foreach(sub ${SWARM_TEST_DIRS})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
        add_subdirectory(${sub})
    endif()
endforeach()
