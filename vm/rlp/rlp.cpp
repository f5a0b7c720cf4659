#include "vm/rlp/rlp.hpp"

#include <cassert>
#include <cstring>

namespace swarm::rlp {

namespace {

// Yellow Paper appendix B: offsets of the four header ranges.
constexpr uint8_t kShortString = 0x80;  // 0x80..0xb7: string of 0..55 bytes
constexpr uint8_t kLongString = 0xb7;   // 0xb8..0xbf: 1..8 length bytes follow
constexpr uint8_t kShortList = 0xc0;    // 0xc0..0xf7: list payload of 0..55 bytes
constexpr uint8_t kLongList = 0xf7;     // 0xf8..0xff: 1..8 length bytes follow
constexpr size_t kShortLimit = 56;

/// Number of bytes of `v` without leading zeros (0 for 0).
unsigned be_size(uint64_t v) noexcept {
    unsigned n = 0;
    while (v != 0) {
        ++n;
        v >>= 8;
    }
    return n;
}

/// Writes a header (short or long form) for a payload of `size` bytes into `buf`; returns its length.
size_t make_header(uint8_t buf[9], uint8_t short_base, uint8_t long_base, size_t size) noexcept {
    if (size < kShortLimit) {
        buf[0] = static_cast<uint8_t>(short_base + size);
        return 1;
    }
    const unsigned n = be_size(size);
    buf[0] = static_cast<uint8_t>(long_base + n);
    for (unsigned i = 0; i < n; ++i) buf[1 + i] = static_cast<uint8_t>(uint64_t{size} >> (8 * (n - 1 - i)));
    return 1 + n;
}

/// Decodes the header at the front of `in`. `nested` says whether `in` is the rest of a list payload, in
/// which case an item running past its end lies about its length (kOversizedLength) rather than being cut
/// off (kTruncated).
Result<Item, RlpError> decode_front(bytes_view in, bool nested) noexcept {
    const RlpError past_end = nested ? RlpError::kOversizedLength : RlpError::kTruncated;
    if (in.empty()) return fail(RlpError::kTruncated);
    const uint8_t b = in[0];
    if (b < kShortString) return Item{false, in.substr(0, 1), in.substr(0, 1)};

    const bool is_list = b >= kShortList;
    const uint8_t short_base = is_list ? kShortList : kShortString;
    const uint8_t long_base = is_list ? kLongList : kLongString;
    size_t header = 1;
    uint64_t size = 0;
    if (b <= long_base) {
        size = b - short_base;
    } else {
        const size_t length_bytes = b - long_base;  // 1..8
        if (in.size() - 1 < length_bytes) return fail(past_end);
        if (in[1] == 0) return fail(RlpError::kLeadingZeroLength);
        for (size_t i = 0; i < length_bytes; ++i) size = (size << 8) | in[1 + i];
        if (size < kShortLimit) return fail(RlpError::kNonCanonicalLongForm);
        header += length_bytes;
    }
    if (size > in.size() - header) return fail(past_end);
    const bytes_view payload = in.substr(header, static_cast<size_t>(size));
    // A lone byte below 0x80 is its own encoding; 0x81 xx with xx < 0x80 is a second spelling.
    if (!is_list && size == 1 && payload[0] < kShortString) return fail(RlpError::kNonCanonicalSingleByte);
    return Item{is_list, payload, in.substr(0, header + static_cast<size_t>(size))};
}

/// Checks every item of a list payload, recursing into lists; `depth` is the payload's own nesting level.
Result<void, RlpError> validate_payload(bytes_view payload, size_t depth, size_t max_depth) noexcept {
    while (!payload.empty()) {
        auto item = decode_front(payload, true);
        if (!item) return fail(item.error());
        payload.remove_prefix(item->encoded.size());
        if (item->is_list) {
            if (depth + 1 > max_depth) return fail(RlpError::kTooDeep);
            if (auto r = validate_payload(item->payload, depth + 1, max_depth); !r) return r;
        }
    }
    return {};
}

}  // namespace

std::string_view to_string(RlpError e) noexcept {
    switch (e) {
        case RlpError::kTruncated:
            return "rlp: input truncated";
        case RlpError::kOversizedLength:
            return "rlp: item length exceeds its enclosing list";
        case RlpError::kNonCanonicalSingleByte:
            return "rlp: single byte below 0x80 must encode itself";
        case RlpError::kLeadingZeroLength:
            return "rlp: leading zero in length";
        case RlpError::kNonCanonicalLongForm:
            return "rlp: long form used for a length below 56";
        case RlpError::kLeadingZeroInteger:
            return "rlp: integer with leading zero bytes";
        case RlpError::kIntegerOverflow:
            return "rlp: integer too large";
        case RlpError::kWrongSize:
            return "rlp: fixed-size string of the wrong length";
        case RlpError::kTrailingBytes:
            return "rlp: trailing bytes";
        case RlpError::kExpectedString:
            return "rlp: expected a string, found a list";
        case RlpError::kExpectedList:
            return "rlp: expected a list, found a string";
        case RlpError::kTooDeep:
            return "rlp: lists nested too deep";
        case RlpError::kEndOfList:
            return "rlp: no more elements in list";
    }
    return "rlp: unknown error";
}

// ---------------------------------------------------------------------------------------------------------
// Encoding

void append_string(bytes& out, bytes_view s) {
    if (s.size() == 1 && s[0] < kShortString) {
        out.push_back(s[0]);
        return;
    }
    uint8_t h[9];
    out.append(h, make_header(h, kShortString, kLongString, s.size()));
    out.append(s);
}

void append_uint(bytes& out, uint64_t v) {
    if (v != 0 && v < kShortString) {
        out.push_back(static_cast<uint8_t>(v));
        return;
    }
    const unsigned n = be_size(v);
    out.push_back(static_cast<uint8_t>(kShortString + n));
    for (unsigned i = 0; i < n; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * (n - 1 - i))));
}

