# ethers.js (tests/solidity/node_modules: ethers 6, solc 0.8.28) against `swarm devnet --nodes 3`. The node script
# stops the devnet on success and failure; the nodes also die with the launcher (PR_SET_PDEATHSIG).
if(NOT SWARM_TESTS)
    return()
endif()
find_program(NODE node)
set(_swarm_modules ${CMAKE_SOURCE_DIR}/tests/solidity/node_modules)
if(NOT NODE OR NOT EXISTS ${_swarm_modules}/ethers/package.json OR NOT EXISTS ${_swarm_modules}/solc/package.json)
    # No silent skip: a test that fails naming the cause.
    add_test(NAME integration_devnet_ethers
        COMMAND sh -c "echo 'node or tests/solidity/node_modules (ethers, solc) missing: run scripts/setup'; exit 1")
    return()
endif()
add_test(NAME integration_devnet_ethers
    COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/devnet_ethers_test.js
            --swarm $<TARGET_FILE:swarm> --node-bin $<TARGET_FILE:swarm-node>
            --modules ${_swarm_modules} --out ${CMAKE_CURRENT_BINARY_DIR}/devnet --timeout-ms 100000)
set_tests_properties(integration_devnet_ethers PROPERTIES TIMEOUT 120 LABELS integration)
