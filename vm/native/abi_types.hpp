#pragma once
/// The Solidity ABI for C++ types: how a handler's parameters and results map to ABI types, and the strict
/// decoder/encoder that native contracts use for calldata, return data, events and revert payloads.
///
/// C++ type            ABI type
/// uint256             uint256
/// Int256              int256 (two's complement bits)
/// uint8_t..uint64_t   uint8..uint64
/// int8_t..int64_t     int8..int64
/// bool                bool
/// Address             address
/// Hash                bytes32
/// FixedBytes<N>       bytesN (1 <= N <= 32)
/// std::string         string
/// bytes               bytes
/// std::vector<T>      T[]
/// std::array<T, N>    T[N]
/// std::tuple<T...>    (T...)   (a Solidity struct)
///
/// Decoding is as strict as solc's ABI coder v2: a value whose unused bits are not clean (an address with
/// non-zero high bytes, a bool other than 0/1, a uint8 above 255, an int8 that is not sign-extended, a bytes4
/// with non-zero low bytes), an offset or length that points outside the data, or data that ends early is
/// rejected; trailing data after the encoding is ignored. Every function here is pure and thread-safe.

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "vm/abi/signature.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::vm::native {

/// A signed 256-bit integer (Solidity int256) held as its two's-complement bits. Ordering is signed.
struct Int256 {
    uint256 bits;

    static constexpr Int256 from_int64(int64_t v) noexcept {
        return {v < 0 ? -uint256{static_cast<uint64_t>(-(v + 1)) + 1} : uint256{static_cast<uint64_t>(v)}};
    }
    constexpr bool is_negative() const noexcept { return swarm::is_negative(bits); }
    friend constexpr bool operator==(const Int256& a, const Int256& b) noexcept { return a.bits == b.bits; }
    friend constexpr std::strong_ordering operator<=>(const Int256& a, const Int256& b) noexcept {
        if (a.bits == b.bits) return std::strong_ordering::equal;
        return slt(a.bits, b.bits) ? std::strong_ordering::less : std::strong_ordering::greater;
    }
};

/// Reads ABI data with bounds checks and a budget of 32-byte words, so that a crafted encoding whose offsets
/// alias one another cannot make the decoder do (or allocate) more work than the caller pays for.
class AbiReader {
  public:
    /// `max_words` caps the number of words the decoder may touch (each element read counts once).
    explicit AbiReader(bytes_view data, uint64_t max_words = UINT64_MAX) noexcept
        : data_(data), max_words_(max_words) {}

    bytes_view data() const noexcept { return data_; }
    /// Words touched so far (the decoder's work, for gas).
    uint64_t words_read() const noexcept { return words_; }
    /// True when decoding stopped because the word budget ran out (rather than on malformed data).
    bool budget_exhausted() const noexcept { return budget_exhausted_; }

    /// Reads the 32-byte word at `pos`. Returns false when it does not fit or the budget is spent.
    bool word(size_t pos, uint256& out) noexcept {
        if (!fits(pos, 32) || !spend(1)) return false;
        out = load_be32(data_.data() + pos);
        return true;
    }
    /// Reads a word that must be a position or length (below 2^32 so sums of them never overflow size_t).
    bool small_word(size_t pos, size_t& out) noexcept {
        uint256 w;
        if (!word(pos, w)) return false;
        if (!w.fits64() || w.w[0] > 0xffffffffull) return false;
        out = static_cast<size_t>(w.w[0]);
        return true;
    }
    /// True when [pos, pos + n) lies inside the data.
    bool fits(size_t pos, size_t n) const noexcept { return pos <= data_.size() && data_.size() - pos >= n; }
    /// Charges `n` words of work. Returns false (and records it) when the budget is exceeded.
    bool spend(uint64_t n) noexcept {
        if (max_words_ - words_ < n) {
            budget_exhausted_ = true;
            return false;
        }
        words_ += n;
        return true;
    }

  private:
    bytes_view data_;
    uint64_t max_words_;
    uint64_t words_ = 0;
    bool budget_exhausted_ = false;
};

namespace abi_detail {

inline void put_word(bytes& out, const uint256& v) {
    uint8_t buf[32];
    store_be(buf, v);
    out.append(buf, 32);
}

inline void put_padded(bytes& out, bytes_view data) {
    out.append(data);
    const size_t pad = (32 - data.size() % 32) % 32;
    out.append(pad, 0);
}

template <class T>
struct Unsupported : std::false_type {};

}  // namespace abi_detail

