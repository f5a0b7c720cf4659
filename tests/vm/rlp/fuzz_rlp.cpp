// libFuzzer target for the RLP decoder. Properties checked on every input:
//  1. validate() and Reader never crash or read out of bounds (ASan/UBSan watch that);
//  2. an accepted input re-encodes to exactly itself (the decoder is canonical, so decode is injective and
//     encode(decode(x)) == x);
//  3. the bytes also drive an encoder (strings/integers/lists), whose output decodes back to what was put in.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "vm/rlp/rlp.hpp"

using namespace swarm;
using namespace swarm::rlp;

namespace {

void check(bool ok) {
    if (!ok) std::abort();
}

bytes reencode(const Item& item) {
    if (!item.is_list) return encode_string(item.payload);
    bytes payload;
    Reader r(item.payload);
    while (!r.at_end()) {
        auto next = r.next();
        check(static_cast<bool>(next));  // validate() accepted the whole tree
        payload += reencode(*next);
    }
    return encode_list_payload(payload);
}

/// Property 3: interpret the input as encoder instructions and check the round trip.
void encode_round_trip(bytes_view in) {
    struct Expected {
        int kind;  // 0 string, 1 uint64, 2 uint256, 3 open list, 4 close list
        bytes s;
        uint64_t v = 0;
        uint256 w;
    };
    std::vector<Expected> script;
    Encoder e;
    e.begin_list();
    int depth = 0;
    size_t i = 0;
    while (i < in.size() && script.size() < 64) {
        const uint8_t op = in[i++];
        switch (op % 5) {
            case 0: {
                const size_t n = i < in.size() ? in[i++] % 80 : 0;
                const size_t take = n < in.size() - i ? n : in.size() - i;
                bytes s(in.substr(i, take));
                i += take;
                e.add_string(s);
                script.push_back({0, s});
                break;
            }
            case 1: {
                uint64_t v = 0;
                for (int k = 0; k < 8 && i < in.size(); ++k) v = (v << 8) | in[i++];
                e.add_uint(v);
                script.push_back({1, {}, v});
                break;
            }
            case 2: {
                uint8_t buf[32]{};
                for (int k = 0; k < 32 && i < in.size(); ++k) buf[k] = in[i++];
                const uint256 w = load_be32(buf);
                e.add_uint(w);
                script.push_back({2, {}, 0, w});
                break;
            }
            case 3:
                if (depth < 20) {
                    e.begin_list();
                    ++depth;
                    script.push_back({3, {}});
                }
                break;
            default:
                if (depth > 0) {
                    e.end_list();
                    --depth;
                    script.push_back({4, {}});
                }
        }
    }
    while (depth-- > 0) {
        e.end_list();
        script.push_back({4, {}});
    }
    e.end_list();
    const bytes enc = std::move(e).finish();
    check(static_cast<bool>(validate(enc)));

    std::vector<Reader> stack;
    auto top = Reader::open_list(enc);
    check(static_cast<bool>(top));
    stack.push_back(*top);
    for (const auto& step : script) {
        Reader& r = stack.back();
        switch (step.kind) {
            case 0: {
                auto s = r.read_string();
                check(s && bytes(*s) == step.s);
                break;
            }
            case 1: {
                auto v = r.read_uint64();
                check(v && *v == step.v);
                break;
            }
            case 2: {
                auto w = r.read_uint256();
                check(w && *w == step.w);
                break;
            }
            case 3: {
                auto l = r.read_list();
                check(static_cast<bool>(l));
                stack.push_back(*l);
                break;
            }
            default:
                check(static_cast<bool>(stack.back().finish()));
                stack.pop_back();
        }
    }
    check(stack.size() == 1 && static_cast<bool>(stack.back().finish()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const bytes_view in(data, size);
    if (const auto item = validate(in)) check(reencode(*item) == bytes(in));

    // The typed readers on arbitrary input: each either fails or consumes, so this loop terminates.
    if (auto r = Reader::open_list(in)) {
        Reader reader = *r;
        for (int k = 0; k < 256 && !reader.at_end(); ++k) {
            const bytes_view before = reader.remaining();
            switch (k % 5) {
                case 0:
                    (void)reader.read_uint64();
                    break;
                case 1:
                    (void)reader.read_uint256();
                    break;
                case 2:
                    (void)reader.read_list();
                    break;
                case 3:
                    (void)reader.read_hash();
                    break;
                default:
                    (void)reader.read_string();
                    break;
            }
            if (reader.remaining() == before && !reader.next()) break;
        }
    }
    bytes_view stream = in;
    while (!stream.empty() && decode_item(stream)) {
    }
    encode_round_trip(in);
    return 0;
}
