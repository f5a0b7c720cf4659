# robots/client: the robot's side of the chain. A JSON-RPC client for its node (over an RpcTransport: HTTP with
# cpp-httplib, or a fake in tests), the task-tree ABI (submitReport and the views), and ChainClient, which signs
# reports, follows them by transaction hash and nonce across node restarts, and keeps the robot's Reward events
# in step with the canonical chain across reorganisations. An edge (sockets, JSON), so built with exceptions; no
# exception leaves the library.
swarm_library(NAME robots_client
    SOURCES rpc_transport.cpp node_client.cpp task_tree_abi.cpp chain_client.cpp
    DEPS swarm::robots::behaviour swarm::chain::types swarm::vm::abi swarm::vm::crypto swarm::vm::base
         nlohmann_json::nlohmann_json PkgConfig::SWARM_HTTPLIB Threads::Threads
    EXCEPTIONS)
