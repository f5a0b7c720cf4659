#include "vm/base/uint256.hpp"

#include <algorithm>

namespace swarm {

std::string to_string(const uint256& v) {
    if (!v) return "0";
    std::string out;
    uint256 x = v;
    // Peel 19 decimal digits at a time (10^19 fits in 64 bits).
    constexpr uint64_t kChunk = 10000000000000000000ull;
    while (x) {
        const auto [q, r] = udivrem(x, uint256{kChunk});
        uint64_t chunk = r.w[0];
        for (int i = 0; i < 19; ++i) {
            out.push_back(static_cast<char>('0' + chunk % 10));
            chunk /= 10;
            if (!q && chunk == 0) break;
        }
        x = q;
    }
    while (out.size() > 1 && out.back() == '0') out.pop_back();
    std::reverse(out.begin(), out.end());
    return out;
}

std::string to_hex_quantity(const uint256& v) {
    if (!v) return "0x0";
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string out;
    for (int i = 63; i >= 0; --i) {
        const unsigned nibble = static_cast<unsigned>((v.w[i / 16] >> ((i % 16) * 4)) & 0xf);
        if (out.empty() && nibble == 0) continue;
        out.push_back(kDigits[nibble]);
    }
    return "0x" + out;
}

std::optional<uint256> parse_uint256(std::string_view s) noexcept {
    if (s.empty()) return std::nullopt;
    uint256 r;
    if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        s.remove_prefix(2);
        if (s.size() > 64) {
            // Allow leading zeros beyond 64 digits.
            const size_t nz = s.find_first_not_of('0');
            if (nz == std::string_view::npos) return uint256{};
            s.remove_prefix(nz);
            if (s.size() > 64) return std::nullopt;
        }
        for (char c : s) {
            unsigned d;
            if (c >= '0' && c <= '9') d = static_cast<unsigned>(c - '0');
            else if (c >= 'a' && c <= 'f') d = static_cast<unsigned>(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F') d = static_cast<unsigned>(c - 'A' + 10);
            else return std::nullopt;
            r = (r << 4) | uint256{d};
        }
        return r;
    }
    for (char c : s) {
        if (c < '0' || c > '9') return std::nullopt;
        const uint512 wide = mul_full(r, uint256{10});
        if (wide.w[4] | wide.w[5] | wide.w[6] | wide.w[7]) return std::nullopt;
        bool carry = false;
        r = add_with_carry(uint256{wide.w[0], wide.w[1], wide.w[2], wide.w[3]}, uint256{static_cast<uint64_t>(c - '0')},
                           carry);
        if (carry) return std::nullopt;
    }
    return r;
}

}  // namespace swarm
