// libFuzzer target: any text gives a scenario or an error message, never a crash or an uncaught exception.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "simulator/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    auto s = swarm::sim::parse_scenario(std::string_view(reinterpret_cast<const char*>(data), size));
    if (s) {
        // A parsed scenario round-trips through its normalized form.
        auto again = swarm::sim::parse_scenario(swarm::sim::to_json(*s));
        if (!again || swarm::sim::to_json(*again) != swarm::sim::to_json(*s)) __builtin_trap();
    }
    return 0;
}
