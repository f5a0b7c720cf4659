#include "vm/abi/codec.hpp"

#include <cstring>
#include <optional>

namespace swarm::vm {

namespace {

constexpr size_t kWord = 32;

using Status = Result<void, AbiError>;

Status ok() { return {}; }
tl::unexpected<AbiError> err(AbiError e) { return tl::unexpected(e); }

bool valid_int_bits(unsigned bits) { return bits >= 8 && bits <= 256 && bits % 8 == 0; }

/// The maximal depth of a type list; checked once per call so the recursion below is bounded.
template <class Seq>
bool too_deep(const Seq& seq) {
    for (size_t i = 0; i < seq.size(); ++i)
        if (seq.type(i).depth() > kAbiMaxTypeDepth) return true;
    return false;
}

// Type sequences: the components of a tuple, the repeated element of an array, or a top-level list.
struct ListSeq {
    std::span<const AbiType> types;
    size_t size() const { return types.size(); }
    const AbiType& type(size_t i) const { return types[i]; }
};
struct ParamSeq {
    std::span<const AbiParam> params;
    size_t size() const { return params.size(); }
    const AbiType& type(size_t i) const { return params[i].type; }
};
struct RepeatSeq {
    const AbiType* element;
    size_t n;
    size_t size() const { return n; }
    const AbiType& type(size_t) const { return *element; }
};

template <class Seq>
uint64_t head_total(const Seq& seq) {
    uint64_t total = 0;
    for (size_t i = 0; i < seq.size(); ++i)
        if (__builtin_add_overflow(total, seq.type(i).head_size(), &total)) return UINT64_MAX;
    return total;
}

void append_word(bytes& out, const uint256& w) {
    uint8_t buf[kWord];
    store_be(buf, w);
    out.append(buf, kWord);
}

// ---------------------------------------------------------------------------------------------------------
// Encoding.

/// Writes the word of a static elementary value to dst[0..32).
Status encode_elementary(const AbiType& t, const AbiValue& v, uint8_t* dst) {
    std::memset(dst, 0, kWord);
    switch (t.kind()) {
        case AbiKind::unsigned_int: {
            if (!valid_int_bits(t.size())) return err(AbiError::bad_type);
            const uint256* w = v.word();
            if (!w) return err(AbiError::value_mismatch);
            if (t.size() < 256 && (*w >> t.size())) return err(AbiError::value_out_of_range);
            store_be(dst, *w);
            return ok();
        }
        case AbiKind::signed_int: {
            if (!valid_int_bits(t.size())) return err(AbiError::bad_type);
            const uint256* w = v.word();
            if (!w) return err(AbiError::value_mismatch);
            if (signextend(uint256{t.size() / 8 - 1}, *w) != *w) return err(AbiError::value_out_of_range);
            store_be(dst, *w);
            return ok();
        }
        case AbiKind::address: {
            const Address* a = v.address();
            if (!a) return err(AbiError::value_mismatch);
            std::memcpy(dst + 12, a->data(), 20);
            return ok();
        }
        case AbiKind::boolean: {
            const bool* b = v.boolean();
            if (!b) return err(AbiError::value_mismatch);
            dst[31] = *b ? 1 : 0;
            return ok();
        }
        case AbiKind::fixed_bytes: {
            if (t.size() < 1 || t.size() > 32) return err(AbiError::bad_type);
            const bytes* b = v.bytes();
            if (!b) return err(AbiError::value_mismatch);
            if (b->size() != t.size()) return err(AbiError::wrong_length);
            std::memcpy(dst, b->data(), b->size());
            return ok();
        }
        default:
            return err(AbiError::value_mismatch);
    }
}

template <class Seq>
Status encode_sequence(const Seq& seq, std::span<const AbiValue> values, bytes& out);

/// Appends the in-place encoding of a static value (head_size() bytes).
Status encode_static(const AbiType& t, const AbiValue& v, bytes& out) {
    switch (t.kind()) {
        case AbiKind::fixed_array: {
            const AbiValue::List* items = v.list();
            if (!items) return err(AbiError::value_mismatch);
            if (items->size() != t.length()) return err(AbiError::wrong_length);
            for (const auto& item : *items)
                if (auto s = encode_static(t.element(), item, out); !s) return s;
            return ok();
        }
        case AbiKind::tuple: {
            const AbiValue::List* items = v.list();
            if (!items) return err(AbiError::value_mismatch);
            if (items->size() != t.components().size()) return err(AbiError::wrong_length);
            for (size_t i = 0; i < items->size(); ++i)
                if (auto s = encode_static(t.components()[i].type, (*items)[i], out); !s) return s;
            return ok();
        }
        default: {
            uint8_t word[kWord];
            if (auto s = encode_elementary(t, v, word); !s) return s;
            out.append(word, kWord);
            return ok();
        }
    }
}

/// Appends the tail encoding of a dynamic value.
Status encode_tail(const AbiType& t, const AbiValue& v, bytes& out) {
    switch (t.kind()) {
        case AbiKind::bytes:
        case AbiKind::string: {
            bytes_view content;
            if (t.kind() == AbiKind::bytes) {
                const bytes* b = v.bytes();
                if (!b) return err(AbiError::value_mismatch);
                content = *b;
            } else {
                const std::string* s = v.string();
                if (!s) return err(AbiError::value_mismatch);
                content = as_bytes(*s);
            }
            append_word(out, uint256{content.size()});
            out.append(content);
            out.append((kWord - content.size() % kWord) % kWord, 0);
            return ok();
        }
        case AbiKind::dynamic_array: {
            const AbiValue::List* items = v.list();
            if (!items) return err(AbiError::value_mismatch);
            append_word(out, uint256{items->size()});
            return encode_sequence(RepeatSeq{&t.element(), items->size()}, *items, out);
        }
        case AbiKind::fixed_array: {
            const AbiValue::List* items = v.list();
            if (!items) return err(AbiError::value_mismatch);
            if (items->size() != t.length()) return err(AbiError::wrong_length);
            return encode_sequence(RepeatSeq{&t.element(), items->size()}, *items, out);
        }
        case AbiKind::tuple: {
            const AbiValue::List* items = v.list();
            if (!items) return err(AbiError::value_mismatch);
            if (items->size() != t.components().size()) return err(AbiError::wrong_length);
            return encode_sequence(ParamSeq{t.components()}, *items, out);
        }
        default:
            return err(AbiError::value_mismatch);
    }
}

/// Heads then tails; offsets count from the start of this sequence's encoding (ABI spec: "head(X(i)) =
/// enc(len(head(X(1)) ... head(X(k)) tail(X(1)) ... tail(X(i-1))))").
template <class Seq>
Status encode_sequence(const Seq& seq, std::span<const AbiValue> values, bytes& out) {
    if (seq.size() != values.size()) return err(AbiError::too_many_values);
    const uint64_t heads = head_total(seq);
    bytes head;
    bytes tail;
    for (size_t i = 0; i < seq.size(); ++i) {
        const AbiType& t = seq.type(i);
        if (t.is_dynamic()) {
            append_word(head, uint256{heads + tail.size()});
            if (auto s = encode_tail(t, values[i], tail); !s) return s;
        } else {
            if (auto s = encode_static(t, values[i], head); !s) return s;
        }
    }
    out.append(head);
    out.append(tail);
    return ok();
}

template <class Seq>
Result<bytes, AbiError> encode_top(const Seq& seq, std::span<const AbiValue> values) {
    if (too_deep(seq)) return err(AbiError::type_too_deep);
    bytes out;
    if (auto s = encode_sequence(seq, values, out); !s) return err(s.error());
    return out;
}

// ---------------------------------------------------------------------------------------------------------
// Decoding.

/// Decodes a static elementary word, rejecting non-canonical forms.
Result<AbiValue, AbiError> decode_elementary(const AbiType& t, const uint8_t* p) {
    const uint256 w = load_be32(p);
    switch (t.kind()) {
        case AbiKind::unsigned_int:
            if (!valid_int_bits(t.size())) return err(AbiError::bad_type);
            if (t.size() < 256 && (w >> t.size())) return err(AbiError::dirty_bits);
            return AbiValue::of_uint(w);
        case AbiKind::signed_int:
            if (!valid_int_bits(t.size())) return err(AbiError::bad_type);
            if (signextend(uint256{t.size() / 8 - 1}, w) != w) return err(AbiError::dirty_bits);
            return AbiValue::of_uint(w);
        case AbiKind::address:
            if (w >> 160) return err(AbiError::dirty_bits);
            return AbiValue::of_address(Address::from_view(bytes_view{p + 12, 20}));
        case AbiKind::boolean:
            if (w > uint256{1}) return err(AbiError::dirty_bits);
            return AbiValue::of_bool(w == uint256{1});
        case AbiKind::fixed_bytes: {
            if (t.size() < 1 || t.size() > 32) return err(AbiError::bad_type);
            for (size_t i = t.size(); i < kWord; ++i)
                if (p[i] != 0) return err(AbiError::dirty_bits);
            return AbiValue::of_bytes(bytes_view{p, t.size()});
        }
        default:
            return err(AbiError::bad_type);
    }
}

class Decoder {
public:
    Decoder(bytes_view data, uint64_t budget) : data_(data), budget_(budget) {}

