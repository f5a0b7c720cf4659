# chain/rpc: JSON-RPC 2.0 (the Ethereum method subset wallets and ethers.js need) over a transport-independent
# dispatcher, and an HTTP server over cpp-httplib on loopback. Exceptions stay inside this library: nlohmann-json
# and cpp-httplib throw, and every entry point catches them and answers with a JSON-RPC error.
swarm_library(NAME chain_rpc
    SOURCES call.cpp encode.cpp dispatcher.cpp server.cpp
    DEPS swarm::chain::blockchain nlohmann_json::nlohmann_json PkgConfig::SWARM_HTTPLIB Threads::Threads
    EXCEPTIONS)
target_compile_definitions(swarm_chain_rpc PRIVATE SWARM_VERSION="${PROJECT_VERSION}")
