#pragma once
/// Recursive Length Prefix (Yellow Paper, appendix B): strict encoding and zero-copy decoding.
///
/// The decoder accepts only canonical encodings, the same set the encoder produces: a byte below 0x80 is
/// its own encoding, lengths below 56 use the short form, long-form lengths have no leading zero bytes, and
/// integers have no leading zero bytes. Decoding never reads outside the input and never crashes; every
/// malformed input gets an RlpError. Decoded views borrow the input, which must outlive them.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::rlp {

enum class [[nodiscard]] RlpError{
    kTruncated,               ///< the input ends inside a header or a payload
    kOversizedLength,         ///< an item's length runs past the end of its enclosing list
    kNonCanonicalSingleByte,  ///< a single byte < 0x80 wrapped as 0x81 xx
    kLeadingZeroLength,       ///< a long-form length with leading zero bytes
    kNonCanonicalLongForm,    ///< the long form used for a length below 56
    kLeadingZeroInteger,      ///< an integer with leading zero bytes (zero must be the empty string 0x80)
    kIntegerOverflow,         ///< an integer wider than the requested type
    kWrongSize,               ///< a fixed-size string (address, hash) of another length
    kTrailingBytes,           ///< bytes left after the item or after a list's last expected element
    kExpectedString,          ///< found a list where a string was required
    kExpectedList,            ///< found a string where a list was required
    kTooDeep,                 ///< lists nested deeper than the decoder's cap
    kEndOfList,               ///< asked for another element of a list that has none left
};

/// A short, stable English description of the error.
std::string_view to_string(RlpError e) noexcept;

/// Lists nested deeper than this are rejected by validate() and Reader (bounds the recursion an attacker can
/// cause; real Ethereum structures nest fewer than 8 levels).
inline constexpr size_t kMaxDepth = 128;

// ---------------------------------------------------------------------------------------------------------
// Encoding

/// Appends the encoding of the byte string `s`.
void append_string(bytes& out, bytes_view s);
/// Appends the encoding of the integer `v`: big-endian without leading zeros (0 is the empty string).
void append_uint(bytes& out, uint64_t v);
void append_uint(bytes& out, const uint256& v);
/// Appends the header of a list whose payload (the concatenated encodings of its items) is `payload_size`
/// bytes long; the caller appends the payload next.
void append_list_header(bytes& out, size_t payload_size);

/// The encoding of a byte string.
bytes encode_string(bytes_view s);
/// The encoding of an integer (as append_uint).
bytes encode_uint(uint64_t v);
bytes encode_uint(const uint256& v);
/// The encoding of a list given its payload (concatenated item encodings).
bytes encode_list_payload(bytes_view payload);

/// Builds one RLP item, lists nested to any depth:
///     Encoder e; e.begin_list().add_uint(nonce).add_string(to).begin_list().end_list().end_list();
///     bytes rlp = std::move(e).finish();
/// Misuse (end_list without begin_list, finish with open lists) is a programmer error and asserts.
/// Not thread-safe per object.
class Encoder {
  public:
    Encoder() = default;

    /// Appends a byte string item. Returns *this for chaining.
    Encoder& add_string(bytes_view s);
    /// Appends an integer item (big-endian, no leading zeros; 0 is the empty string).
    Encoder& add_uint(uint64_t v);
    Encoder& add_uint(const uint256& v);
    /// Appends an already-encoded item verbatim (the caller vouches that it is one valid item).
    Encoder& add_raw(bytes_view encoded_item);
    /// Opens a list; items added until the matching end_list() are its elements.
    Encoder& begin_list();
    /// Closes the innermost open list.
    Encoder& end_list();

    /// Number of lists opened and not yet closed.
    size_t open_lists() const noexcept { return open_.size(); }
    /// The bytes written so far (complete only when open_lists() == 0).
    const bytes& data() const noexcept { return out_; }
    /// Moves the finished encoding out; asserts that every list was closed.
    bytes finish() &&;

  private:
    bytes out_;
    std::vector<size_t> open_;  // start offsets of the payloads of open lists
};

// ---------------------------------------------------------------------------------------------------------
// Decoding

/// One decoded item: `payload` is the string's bytes or the list's concatenated element encodings;
/// `encoded` is the whole item, header included. Both borrow the input.
struct Item {
    bool is_list = false;
    bytes_view payload;
    bytes_view encoded;
};

/// Decodes the item at the front of `in` and advances `in` past it. Checks the header only (the payload of
/// a list is not looked into). On error `in` is unchanged.
Result<Item, RlpError> decode_item(bytes_view& in) noexcept;

/// Decodes `in` as exactly one item (header checked, nothing after it: else kTrailingBytes).
Result<Item, RlpError> decode_single(bytes_view in) noexcept;

/// Checks that `in` is exactly one canonical item, looking into every nested list, at most `max_depth`
/// lists deep. Returns the top-level item.
Result<Item, RlpError> validate(bytes_view in, size_t max_depth = kMaxDepth) noexcept;

/// The integer value of a string payload (no leading zeros, at most 8 / 32 bytes).
Result<uint64_t, RlpError> parse_uint64(bytes_view payload) noexcept;
Result<uint256, RlpError> parse_uint256(bytes_view payload) noexcept;

/// Reads the elements of one list in order, without copying:
///     auto r = rlp::Reader::open_list(tx_bytes);       // the whole input must be one list
///     auto nonce = r->read_uint64(); auto to = r->read_string(); ...; r->finish();
/// Every read returns an error instead of reading past the list; kEndOfList when no element is left.
/// Not thread-safe per object; cheap to copy (a view and a depth).
class Reader {
  public:
    /// A reader over the elements of the list that `in` must consist of entirely.
    static Result<Reader, RlpError> open_list(bytes_view in) noexcept;
    /// A reader over a list payload already split off (e.g. Item::payload), at nesting `depth`.
    explicit Reader(bytes_view list_payload, size_t depth = 1) noexcept : rest_(list_payload), depth_(depth) {}

    /// True when every element has been read.
    bool at_end() const noexcept { return rest_.empty(); }
    /// The elements not read yet, still encoded.
    bytes_view remaining() const noexcept { return rest_; }

    /// The next element, string or list, header-checked.
    Result<Item, RlpError> next() noexcept;
    /// The next element as a string payload (kExpectedString for a list).
    Result<bytes_view, RlpError> read_string() noexcept;
    /// The next element as a string of exactly `size` bytes (kWrongSize otherwise).
    Result<bytes_view, RlpError> read_fixed(size_t size) noexcept;
    Result<Address, RlpError> read_address() noexcept;
    Result<Hash, RlpError> read_hash() noexcept;
    /// The next element as a canonical integer.
    Result<uint64_t, RlpError> read_uint64() noexcept;
    Result<uint256, RlpError> read_uint256() noexcept;
    /// The next element as a list, returned as a reader one level deeper (kTooDeep past kMaxDepth).
    Result<Reader, RlpError> read_list() noexcept;
    /// Succeeds only when every element has been read (kTrailingBytes otherwise): call it last so that
    /// extra fields are rejected.
    Result<void, RlpError> finish() const noexcept;

  private:
    bytes_view rest_;
    size_t depth_;
};

}  // namespace swarm::rlp