/// ABI traits of a C++ type: the static, typed counterpart of vm/abi's run-time AbiType and AbiValue, so
/// that a handler's arguments decode straight into C++ values. Each specialisation provides:
///   static std::string name();                      canonical ABI type ("uint256", "address[]", "(bool,bytes)")
///   static constexpr bool kDynamic;                 true for types encoded out of line (string, bytes, T[], ...)
///   static constexpr size_t kHeadSize;              bytes taken in the enclosing tuple's head (32 when dynamic)
///   static void encode(bytes& out, const T&);       the value's own encoding (for dynamic types, the tail)
///   static bool decode(AbiReader&, size_t pos, T&); decodes the encoding that starts at pos; false if malformed
///   static void encode_in_place(bytes&, const T&);  the indexed-event form (padded contents, no lengths/offsets)
template <class T, class Enable = void>
struct AbiTraits {
    static_assert(abi_detail::Unsupported<T>::value, "this C++ type has no Solidity ABI mapping");
};

template <>
struct AbiTraits<uint256> {
    static std::string name() { return "uint256"; }
    static constexpr bool kDynamic = false;
    static constexpr size_t kHeadSize = 32;
    static void encode(bytes& out, const uint256& v) { abi_detail::put_word(out, v); }
    static bool decode(AbiReader& r, size_t pos, uint256& v) noexcept { return r.word(pos, v); }
    static void encode_in_place(bytes& out, const uint256& v) { encode(out, v); }
};

template <>
struct AbiTraits<Int256> {
    static std::string name() { return "int256"; }
    static constexpr bool kDynamic = false;
    static constexpr size_t kHeadSize = 32;
    static void encode(bytes& out, const Int256& v) { abi_detail::put_word(out, v.bits); }
    static bool decode(AbiReader& r, size_t pos, Int256& v) noexcept { return r.word(pos, v.bits); }
    static void encode_in_place(bytes& out, const Int256& v) { encode(out, v); }
};

template <>
struct AbiTraits<bool> {
    static std::string name() { return "bool"; }
    static constexpr bool kDynamic = false;
    static constexpr size_t kHeadSize = 32;
    static void encode(bytes& out, bool v) { abi_detail::put_word(out, uint256{v ? 1u : 0u}); }
    static bool decode(AbiReader& r, size_t pos, bool& v) noexcept {
        uint256 w;
        if (!r.word(pos, w) || w > uint256{1}) return false;
        v = static_cast<bool>(w);
        return true;
    }
    static void encode_in_place(bytes& out, bool v) { encode(out, v); }
};

/// Unsigned and signed C++ integers of 8 to 64 bits: uintN / intN with the matching width.
template <class T>
struct AbiTraits<T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool> && (sizeof(T) <= 8)>> {
    static constexpr unsigned kBits = sizeof(T) * 8;
    static std::string name() { return (std::is_signed_v<T> ? "int" : "uint") + std::to_string(kBits); }
    static constexpr bool kDynamic = false;
    static constexpr size_t kHeadSize = 32;
    static uint256 to_word(T v) noexcept {
        if constexpr (std::is_signed_v<T>)
            return Int256::from_int64(static_cast<int64_t>(v)).bits;
        else
            return uint256{static_cast<uint64_t>(v)};
    }
    static void encode(bytes& out, T v) { abi_detail::put_word(out, to_word(v)); }
    static bool decode(AbiReader& r, size_t pos, T& v) noexcept {
        uint256 w;
        if (!r.word(pos, w)) return false;
        if constexpr (std::is_signed_v<T>) {
            // Clean iff sign-extending from bit kBits-1 leaves it unchanged.
            if (signextend(uint256{kBits / 8 - 1}, w) != w) return false;
        } else {
            if (kBits < 256 && (w >> kBits)) return false;
        }
        v = static_cast<T>(w.w[0]);
        return true;
    }
    static void encode_in_place(bytes& out, T v) { encode(out, v); }
};

template <>
struct AbiTraits<Address> {
    static std::string name() { return "address"; }
    static constexpr bool kDynamic = false;
    static constexpr size_t kHeadSize = 32;
    static void encode(bytes& out, const Address& a) {
        out.append(12, 0);
        out.append(a.view());
    }
    static bool decode(AbiReader& r, size_t pos, Address& a) noexcept {
        uint256 w;
        if (!r.word(pos, w) || (w >> 160)) return false;
        a = Address::from_view(r.data().substr(pos + 12, 20));
        return true;
    }
    static void encode_in_place(bytes& out, const Address& a) { encode(out, a); }
};

template <size_t N>
struct FixedBytesAbi {
    static_assert(N >= 1 && N <= 32);
    static std::string name() { return "bytes" + std::to_string(N); }
    static constexpr bool kDynamic = false;
    static constexpr size_t kHeadSize = 32;
    static void encode(bytes& out, const FixedBytes<N>& b) {
        out.append(b.view());
        out.append(32 - N, 0);
    }
    template <class B>
    static bool decode(AbiReader& r, size_t pos, B& b) noexcept {
        uint256 w;
        if (!r.word(pos, w)) return false;
        if (N < 32 && (w << (8 * N))) return false;  // bytesN is left-aligned; the rest must be zero
        std::memcpy(b.bytes.data(), r.data().data() + pos, N);
        return true;
    }
    static void encode_in_place(bytes& out, const FixedBytes<N>& b) { encode(out, b); }
};

