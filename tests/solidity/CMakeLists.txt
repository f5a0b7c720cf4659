# Only test targets live here.
if(NOT SWARM_TESTS)
    return()
endif()
# Solidity compatibility: contracts compiled by the pinned npm solc (package.json) are deployed and called
# through signed transactions and the state transition. compile.js writes the artifacts into the build tree
# at build time; the test reads them from there.
set(SOLIDITY_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/contracts/SwarmToken.sol
    ${CMAKE_CURRENT_SOURCE_DIR}/contracts/Factory.sol)
set(SOLIDITY_ARTIFACTS_DIR ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
set(SOLIDITY_ARTIFACTS
    ${SOLIDITY_ARTIFACTS_DIR}/SwarmToken.json
    ${SOLIDITY_ARTIFACTS_DIR}/Factory.json
    ${SOLIDITY_ARTIFACTS_DIR}/Child.json)

find_program(NODE node)
set(SOLIDITY_UNAVAILABLE "")
if(NOT NODE)
    set(SOLIDITY_UNAVAILABLE "node was not found when CMake configured the build")
elseif(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/solc/package.json)
    set(SOLIDITY_UNAVAILABLE "tests/solidity/node_modules/solc is missing")
endif()

swarm_test(NAME solidity_test
    SOURCES solidity_test.cpp
    DEPS swarm::chain::execution swarm::chain::types swarm::chain::state swarm::vm::abi swarm::vm::abi_json
         swarm::vm::crypto swarm::vm::rlp nlohmann_json::nlohmann_json)

if(SOLIDITY_UNAVAILABLE)
    # No silent skip: the test binary is still built and fails, naming the cause.
    message(WARNING "solidity_test: ${SOLIDITY_UNAVAILABLE}; run scripts/setup (npm ci in tests/solidity) and "
                    "re-run cmake. Until then solidity_test fails.")
    target_compile_definitions(solidity_test PRIVATE
        "SWARM_SOLIDITY_UNAVAILABLE=\"${SOLIDITY_UNAVAILABLE}: run scripts/setup and re-run cmake\"")
else()
    add_custom_command(
        OUTPUT ${SOLIDITY_ARTIFACTS}
        COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/compile.js ${SOLIDITY_ARTIFACTS_DIR}
        DEPENDS ${SOLIDITY_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/compile.js
                ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
        COMMENT "Compiling Solidity test contracts with solc"
        VERBATIM)
    add_custom_target(solidity_artifacts DEPENDS ${SOLIDITY_ARTIFACTS})
    add_dependencies(solidity_test solidity_artifacts)
endif()
target_compile_definitions(solidity_test PRIVATE SWARM_SOLIDITY_ARTIFACTS_DIR="${SOLIDITY_ARTIFACTS_DIR}")
