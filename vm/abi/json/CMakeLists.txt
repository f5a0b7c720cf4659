# vm/abi/json: the contract ABI as solc's JSON (read and write). Built with exceptions because nlohmann-json
# reports type errors by throwing; every exception is caught inside and returned as an error value. Tooling
# and RPC use it; nothing on the consensus path does.
swarm_library(NAME vm_abi_json
    SOURCES abi_json.cpp
    DEPS swarm::vm::abi nlohmann_json::nlohmann_json
    EXCEPTIONS)