template <>
struct AbiTraits<Hash> : FixedBytesAbi<32> {};
template <size_t N>
struct AbiTraits<FixedBytes<N>> : FixedBytesAbi<N> {};

template <>
struct AbiTraits<bytes> {
    static std::string name() { return "bytes"; }
    static constexpr bool kDynamic = true;
    static constexpr size_t kHeadSize = 32;
    static void encode(bytes& out, const bytes& b) {
        abi_detail::put_word(out, uint256{b.size()});
        abi_detail::put_padded(out, b);
    }
    static bool decode(AbiReader& r, size_t pos, bytes& b) noexcept {
        size_t len = 0;
        if (!r.small_word(pos, len) || !r.fits(pos + 32, len) || !r.spend((len + 31) / 32)) return false;
        b.assign(r.data().substr(pos + 32, len));
        return true;
    }
    static void encode_in_place(bytes& out, const bytes& b) { abi_detail::put_padded(out, b); }
};

template <>
struct AbiTraits<std::string> {
    static std::string name() { return "string"; }
    static constexpr bool kDynamic = true;
    static constexpr size_t kHeadSize = 32;
    static void encode(bytes& out, const std::string& s) {
        abi_detail::put_word(out, uint256{s.size()});
        abi_detail::put_padded(out, as_bytes(s));
    }
    static bool decode(AbiReader& r, size_t pos, std::string& s) noexcept {
        size_t len = 0;
        if (!r.small_word(pos, len) || !r.fits(pos + 32, len) || !r.spend((len + 31) / 32)) return false;
        const bytes_view v = r.data().substr(pos + 32, len);
        s.assign(reinterpret_cast<const char*>(v.data()), v.size());
        return true;
    }
    static void encode_in_place(bytes& out, const std::string& s) { abi_detail::put_padded(out, as_bytes(s)); }
};

/// Encodes values as one ABI tuple (heads, then tails of the dynamic members).
template <class... Ts>
void abi_encode_into(bytes& out, const Ts&... values) {
    constexpr size_t head_size = (size_t{0} + ... + AbiTraits<Ts>::kHeadSize);
    const size_t start = out.size();
    out.reserve(start + head_size);
    bytes tail;
    auto one = [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (AbiTraits<T>::kDynamic) {
            abi_detail::put_word(out, uint256{head_size + tail.size()});
            AbiTraits<T>::encode(tail, v);
        } else {
            AbiTraits<T>::encode(out, v);
        }
    };
    (one(values), ...);
    (void)one;
    out.append(tail);
}

/// The ABI encoding of the tuple (values...).
template <class... Ts>
bytes abi_encode(const Ts&... values) {
    bytes out;
    abi_encode_into(out, values...);
    return out;
}

namespace abi_detail {

/// Decodes one member of a tuple whose head starts at `base`, at head position `head`.
template <class T>
bool decode_member(AbiReader& r, size_t base, size_t head, T& out) noexcept {
    if constexpr (AbiTraits<T>::kDynamic) {
        size_t offset = 0;
        if (!r.small_word(head, offset)) return false;
        return AbiTraits<T>::decode(r, base + offset, out);
    } else {
        return AbiTraits<T>::decode(r, head, out);
    }
}

template <class Tuple, size_t... I>
bool decode_tuple_impl(AbiReader& r, size_t base, Tuple& t, std::index_sequence<I...>) noexcept {
    size_t head = base;
    bool ok = true;
    auto one = [&](auto& v) {
        using T = std::decay_t<decltype(v)>;
        if (ok) ok = decode_member(r, base, head, v);
        head += AbiTraits<T>::kHeadSize;
    };
    (one(std::get<I>(t)), ...);
    (void)one;
    return ok;
}

}  // namespace abi_detail

/// Decodes the tuple that starts at `base` into `out`. Returns false on malformed data or a spent budget
/// (tell them apart with r.budget_exhausted()).
template <class... Ts>
bool abi_decode_tuple(AbiReader& r, size_t base, std::tuple<Ts...>& out) noexcept {
    return abi_detail::decode_tuple_impl(r, base, out, std::index_sequence_for<Ts...>{});
}