    template <class Seq>
    Result<AbiValue::List, AbiError> sequence(const Seq& seq, size_t start) {
        const uint64_t heads = head_total(seq);
        if (start > data_.size() || heads > data_.size() - start) return err(AbiError::truncated);
        AbiValue::List items;
        items.reserve(seq.size());  // bounded: every head is at least 32 bytes of the data
        size_t pos = start;
        for (size_t i = 0; i < seq.size(); ++i) {
            const AbiType& t = seq.type(i);
            Result<AbiValue, AbiError> v = err(AbiError::bad_type);
            if (t.is_dynamic()) {
                const auto target = follow_offset(start, pos);
                if (!target) return err(target.error());
                v = tail(t, *target);
            } else {
                v = static_value(t, pos);
            }
            if (!v) return err(v.error());
            items.push_back(std::move(*v));
            pos += t.head_size();
        }
        return items;
    }

private:
    Status charge(uint64_t n) {
        if (n > budget_) return err(AbiError::too_large);
        budget_ -= n;
        return ok();
    }

    /// The word at pos as a size, or nullopt when it does not fit in 64 bits.
    std::optional<uint64_t> size_word(size_t pos) const {
        const uint256 w = load_be32(data_.data() + pos);
        if (!w.fits64()) return std::nullopt;
        return w.low64();
    }

