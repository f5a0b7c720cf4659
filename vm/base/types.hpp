#pragma once
/// Fixed-size Ethereum values: Address (20 bytes) and Hash (32 bytes), stored big-endian as on the wire.

#include <array>
#include <compare>
#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "vm/base/bytes.hpp"

namespace swarm {

template <size_t N>
struct FixedBytes {
    std::array<uint8_t, N> bytes{};

    static constexpr size_t size() noexcept { return N; }
    uint8_t* data() noexcept { return bytes.data(); }
    const uint8_t* data() const noexcept { return bytes.data(); }
    bytes_view view() const noexcept { return {bytes.data(), N}; }
    operator bytes_view() const noexcept { return view(); }
    bool is_zero() const noexcept {
        for (auto b : bytes)
            if (b != 0) return false;
        return true;
    }
    friend constexpr bool operator==(const FixedBytes&, const FixedBytes&) = default;
    friend constexpr auto operator<=>(const FixedBytes&, const FixedBytes&) = default;

    /// Copies `b` right-aligned (left-padded with zeros); excess leading bytes of `b` are dropped.
    static FixedBytes from_view(bytes_view b) noexcept {
        FixedBytes r;
        if (b.size() >= N)
            std::memcpy(r.bytes.data(), b.data() + (b.size() - N), N);
        else
            std::memcpy(r.bytes.data() + (N - b.size()), b.data(), b.size());
        return r;
    }
    /// Parses exactly N bytes of hex (0x optional). Returns nullopt on any other length or bad digit.
    static std::optional<FixedBytes> from_hex(std::string_view hex) noexcept {
        auto b = swarm::from_hex(hex);
        if (!b || b->size() != N) return std::nullopt;
        return from_view(*b);
    }
    std::string hex() const { return to_hex_0x(view()); }
};

struct Address : FixedBytes<20> {
    using FixedBytes<20>::FixedBytes;
    Address() = default;
    Address(const FixedBytes<20>& b) : FixedBytes<20>(b) {}
    static std::optional<Address> from_hex(std::string_view hex) noexcept {
        auto r = FixedBytes<20>::from_hex(hex);
        if (!r) return std::nullopt;
        return Address{*r};
    }
    static Address from_view(bytes_view b) noexcept { return Address{FixedBytes<20>::from_view(b)}; }
};

struct Hash : FixedBytes<32> {
    using FixedBytes<32>::FixedBytes;
    Hash() = default;
    Hash(const FixedBytes<32>& b) : FixedBytes<32>(b) {}
    static std::optional<Hash> from_hex(std::string_view hex) noexcept {
        auto r = FixedBytes<32>::from_hex(hex);
        if (!r) return std::nullopt;
        return Hash{*r};
    }
    static Hash from_view(bytes_view b) noexcept { return Hash{FixedBytes<32>::from_view(b)}; }
};

/// Hash functor for unordered containers keyed by Address/Hash (lookups only; never iterate an
/// unordered container where the order could reach consensus).
struct FixedBytesHasher {
    template <size_t N>
    size_t operator()(const FixedBytes<N>& b) const noexcept {
        uint64_t h = 0;
        std::memcpy(&h, b.bytes.data() + (N - 8), 8);
        return static_cast<size_t>(h ^ (h >> 29));
    }
};

}  // namespace swarm
