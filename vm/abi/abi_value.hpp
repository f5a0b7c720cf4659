#pragma once
/// AbiValue: a value of some AbiType, as the codec encodes and decodes it. The type gives the meaning; the
/// value holds one of six forms:
///   word     uintN and intN (an intN as its two's complement in 256 bits)
///   boolean  bool
///   address  address
///   bytes    bytesN (exactly N bytes) and bytes
///   string   string
///   list     T[k], T[] and tuples (the elements, or the components in order)

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::vm {

/// A copyable value type; thread-safe for concurrent reads.
class AbiValue {
public:
    using List = std::vector<AbiValue>;

    /// uint256 zero.
    AbiValue() = default;

    /// An unsigned integer (uintN), or an intN given as its 256-bit two's complement.
    static AbiValue of_uint(const uint256& v) { return AbiValue{Storage{std::in_place_index<0>, v}}; }
    /// A signed integer (intN), sign-extended to 256 bits.
    static AbiValue of_int(int64_t v) {
        const uint256 m{static_cast<uint64_t>(v)};
        return of_uint(v < 0 ? uint256{m.w[0], ~0ull, ~0ull, ~0ull} : m);
    }
    static AbiValue of_bool(bool v) { return AbiValue{Storage{std::in_place_index<1>, v}}; }
    static AbiValue of_address(const Address& v) { return AbiValue{Storage{std::in_place_index<2>, v}}; }
    /// bytes, or bytesN when the type says so (the encoder then requires exactly N bytes).
    static AbiValue of_bytes(bytes_view v) { return AbiValue{Storage{std::in_place_index<3>, swarm::bytes(v)}}; }
    static AbiValue of_string(std::string_view v) {
        return AbiValue{Storage{std::in_place_index<4>, std::string(v)}};
    }
    /// The elements of an array or the components of a tuple.
    static AbiValue of_list(List items) { return AbiValue{Storage{std::in_place_index<5>, std::move(items)}}; }

    /// The held form, or nullptr when the value holds another one.
    const uint256* word() const noexcept { return std::get_if<0>(&v_); }
    const bool* boolean() const noexcept { return std::get_if<1>(&v_); }
    const Address* address() const noexcept { return std::get_if<2>(&v_); }
    const swarm::bytes* bytes() const noexcept { return std::get_if<3>(&v_); }
    const std::string* string() const noexcept { return std::get_if<4>(&v_); }
    const List* list() const noexcept { return std::get_if<5>(&v_); }

    friend bool operator==(const AbiValue&, const AbiValue&) = default;

private:
    using Storage = std::variant<uint256, bool, Address, swarm::bytes, std::string, List>;
    explicit AbiValue(Storage v) : v_(std::move(v)) {}

    Storage v_;
};

}  // namespace swarm::vm