void append_uint(bytes& out, const uint256& v) {
    if (v.fits64()) {
        append_uint(out, v.low64());
        return;
    }
    uint8_t buf[32];
    store_be(buf, v);
    const unsigned n = count_significant_bytes(v);  // > 8 here, so never a lone byte
    out.push_back(static_cast<uint8_t>(kShortString + n));
    out.append(buf + (32 - n), n);
}

void append_list_header(bytes& out, size_t payload_size) {
    uint8_t h[9];
    out.append(h, make_header(h, kShortList, kLongList, payload_size));
}

bytes encode_string(bytes_view s) {
    bytes out;
    out.reserve(s.size() + 9);
    append_string(out, s);
    return out;
}

bytes encode_uint(uint64_t v) {
    bytes out;
    append_uint(out, v);
    return out;
}

bytes encode_uint(const uint256& v) {
    bytes out;
    append_uint(out, v);
    return out;
}

bytes encode_list_payload(bytes_view payload) {
    bytes out;
    out.reserve(payload.size() + 9);
    append_list_header(out, payload.size());
    out.append(payload);
    return out;
}

Encoder& Encoder::add_string(bytes_view s) {
    append_string(out_, s);
    return *this;
}

Encoder& Encoder::add_uint(uint64_t v) {
    append_uint(out_, v);
    return *this;
}

Encoder& Encoder::add_uint(const uint256& v) {
    append_uint(out_, v);
    return *this;
}

Encoder& Encoder::add_raw(bytes_view encoded_item) {
    out_.append(encoded_item);
    return *this;
}

Encoder& Encoder::begin_list() {
    open_.push_back(out_.size());
    return *this;
}

Encoder& Encoder::end_list() {
    assert(!open_.empty() && "end_list without begin_list");
    const size_t start = open_.back();
    open_.pop_back();
    uint8_t h[9];
    const size_t n = make_header(h, kShortList, kLongList, out_.size() - start);
    // The header's size is known only now; shifting the payload is cheap next to building it.
    out_.insert(start, h, n);
    return *this;
}

bytes Encoder::finish() && {
    assert(open_.empty() && "finish with open lists");
    return std::move(out_);
}

// ---------------------------------------------------------------------------------------------------------
// Decoding

