swarm_test(NAME chain_execution_test
    SOURCES transition_test.cpp
    DEPS swarm::chain::execution)
# The native token against the solc-compiled ERC-20 through transition() (bytecode from
# tests/contracts/token/solidity/build).
swarm_test(NAME chain_native_token_tx_test
    SOURCES native_token_tx_test.cpp
    DEPS swarm::chain::execution swarm::contracts::token nlohmann_json::nlohmann_json)
