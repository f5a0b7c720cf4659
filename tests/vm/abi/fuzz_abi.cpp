// libFuzzer target for the ABI codec. The input is a type or signature text, a 0x00 byte, then data (no 0x00: the
// whole input is both). Properties checked on every input:
//  1. the type and signature parsers and every decoder (tuple, call, event, revert payloads) return a value or an
//     error, never crash (ASan/UBSan watch that);
//  2. whatever decodes re-encodes, and the encoding decodes canonically to the same values;
//  3. data accepted by the canonical decoder is exactly the encoding of what it decodes to.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "vm/abi/codec.hpp"
#include "vm/abi/event.hpp"
#include "vm/abi/revert.hpp"
#include "vm/abi/signature.hpp"

using namespace swarm;
using namespace swarm::vm;

namespace {

void check(bool ok) {
    if (!ok) std::abort();
}

void round_trip(std::span<const AbiType> types, bytes_view data) {
    auto values = abi_decode(types, data);
    if (!values) return;
    auto encoded = abi_encode(types, *values);
    check(static_cast<bool>(encoded));
    AbiDecodeOptions canonical;
    canonical.canonical = true;
    auto again = abi_decode(types, *encoded, canonical);
    check(again && *again == *values);
    if (auto strict = abi_decode(types, data, canonical)) check(*encoded == bytes(data));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const bytes_view in(data, size);
    size_t split = 0;
    while (split < size && data[split] != 0) ++split;
    const std::string_view text(reinterpret_cast<const char*>(data), split);
    const bytes_view payload = split < size ? in.substr(split + 1) : in;

    if (auto type = parse_abi_type(text)) {
        const std::vector<AbiType> one{*type};
        round_trip(one, payload);
        // A tuple's components as a parameter list (call data, return data).
        if (type->kind() == AbiKind::tuple) round_trip(types_of(type->components()), payload);
    }
    if (auto f = parse_function_signature(text)) {
        if (auto args = decode_call(*f, payload)) {
            auto call = encode_call(*f, *args);
            check(call && decode_call(*f, *call) && *decode_call(*f, *call) == *args);
        }
        (void)decode_return(*f, payload);
    }
    if (auto e = parse_event_signature(text)) {
        // Topics: up to four 32-byte words from the front of the payload, the rest is the log data.
        std::vector<Hash> topics;
        bytes_view rest = payload;
        while (topics.size() < 4 && rest.size() >= 32 && rest[0] % 2 == 0) {
            topics.push_back(Hash::from_view(rest.substr(0, 32)));
            rest = rest.substr(32);
        }
        (void)decode_event(*e, topics, rest);
    }
    if (auto err = parse_error_signature(text)) (void)decode_custom_error(*err, payload);
    (void)decode_error_string(payload);
    (void)decode_panic(payload);
    (void)call_selector(payload);
    return 0;
}
