#include "vm/abi/event.hpp"

#include "vm/crypto/keccak.hpp"

namespace swarm::vm {

namespace {

using Status = Result<void, AbiError>;
tl::unexpected<AbiError> err(AbiError e) { return tl::unexpected(e); }

bool hashed_when_indexed(const AbiType& t) {
    return t.is_dynamic() || t.kind() == AbiKind::fixed_array || t.kind() == AbiKind::tuple;
}

/// Appends the in-place encoding used for indexed arrays and tuples (Solidity docs, "Encoding of Indexed
/// Event Parameters"): value types as their word, bytes and string padded to a multiple of 32 bytes, arrays
/// and tuples as their members' encodings concatenated, all without lengths or offsets.
Status in_place(const AbiType& t, const AbiValue& v, bytes& out, unsigned depth) {
    if (depth > kAbiMaxTypeDepth) return err(AbiError::type_too_deep);
    switch (t.kind()) {
        case AbiKind::bytes:
        case AbiKind::string: {
            bytes_view content;
            if (t.kind() == AbiKind::bytes) {
                if (!v.bytes()) return err(AbiError::value_mismatch);
                content = *v.bytes();
            } else {
                if (!v.string()) return err(AbiError::value_mismatch);
                content = as_bytes(*v.string());
            }
            out.append(content);
            out.append((32 - content.size() % 32) % 32, 0);
            return {};
        }
        case AbiKind::fixed_array:
        case AbiKind::dynamic_array: {
            const AbiValue::List* items = v.list();
            if (!items) return err(AbiError::value_mismatch);
            if (t.kind() == AbiKind::fixed_array && items->size() != t.length()) return err(AbiError::wrong_length);
            for (const auto& item : *items)
                if (auto s = in_place(t.element(), item, out, depth + 1); !s) return s;
            return {};
        }
        case AbiKind::tuple: {
            const AbiValue::List* items = v.list();
            if (!items) return err(AbiError::value_mismatch);
            if (items->size() != t.components().size()) return err(AbiError::wrong_length);
            for (size_t i = 0; i < items->size(); ++i)
                if (auto s = in_place(t.components()[i].type, (*items)[i], out, depth + 1); !s) return s;
            return {};
        }
        default: {
            auto w = abi_encode_word(t, v);
            if (!w) return err(w.error());
            out.append(w->view());
            return {};
        }
    }
}

size_t indexed_count(const AbiEvent& e) {
    size_t n = 0;
    for (const auto& p : e.inputs) n += p.indexed ? 1 : 0;
    return n;
}

}  // namespace

Result<Hash, AbiError> encode_topic(const AbiType& type, const AbiValue& value) {
    if (!hashed_when_indexed(type)) return abi_encode_word(type, value);
    if (type.kind() == AbiKind::bytes) {
        if (!value.bytes()) return err(AbiError::value_mismatch);
        return keccak256(*value.bytes());
    }
    if (type.kind() == AbiKind::string) {
        if (!value.string()) return err(AbiError::value_mismatch);
        return keccak256(as_bytes(*value.string()));
    }
    bytes enc;
    if (auto s = in_place(type, value, enc, 0); !s) return err(s.error());
    return keccak256(enc);
}

Result<AbiLog, AbiError> encode_event(const AbiEvent& e, std::span<const AbiValue> args) {
    if (args.size() != e.inputs.size()) return err(AbiError::too_many_values);
    if (indexed_count(e) > (e.anonymous ? 4u : 3u)) return err(AbiError::too_many_indexed);
    AbiLog log;
    if (!e.anonymous) log.topics.push_back(e.topic0());
    std::vector<AbiType> data_types;
    std::vector<AbiValue> data_values;
    for (size_t i = 0; i < args.size(); ++i) {
        if (e.inputs[i].indexed) {
            auto topic = encode_topic(e.inputs[i].type, args[i]);
            if (!topic) return err(topic.error());
            log.topics.push_back(*topic);
        } else {
            data_types.push_back(e.inputs[i].type);
            data_values.push_back(args[i]);
        }
    }
    auto data = abi_encode(std::span<const AbiType>{data_types}, data_values);
    if (!data) return err(data.error());
    log.data = std::move(*data);
    return log;
}

Result<std::vector<AbiValue>, AbiError> decode_event(const AbiEvent& e, std::span<const Hash> topics, bytes_view data,
                                                     const AbiDecodeOptions& options) {
    const size_t first = e.anonymous ? 0 : 1;
    if (topics.size() != first + indexed_count(e)) return err(AbiError::bad_topics);
    if (!e.anonymous && topics[0] != e.topic0()) return err(AbiError::bad_topics);
    std::vector<AbiType> data_types;
    for (const auto& p : e.inputs)
        if (!p.indexed) data_types.push_back(p.type);
    auto data_values = abi_decode(std::span<const AbiType>{data_types}, data, options);
    if (!data_values) return err(data_values.error());
    std::vector<AbiValue> out;
    out.reserve(e.inputs.size());
    size_t t = first, d = 0;
    for (const auto& p : e.inputs) {
        if (!p.indexed) {
            out.push_back(std::move((*data_values)[d++]));
            continue;
        }
        const Hash& topic = topics[t++];
        if (hashed_when_indexed(p.type)) {
            out.push_back(AbiValue::of_bytes(topic.view()));
            continue;
        }
        auto v = abi_decode_word(p.type, topic);
        if (!v) return err(v.error());
        out.push_back(std::move(*v));
    }
    return out;
}

}  // namespace swarm::vm
