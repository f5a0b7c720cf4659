// Prints the task tree's JSON ABI (solc's shape) to stdout: the build writes it to
// <build>/contracts/task_tree/TaskTree.abi.json; contracts/task_tree/TaskTree.abi.json is the committed copy.
#include <cstdio>

#include "contracts/task_tree/task_tree.hpp"
#include "vm/abi/json/abi_json.hpp"

int main() {
    const auto contract = swarm::contracts::task_tree::make_task_tree();
    if (!contract->definition_error().empty()) {
        std::fprintf(stderr, "task tree definition: %s\n", contract->definition_error().c_str());
        return 1;
    }
    std::printf("%s\n", swarm::vm::to_json(contract->abi()).c_str());
    return 0;
}