    /// The absolute position an offset word at `pos` points to, relative to `start`.
    Result<size_t, AbiError> follow_offset(size_t start, size_t pos) const {
        const auto off = size_word(pos);
        if (!off || *off % kWord != 0 || *off > data_.size() - start) return err(AbiError::bad_offset);
        const size_t target = start + static_cast<size_t>(*off);
        // Every dynamic value starts with at least one word (a length, or the first head).
        if (data_.size() - target < kWord) return err(AbiError::bad_offset);
        return target;
    }

    /// A static value whose encoding starts at pos (the caller checked that it fits).
    Result<AbiValue, AbiError> static_value(const AbiType& t, size_t pos) {
        switch (t.kind()) {
            case AbiKind::fixed_array: {
                const uint64_t step = t.element().head_size();
                if (step < kWord) return err(AbiError::bad_type);  // an empty tuple: not an ABI type
                if (t.head_size() > data_.size() - pos) return err(AbiError::truncated);
                AbiValue::List items;
                items.reserve(t.length());  // bounded by the check above: length * 32 <= data size
                for (uint64_t i = 0; i < t.length(); ++i) {
                    auto v = static_value(t.element(), pos + i * step);
                    if (!v) return v;
                    items.push_back(std::move(*v));
                }
                return AbiValue::of_list(std::move(items));
            }
            case AbiKind::tuple: {
                if (t.head_size() > data_.size() - pos) return err(AbiError::truncated);
                AbiValue::List items;
                items.reserve(t.components().size());
                for (const auto& c : t.components()) {
                    auto v = static_value(c.type, pos);
                    if (!v) return v;
                    items.push_back(std::move(*v));
                    pos += c.type.head_size();
                }
                return AbiValue::of_list(std::move(items));
            }
            default: {
                if (kWord > data_.size() - pos) return err(AbiError::truncated);
                if (auto s = charge(kWord); !s) return err(s.error());
                return decode_elementary(t, data_.data() + pos);
            }
        }
    }

