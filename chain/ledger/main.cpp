// ledger: inspect and audit a swarm chain (chain/ledger/README.md).
#include <iostream>

#include "chain/ledger/cli.hpp"

int main(int argc, char** argv) {
    return swarm::chain::ledger::run_ledger(argc, argv, std::cout, std::cerr);
}