template <class... Ts>
struct AbiTraits<std::tuple<Ts...>> {
    static std::string name() {
        std::string s = "(";
        bool first = true;
        ((s += (first ? "" : ","), s += AbiTraits<Ts>::name(), first = false), ...);
        return s + ")";
    }
    static constexpr bool kDynamic = (false || ... || AbiTraits<Ts>::kDynamic);
    static constexpr size_t kHeadSize = kDynamic ? 32 : (size_t{0} + ... + AbiTraits<Ts>::kHeadSize);
    static void encode(bytes& out, const std::tuple<Ts...>& t) {
        std::apply([&](const auto&... v) { abi_encode_into(out, v...); }, t);
    }
    static bool decode(AbiReader& r, size_t pos, std::tuple<Ts...>& t) noexcept { return abi_decode_tuple(r, pos, t); }
    static void encode_in_place(bytes& out, const std::tuple<Ts...>& t) {
        std::apply([&](const auto&... v) { (AbiTraits<std::decay_t<decltype(v)>>::encode_in_place(out, v), ...); }, t);
    }
};

namespace abi_detail {

/// Encodes n elements of T as a tuple (the body of T[] after its length, and of T[N]).
template <class T, class It>
void encode_elements(bytes& out, It first, size_t n) {
    const size_t head_size = n * AbiTraits<T>::kHeadSize;
    bytes tail;
    for (size_t i = 0; i < n; ++i, ++first) {
        if constexpr (AbiTraits<T>::kDynamic) {
            put_word(out, uint256{head_size + tail.size()});
            AbiTraits<T>::encode(tail, *first);
        } else {
            AbiTraits<T>::encode(out, *first);
        }
    }
    out.append(tail);
}

template <class T, class It>
bool decode_elements(AbiReader& r, size_t base, size_t n, It first) noexcept {
    for (size_t i = 0; i < n; ++i, ++first)
        if (!decode_member(r, base, base + i * AbiTraits<T>::kHeadSize, *first)) return false;
    return true;
}

}  // namespace abi_detail

template <class T>
struct AbiTraits<std::vector<T>> {
    static std::string name() { return AbiTraits<T>::name() + "[]"; }
    static constexpr bool kDynamic = true;
    static constexpr size_t kHeadSize = 32;
    static void encode(bytes& out, const std::vector<T>& v) {
        abi_detail::put_word(out, uint256{v.size()});
        abi_detail::encode_elements<T>(out, v.begin(), v.size());
    }
    static bool decode(AbiReader& r, size_t pos, std::vector<T>& v) noexcept {
        size_t len = 0;
        if (!r.small_word(pos, len)) return false;
        const size_t base = pos + 32;
        // Every element takes at least kHeadSize bytes of the data, which bounds the allocation.
        if (!r.fits(base, 0) || len > (r.data().size() - base) / AbiTraits<T>::kHeadSize) return false;
        v.assign(len, T{});
        return abi_detail::decode_elements<T>(r, base, len, v.begin());
    }
    static void encode_in_place(bytes& out, const std::vector<T>& v) {
        for (const auto& e : v) AbiTraits<T>::encode_in_place(out, e);
    }
};

template <class T, size_t N>
struct AbiTraits<std::array<T, N>> {
    static std::string name() { return AbiTraits<T>::name() + "[" + std::to_string(N) + "]"; }
    static constexpr bool kDynamic = N > 0 && AbiTraits<T>::kDynamic;
    static constexpr size_t kHeadSize = kDynamic ? 32 : N * AbiTraits<T>::kHeadSize;
    static void encode(bytes& out, const std::array<T, N>& v) { abi_detail::encode_elements<T>(out, v.begin(), N); }
    static bool decode(AbiReader& r, size_t pos, std::array<T, N>& v) noexcept {
        return abi_detail::decode_elements<T>(r, pos, N, v.begin());
    }
    static void encode_in_place(bytes& out, const std::array<T, N>& v) {
        for (const auto& e : v) AbiTraits<T>::encode_in_place(out, e);
    }
};

/// The canonical ABI type names of a parameter pack, in order.
template <class... Ts>
std::vector<std::string> abi_type_names() {
    return {AbiTraits<Ts>::name()...};
}

/// `selector ‖ abi_encode(args...)`: calldata for a call to `canonical_signature` (hashed as given, so it
/// must be canonical: "transfer(address,uint256)").
template <class... Ts>
bytes abi_encode_call(std::string_view canonical_signature, const Ts&... args) {
    const Selector sel = selector(canonical_signature);
    bytes out(sel.begin(), sel.end());
    abi_encode_into(out, args...);
    return out;
}

/// Decodes an ABI-encoded tuple of Ts from `data` into `out` (whole data, base 0). Returns false if malformed.
template <class... Ts>
bool abi_decode(bytes_view data, std::tuple<Ts...>& out) noexcept {
    AbiReader r(data);
    return abi_decode_tuple(r, 0, out);
}

}  // namespace swarm::vm::native