Result<Item, RlpError> decode_item(bytes_view& in) noexcept {
    auto item = decode_front(in, false);
    if (item) in.remove_prefix(item->encoded.size());
    return item;
}

Result<Item, RlpError> decode_single(bytes_view in) noexcept {
    auto item = decode_front(in, false);
    if (!item) return item;
    if (item->encoded.size() != in.size()) return fail(RlpError::kTrailingBytes);
    return item;
}

Result<Item, RlpError> validate(bytes_view in, size_t max_depth) noexcept {
    auto item = decode_single(in);
    if (!item) return item;
    if (item->is_list) {
        if (max_depth < 1) return fail(RlpError::kTooDeep);
        if (auto r = validate_payload(item->payload, 1, max_depth); !r) return fail(r.error());
    }
    return item;
}

Result<uint64_t, RlpError> parse_uint64(bytes_view payload) noexcept {
    if (payload.empty()) return uint64_t{0};
    if (payload[0] == 0) return fail(RlpError::kLeadingZeroInteger);
    if (payload.size() > 8) return fail(RlpError::kIntegerOverflow);
    uint64_t v = 0;
    for (const uint8_t b : payload) v = (v << 8) | b;
    return v;
}

Result<uint256, RlpError> parse_uint256(bytes_view payload) noexcept {
    if (payload.empty()) return uint256{};
    if (payload[0] == 0) return fail(RlpError::kLeadingZeroInteger);
    if (payload.size() > 32) return fail(RlpError::kIntegerOverflow);
    return load_be(payload);
}

Result<Reader, RlpError> Reader::open_list(bytes_view in) noexcept {
    auto item = decode_single(in);
    if (!item) return fail(item.error());
    if (!item->is_list) return fail(RlpError::kExpectedList);
    return Reader(item->payload, 1);
}

Result<Item, RlpError> Reader::next() noexcept {
    if (rest_.empty()) return fail(RlpError::kEndOfList);
    auto item = decode_front(rest_, true);
    if (item) rest_.remove_prefix(item->encoded.size());
    return item;
}

Result<bytes_view, RlpError> Reader::read_string() noexcept {
    const bytes_view saved = rest_;
    auto item = next();
    if (!item) return fail(item.error());
    if (item->is_list) {
        rest_ = saved;
        return fail(RlpError::kExpectedString);
    }
    return item->payload;
}

Result<bytes_view, RlpError> Reader::read_fixed(size_t size) noexcept {
    const bytes_view saved = rest_;
    auto s = read_string();
    if (s && s->size() != size) {
        rest_ = saved;
        return fail(RlpError::kWrongSize);
    }
    return s;
}

Result<Address, RlpError> Reader::read_address() noexcept {
    auto s = read_fixed(20);
    if (!s) return fail(s.error());
    return Address::from_view(*s);
}

Result<Hash, RlpError> Reader::read_hash() noexcept {
    auto s = read_fixed(32);
    if (!s) return fail(s.error());
    return Hash::from_view(*s);
}

Result<uint64_t, RlpError> Reader::read_uint64() noexcept {
    const bytes_view saved = rest_;
    auto s = read_string();
    if (!s) return fail(s.error());
    auto v = parse_uint64(*s);
    if (!v) rest_ = saved;
    return v;
}

Result<uint256, RlpError> Reader::read_uint256() noexcept {
    const bytes_view saved = rest_;
    auto s = read_string();
    if (!s) return fail(s.error());
    auto v = parse_uint256(*s);
    if (!v) rest_ = saved;
    return v;
}

Result<Reader, RlpError> Reader::read_list() noexcept {
    const bytes_view saved = rest_;
    auto item = next();
    if (!item) return fail(item.error());
    if (!item->is_list) {
        rest_ = saved;
        return fail(RlpError::kExpectedList);
    }
    if (depth_ + 1 > kMaxDepth) {
        rest_ = saved;
        return fail(RlpError::kTooDeep);
    }
    return Reader(item->payload, depth_ + 1);
}

Result<void, RlpError> Reader::finish() const noexcept {
    if (!rest_.empty()) return fail(RlpError::kTrailingBytes);
    return {};
}

}  // namespace swarm::rlp
