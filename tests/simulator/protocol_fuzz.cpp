// libFuzzer target: the frame reader and decoder must turn any byte stream into frames or errors, never a crash;
// a Hello's proof (attacker-chosen signature or MAC bytes) goes through the simulator's checks as well.
#include <cstddef>
#include <cstdint>

#include "simulator/protocol/auth.hpp"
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
            if (const auto* hello = std::get_if<Hello>(&*m)) {
                // The nonce and secret are fixed: what varies is the proof, as on the wire.
                const swarm::Hash nonce{};
                (void)proof_signer(nonce, *hello);
                (void)mac_proof_matches(Secret{}, nonce, *hello);
            }
        }
    }
    return 0;
}
