# chain/ledger: the `ledger` CLI and its library: chain sources (a datadir opened read-only, or JSON-RPC), the
# verify / replay / diff / stats audits, ABI-decoded logs and task-tree views. An edge (files, HTTP, JSON), so
# built with exceptions; every exception is caught inside and becomes an error value or an exit code.
swarm_library(NAME chain_ledger
    SOURCES source.cpp rpc_source.cpp audit.cpp abi_catalog.cpp views.cpp cli.cpp
    DEPS swarm::chain::blockchain swarm::chain::natives swarm::chain::rpc swarm::contracts::token swarm::vm::abi swarm::vm::abi_json
         leveldb::leveldb nlohmann_json::nlohmann_json PkgConfig::SWARM_HTTPLIB CLI11::CLI11
    EXCEPTIONS)
target_compile_definitions(swarm_chain_ledger PRIVATE SWARM_LEDGER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
swarm_executable(NAME ledger
    SOURCES main.cpp
    DEPS swarm::chain::ledger)
