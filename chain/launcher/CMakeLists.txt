# chain/launcher: the `swarm` binary (genesis, devnet, run, experiment). It only writes files, spawns and watches processes
# (swarm-node, swarm-sim, swarm-robot) and gathers their output, so it is an edge built with exceptions. It reads
# scenario files and talks to the simulator as a control client (simulator/scenario, simulator/protocol): the
# launcher sits above every layer.
swarm_library(NAME chain_launcher
    SOURCES genesis_writer.cpp process.cpp rpc_client.cpp nodes.cpp devnet.cpp run.cpp
    DEPS swarm::chain::natives swarm::chain::block swarm::vm::abi_json swarm::vm::crypto
         swarm::simulator::scenario swarm::simulator::protocol
         PkgConfig::SWARM_HTTPLIB nlohmann_json::nlohmann_json Threads::Threads
    EXCEPTIONS)
target_compile_definitions(swarm_chain_launcher PRIVATE SWARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
swarm_executable(NAME swarm
    SOURCES main.cpp
    DEPS swarm::chain::launcher CLI11::CLI11)
target_compile_definitions(swarm PRIVATE SWARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
