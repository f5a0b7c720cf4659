#pragma once
/// Byte strings and hex. `bytes` owns, `bytes_view` borrows (the caller keeps the storage alive).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace swarm {

using bytes = std::basic_string<uint8_t>;
using bytes_view = std::basic_string_view<uint8_t>;

/// Lower-case hex of `data` without a 0x prefix.
std::string to_hex(bytes_view data);

/// Lower-case hex of `data` with a 0x prefix.
inline std::string to_hex_0x(bytes_view data) { return "0x" + to_hex(data); }

/// Decodes hex with or without a 0x prefix. Returns nullopt on an odd length or a non-hex digit.
std::optional<bytes> from_hex(std::string_view hex) noexcept;

/// The bytes of a string literal or std::string, unchanged.
inline bytes_view as_bytes(std::string_view s) noexcept {
    return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

}  // namespace swarm
