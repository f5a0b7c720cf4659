// swarm-sim: the headless world simulator. All logic lives in swarm::simulator::sim (cli.cpp, server.cpp).
#include <iostream>

#include "simulator/sim/cli.hpp"

int main(int argc, char** argv) {
    return swarm::sim::sim_main(argc, argv, std::cout, std::cerr);
}
