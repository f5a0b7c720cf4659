// libFuzzer target: the frame reader and decoder must turn any byte stream into frames or errors, never a crash.
#include <cstddef>
#include <cstdint>

#include "simulator/protocol/codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace swarm::sim::protocol;
    FrameReader reader;
    reader.feed(data, size);
    for (;;) {
        auto frame = reader.next();
        if (!frame || !*frame) break;
        auto m = decode(**frame);
        if (m) {
            // Whatever decodes must encode back to the same body.
            const swarm::bytes again = encode(*m);
            if (again.substr(kLengthPrefixBytes) != swarm::bytes(**frame)) __builtin_trap();
        }
    }
    return 0;
}
