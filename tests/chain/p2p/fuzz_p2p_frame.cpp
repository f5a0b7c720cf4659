// libFuzzer target: any byte string fed to the frame and message decoders gets a value or an error, never a
// crash, and whatever decodes re-encodes to the same frame (the codec is canonical).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "chain/p2p/messages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace swarm::chain::p2p;
    const swarm::bytes_view in(data, size);
    if (auto m = decode_frame(in, 1 << 20)) {
        if (encode_frame(*m) != swarm::bytes(in)) std::abort();
    }
    if (auto m = decode_body(in)) {
        const swarm::bytes frame = encode_frame(*m);
        if (swarm::bytes_view(frame).substr(4) != in) std::abort();
    }
    (void)parse_frame_length(in, 1 << 20);
    return 0;
}