    /// A dynamic value whose encoding starts at `at` (at + 32 <= size, checked by follow_offset).
    Result<AbiValue, AbiError> tail(const AbiType& t, size_t at) {
        switch (t.kind()) {
            case AbiKind::bytes:
            case AbiKind::string: {
                const auto len = size_word(at);
                const size_t avail = data_.size() - at - kWord;
                if (!len || *len > avail) return err(AbiError::length_too_large);
                if (auto s = charge(*len + kWord); !s) return err(s.error());
                const bytes_view content{data_.data() + at + kWord, static_cast<size_t>(*len)};
                if (t.kind() == AbiKind::bytes) return AbiValue::of_bytes(content);
                return AbiValue::of_string(std::string_view{reinterpret_cast<const char*>(content.data()), content.size()});
            }
            case AbiKind::dynamic_array: {
                const auto len = size_word(at);
                const uint64_t step = t.element().head_size();
                if (step < kWord) return err(AbiError::bad_type);  // an empty tuple: not an ABI type
                const size_t avail = data_.size() - at - kWord;
                if (!len || *len > avail / step) return err(AbiError::length_too_large);
                if (auto s = charge(kWord); !s) return err(s.error());
                auto items = sequence(RepeatSeq{&t.element(), static_cast<size_t>(*len)}, at + kWord);
                if (!items) return err(items.error());
                return AbiValue::of_list(std::move(*items));
            }
            case AbiKind::fixed_array: {
                auto items = sequence(RepeatSeq{&t.element(), static_cast<size_t>(t.length())}, at);
                if (!items) return err(items.error());
                return AbiValue::of_list(std::move(*items));
            }
            case AbiKind::tuple: {
                auto items = sequence(ParamSeq{t.components()}, at);
                if (!items) return err(items.error());
                return AbiValue::of_list(std::move(*items));
            }
            default:
                return err(AbiError::bad_type);
        }
    }

    bytes_view data_;
    uint64_t budget_;
};

template <class Seq>
Result<std::vector<AbiValue>, AbiError> decode_top(const Seq& seq, bytes_view data, const AbiDecodeOptions& options) {
    if (too_deep(seq)) return err(AbiError::type_too_deep);
    uint64_t budget = 0;
    if (__builtin_mul_overflow(static_cast<uint64_t>(data.size()), uint64_t{options.max_expansion}, &budget))
        budget = UINT64_MAX;
    budget = budget > UINT64_MAX - 4096 ? UINT64_MAX : budget + 4096;
    Decoder d(data, budget);
    auto items = d.sequence(seq, 0);
    if (!items) return err(items.error());
    if (options.canonical) {
        bytes again;
        if (auto s = encode_sequence(seq, *items, again); !s || again != data) return err(AbiError::non_canonical);
    }
    return std::move(*items);
}

}  // namespace

Result<bytes, AbiError> abi_encode(std::span<const AbiType> types, std::span<const AbiValue> values) {
    return encode_top(ListSeq{types}, values);
}

Result<bytes, AbiError> abi_encode(std::span<const AbiParam> params, std::span<const AbiValue> values) {
    return encode_top(ParamSeq{params}, values);
}

Result<std::vector<AbiValue>, AbiError> abi_decode(std::span<const AbiType> types, bytes_view data,
                                                   const AbiDecodeOptions& options) {
    return decode_top(ListSeq{types}, data, options);
}

Result<std::vector<AbiValue>, AbiError> abi_decode(std::span<const AbiParam> params, bytes_view data,
                                                   const AbiDecodeOptions& options) {
    return decode_top(ParamSeq{params}, data, options);
}

Result<Hash, AbiError> abi_encode_word(const AbiType& type, const AbiValue& value) {
    if (type.is_dynamic() || type.kind() == AbiKind::fixed_array || type.kind() == AbiKind::tuple)
        return err(AbiError::value_mismatch);
    Hash h;
    if (auto s = encode_elementary(type, value, h.data()); !s) return err(s.error());
    return h;
}

Result<AbiValue, AbiError> abi_decode_word(const AbiType& type, const Hash& word) {
    return decode_elementary(type, word.data());
}

}  // namespace swarm::vm
