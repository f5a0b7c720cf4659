#pragma once
/// swarm::uint256: the EVM word. Four 64-bit limbs, least significant first; every operation is constexpr,
/// noexcept and branch-light so the interpreter can keep words in registers. Arithmetic wraps modulo 2^256
/// as the EVM does; division and modulo by zero return 0 (Yellow Paper, DIV/MOD/SDIV/SMOD).

#include <bit>
#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "vm/base/bytes.hpp"

namespace swarm {

struct uint256 {
    uint64_t w[4]{0, 0, 0, 0};

    constexpr uint256() noexcept = default;
    constexpr uint256(uint64_t v) noexcept : w{v, 0, 0, 0} {}  // NOLINT(google-explicit-constructor)
    constexpr uint256(uint64_t w0, uint64_t w1, uint64_t w2, uint64_t w3) noexcept : w{w0, w1, w2, w3} {}

    constexpr uint64_t& operator[](size_t i) noexcept { return w[i]; }
    constexpr const uint64_t& operator[](size_t i) const noexcept { return w[i]; }

    constexpr explicit operator bool() const noexcept { return (w[0] | w[1] | w[2] | w[3]) != 0; }
    /// The low 64 bits (truncating).
    constexpr uint64_t low64() const noexcept { return w[0]; }
    /// True when the value fits in 64 bits.
    constexpr bool fits64() const noexcept { return (w[1] | w[2] | w[3]) == 0; }

    static constexpr uint256 max() noexcept { return {~0ull, ~0ull, ~0ull, ~0ull}; }

    friend constexpr bool operator==(const uint256& a, const uint256& b) noexcept {
        return ((a.w[0] ^ b.w[0]) | (a.w[1] ^ b.w[1]) | (a.w[2] ^ b.w[2]) | (a.w[3] ^ b.w[3])) == 0;
    }
    friend constexpr std::strong_ordering operator<=>(const uint256& a, const uint256& b) noexcept {
        for (int i = 3; i >= 0; --i)
            if (a.w[i] != b.w[i]) return a.w[i] < b.w[i] ? std::strong_ordering::less : std::strong_ordering::greater;
        return std::strong_ordering::equal;
    }
};

using uint128_t = unsigned __int128;

/// 512-bit value for ADDMOD/MULMOD intermediates, limbs least significant first.
struct uint512 {
    uint64_t w[8]{};
};

// ---------------------------------------------------------------------------------------------------------
// Add, subtract, multiply.

constexpr uint256 operator+(const uint256& a, const uint256& b) noexcept {
    uint256 r;
    uint64_t carry = 0;
    for (int i = 0; i < 4; ++i) {
        const uint128_t s = uint128_t{a.w[i]} + b.w[i] + carry;
        r.w[i] = static_cast<uint64_t>(s);
        carry = static_cast<uint64_t>(s >> 64);
    }
    return r;
}

/// a + b with the carry out of bit 255.
constexpr uint256 add_with_carry(const uint256& a, const uint256& b, bool& carry_out) noexcept {
    uint256 r;
    uint64_t carry = 0;
    for (int i = 0; i < 4; ++i) {
        const uint128_t s = uint128_t{a.w[i]} + b.w[i] + carry;
        r.w[i] = static_cast<uint64_t>(s);
        carry = static_cast<uint64_t>(s >> 64);
    }
    carry_out = carry != 0;
    return r;
}

constexpr uint256 operator-(const uint256& a, const uint256& b) noexcept {
    uint256 r;
    uint64_t borrow = 0;
    for (int i = 0; i < 4; ++i) {
        const uint128_t d = uint128_t{a.w[i]} - b.w[i] - borrow;
        r.w[i] = static_cast<uint64_t>(d);
        borrow = static_cast<uint64_t>(d >> 64) & 1;
    }
    return r;
}

constexpr uint256 operator-(const uint256& a) noexcept { return uint256{} - a; }

constexpr uint256 operator*(const uint256& a, const uint256& b) noexcept {
    // Schoolbook, keeping only the low 256 bits.
    uint256 r;
    for (int i = 0; i < 4; ++i) {
        uint64_t carry = 0;
        for (int j = 0; i + j < 4; ++j) {
            const uint128_t p = uint128_t{a.w[i]} * b.w[j] + r.w[i + j] + carry;
            r.w[i + j] = static_cast<uint64_t>(p);
            carry = static_cast<uint64_t>(p >> 64);
        }
    }
    return r;
}

/// The full 512-bit product.
constexpr uint512 mul_full(const uint256& a, const uint256& b) noexcept {
    uint512 r;
    for (int i = 0; i < 4; ++i) {
        uint64_t carry = 0;
        for (int j = 0; j < 4; ++j) {
            const uint128_t p = uint128_t{a.w[i]} * b.w[j] + r.w[i + j] + carry;
            r.w[i + j] = static_cast<uint64_t>(p);
            carry = static_cast<uint64_t>(p >> 64);
        }
        r.w[i + 4] = carry;
    }
    return r;
}

// ---------------------------------------------------------------------------------------------------------
// Bitwise.

constexpr uint256 operator&(const uint256& a, const uint256& b) noexcept {
    return {a.w[0] & b.w[0], a.w[1] & b.w[1], a.w[2] & b.w[2], a.w[3] & b.w[3]};
}
constexpr uint256 operator|(const uint256& a, const uint256& b) noexcept {
    return {a.w[0] | b.w[0], a.w[1] | b.w[1], a.w[2] | b.w[2], a.w[3] | b.w[3]};
}
constexpr uint256 operator^(const uint256& a, const uint256& b) noexcept {
    return {a.w[0] ^ b.w[0], a.w[1] ^ b.w[1], a.w[2] ^ b.w[2], a.w[3] ^ b.w[3]};
}
constexpr uint256 operator~(const uint256& a) noexcept { return {~a.w[0], ~a.w[1], ~a.w[2], ~a.w[3]}; }

constexpr uint256 shl(const uint256& a, uint64_t n) noexcept {
    if (n >= 256) return {};
    const unsigned limbs = static_cast<unsigned>(n / 64);
    const unsigned bits = static_cast<unsigned>(n % 64);
    uint256 r;
    for (int i = 3; i >= static_cast<int>(limbs); --i) {
        uint64_t v = a.w[i - limbs] << bits;
        if (bits != 0 && i - static_cast<int>(limbs) - 1 >= 0) v |= a.w[i - limbs - 1] >> (64 - bits);
        r.w[i] = v;
    }
    return r;
}

constexpr uint256 shr(const uint256& a, uint64_t n) noexcept {
    if (n >= 256) return {};
    const unsigned limbs = static_cast<unsigned>(n / 64);
    const unsigned bits = static_cast<unsigned>(n % 64);
    uint256 r;
    for (unsigned i = 0; i + limbs < 4; ++i) {
        uint64_t v = a.w[i + limbs] >> bits;
        if (bits != 0 && i + limbs + 1 < 4) v |= a.w[i + limbs + 1] << (64 - bits);
        r.w[i] = v;
    }
    return r;
}

constexpr uint256 operator<<(const uint256& a, uint64_t n) noexcept { return shl(a, n); }
constexpr uint256 operator>>(const uint256& a, uint64_t n) noexcept { return shr(a, n); }
/// Shift by a 256-bit amount (EVM SHL/SHR): anything >= 256 gives 0.
constexpr uint256 operator<<(const uint256& a, const uint256& n) noexcept {
    return n.fits64() ? shl(a, n.w[0]) : uint256{};
}
constexpr uint256 operator>>(const uint256& a, const uint256& n) noexcept {
    return n.fits64() ? shr(a, n.w[0]) : uint256{};
}

constexpr uint256& operator+=(uint256& a, const uint256& b) noexcept { return a = a + b; }
constexpr uint256& operator-=(uint256& a, const uint256& b) noexcept { return a = a - b; }
constexpr uint256& operator*=(uint256& a, const uint256& b) noexcept { return a = a * b; }
constexpr uint256& operator&=(uint256& a, const uint256& b) noexcept { return a = a & b; }
constexpr uint256& operator|=(uint256& a, const uint256& b) noexcept { return a = a | b; }
constexpr uint256& operator^=(uint256& a, const uint256& b) noexcept { return a = a ^ b; }
constexpr uint256& operator<<=(uint256& a, uint64_t n) noexcept { return a = shl(a, n); }
constexpr uint256& operator>>=(uint256& a, uint64_t n) noexcept { return a = shr(a, n); }

/// Number of leading zero bits (256 for zero).
constexpr unsigned clz(const uint256& a) noexcept {
    for (int i = 3; i >= 0; --i)
        if (a.w[i] != 0) return static_cast<unsigned>((3 - i) * 64 + std::countl_zero(a.w[i]));
    return 256;
}

/// Number of bytes needed to represent the value (0 for zero). EXP's gas depends on it.
constexpr unsigned count_significant_bytes(const uint256& a) noexcept { return (256 - clz(a) + 7) / 8; }

// ---------------------------------------------------------------------------------------------------------
// Division: Knuth, TAOCP vol. 2, 4.3.1, Algorithm D, on 64-bit limbs with 128-bit intermediates.

namespace detail {

/// Divides u (m limbs) by v (n limbs, v[n-1] != 0, n <= m), writing quotient q (m-n+1 limbs) and
/// remainder r (n limbs). Limbs least significant first.
constexpr void udivrem_limbs(const uint64_t* u_in, int m, const uint64_t* v_in, int n, uint64_t* q,
                             uint64_t* r) noexcept {
    if (n == 1) {
        uint64_t rem = 0;
        for (int i = m - 1; i >= 0; --i) {
            const uint128_t cur = (uint128_t{rem} << 64) | u_in[i];
            q[i] = static_cast<uint64_t>(cur / v_in[0]);
            rem = static_cast<uint64_t>(cur % v_in[0]);
        }
        r[0] = rem;
        return;
    }
    const int s = std::countl_zero(v_in[n - 1]);
    uint64_t v[8]{};
    uint64_t u[17]{};
    for (int i = n - 1; i > 0; --i) v[i] = (v_in[i] << s) | (s ? v_in[i - 1] >> (64 - s) : 0);
    v[0] = v_in[0] << s;
    u[m] = s ? u_in[m - 1] >> (64 - s) : 0;
    for (int i = m - 1; i > 0; --i) u[i] = (u_in[i] << s) | (s ? u_in[i - 1] >> (64 - s) : 0);
    u[0] = u_in[0] << s;

    for (int j = m - n; j >= 0; --j) {
        const uint128_t num = (uint128_t{u[j + n]} << 64) | u[j + n - 1];
        uint128_t qhat = num / v[n - 1];
        uint128_t rhat = num % v[n - 1];
        while (qhat >> 64 != 0 || qhat * v[n - 2] > ((rhat << 64) | u[j + n - 2])) {
            --qhat;
            rhat += v[n - 1];
            if (rhat >> 64 != 0) break;
        }
        // Multiply and subtract.
        uint64_t borrow = 0;
        uint64_t carry = 0;
        for (int i = 0; i < n; ++i) {
            const uint128_t p = qhat * v[i] + carry;
            carry = static_cast<uint64_t>(p >> 64);
            const uint128_t t = uint128_t{u[i + j]} - static_cast<uint64_t>(p) - borrow;
            u[i + j] = static_cast<uint64_t>(t);
            borrow = static_cast<uint64_t>(t >> 64) & 1;
        }
        const uint128_t t = uint128_t{u[j + n]} - carry - borrow;
        u[j + n] = static_cast<uint64_t>(t);
        uint64_t qd = static_cast<uint64_t>(qhat);
        if ((t >> 64) & 1) {
            // Add back (rare).
            --qd;
            uint64_t c = 0;
            for (int i = 0; i < n; ++i) {
                const uint128_t sum = uint128_t{u[i + j]} + v[i] + c;
                u[i + j] = static_cast<uint64_t>(sum);
                c = static_cast<uint64_t>(sum >> 64);
            }
            u[j + n] += c;
        }
        q[j] = qd;
    }
    for (int i = 0; i < n; ++i) r[i] = (u[i] >> s) | (s ? u[i + 1] << (64 - s) : 0);
}

constexpr int significant_limbs(const uint64_t* a, int n) noexcept {
    while (n > 0 && a[n - 1] == 0) --n;
    return n;
}

}  // namespace detail

struct DivResult {
    uint256 quot;
    uint256 rem;
};

/// Unsigned quotient and remainder; both 0 when d is 0 (EVM semantics).
constexpr DivResult udivrem(const uint256& u, const uint256& d) noexcept {
    const int n = detail::significant_limbs(d.w, 4);
    if (n == 0) return {};
    const int m = detail::significant_limbs(u.w, 4);
    if (m < n || u < d) return {uint256{}, u};
    if (m == 1) return {uint256{u.w[0] / d.w[0]}, uint256{u.w[0] % d.w[0]}};
    DivResult res;
    detail::udivrem_limbs(u.w, m, d.w, n, res.quot.w, res.rem.w);
    return res;
}

/// 512-by-256 remainder; 0 when m is 0.
constexpr uint256 mod512(const uint512& u, const uint256& mod) noexcept {
    const int n = detail::significant_limbs(mod.w, 4);
    if (n == 0) return {};
    const int m = detail::significant_limbs(u.w, 8);
    uint256 r;
    if (m < n) {
        for (int i = 0; i < 4; ++i) r.w[i] = u.w[i];
        return r;
    }
    uint64_t q[8]{};
    detail::udivrem_limbs(u.w, m, mod.w, n, q, r.w);
    return r;
}

constexpr uint256 operator/(const uint256& a, const uint256& b) noexcept { return udivrem(a, b).quot; }
constexpr uint256 operator%(const uint256& a, const uint256& b) noexcept { return udivrem(a, b).rem; }
constexpr uint256& operator/=(uint256& a, const uint256& b) noexcept { return a = a / b; }
constexpr uint256& operator%=(uint256& a, const uint256& b) noexcept { return a = a % b; }

// ---------------------------------------------------------------------------------------------------------
// Signed (two's complement) operations, as the EVM defines them.

constexpr bool is_negative(const uint256& a) noexcept { return (a.w[3] >> 63) != 0; }

/// SDIV: truncating signed division; x / 0 = 0; (-2^255) / -1 = -2^255.
constexpr uint256 sdiv(const uint256& a, const uint256& b) noexcept {
    const bool na = is_negative(a), nb = is_negative(b);
    const uint256 q = udivrem(na ? -a : a, nb ? -b : b).quot;
    return na != nb ? -q : q;
}

/// SMOD: the remainder takes the sign of the dividend; x % 0 = 0.
constexpr uint256 smod(const uint256& a, const uint256& b) noexcept {
    const bool na = is_negative(a), nb = is_negative(b);
    const uint256 r = udivrem(na ? -a : a, nb ? -b : b).rem;
    return na ? -r : r;
}

constexpr bool slt(const uint256& a, const uint256& b) noexcept {
    const bool na = is_negative(a), nb = is_negative(b);
    return na != nb ? na : a < b;
}
constexpr bool sgt(const uint256& a, const uint256& b) noexcept { return slt(b, a); }

/// SAR: arithmetic right shift by a 256-bit amount.
constexpr uint256 sar(const uint256& a, const uint256& n) noexcept {
    if (!is_negative(a)) return a >> n;
    if (!n.fits64() || n.w[0] >= 256) return uint256::max();
    return ~(~a >> n.w[0]);
}

/// SIGNEXTEND(b, x): extends the sign of byte b (0 = least significant) of x; x unchanged when b >= 31.
constexpr uint256 signextend(const uint256& b, const uint256& x) noexcept {
    if (!b.fits64() || b.w[0] >= 31) return x;
    const unsigned bit = static_cast<unsigned>(b.w[0] * 8 + 7);
    const uint256 mask = (uint256{1} << bit) - 1;  // bits below the sign bit
    const bool neg = ((x.w[bit / 64] >> (bit % 64)) & 1) != 0;
    return neg ? (x | ~mask) : (x & mask);
}

/// BYTE(i, x): byte i of x counting from the most significant (0) end; 0 when i >= 32.
constexpr uint256 byte(const uint256& i, const uint256& x) noexcept {
    if (!i.fits64() || i.w[0] >= 32) return {};
    const unsigned k = 31 - static_cast<unsigned>(i.w[0]);  // index from the least significant end
    return uint256{(x.w[k / 8] >> ((k % 8) * 8)) & 0xff};
}

// ---------------------------------------------------------------------------------------------------------
// Modular arithmetic and exponentiation.

/// (a + b) mod m with the 257-bit intermediate; 0 when m is 0.
constexpr uint256 addmod(const uint256& a, const uint256& b, const uint256& m) noexcept {
    if (!m) return {};
    bool carry = false;
    const uint256 s = add_with_carry(a, b, carry);
    uint512 wide;
    for (int i = 0; i < 4; ++i) wide.w[i] = s.w[i];
    wide.w[4] = carry ? 1 : 0;
    return mod512(wide, m);
}

/// (a * b) mod m with the 512-bit intermediate; 0 when m is 0.
constexpr uint256 mulmod(const uint256& a, const uint256& b, const uint256& m) noexcept {
    if (!m) return {};
    return mod512(mul_full(a, b), m);
}

/// base^exponent mod 2^256 by square-and-multiply.
constexpr uint256 exp(uint256 base, uint256 exponent) noexcept {
    uint256 result{1};
    while (exponent) {
        if (exponent.w[0] & 1) result = result * base;
        base = base * base;
        exponent = exponent >> 1;
    }
    return result;
}

// ---------------------------------------------------------------------------------------------------------
// Conversions.

/// Writes the value as 32 big-endian bytes to out[0..32).
constexpr void store_be(uint8_t* out, const uint256& v) noexcept {
    for (int i = 0; i < 4; ++i) {
        const uint64_t limb = v.w[3 - i];
        for (int j = 0; j < 8; ++j) out[i * 8 + j] = static_cast<uint8_t>(limb >> (56 - 8 * j));
    }
}

/// Reads 32 big-endian bytes from in[0..32).
constexpr uint256 load_be32(const uint8_t* in) noexcept {
    uint256 r;
    for (int i = 0; i < 4; ++i) {
        uint64_t limb = 0;
        for (int j = 0; j < 8; ++j) limb = (limb << 8) | in[i * 8 + j];
        r.w[3 - i] = limb;
    }
    return r;
}

/// Reads up to 32 big-endian bytes (shorter input is left-padded); longer input keeps the last 32 bytes.
constexpr uint256 load_be(bytes_view b) noexcept {
    uint8_t buf[32]{};
    const size_t n = b.size() < 32 ? b.size() : 32;
    for (size_t i = 0; i < n; ++i) buf[32 - n + i] = b[b.size() - n + i];
    return load_be32(buf);
}

/// 32 big-endian bytes.
inline bytes to_be_bytes(const uint256& v) {
    bytes out(32, 0);
    store_be(out.data(), v);
    return out;
}

/// Big-endian bytes without leading zeros (empty for zero): the RLP form of an integer.
inline bytes to_be_compact(const uint256& v) {
    uint8_t buf[32];
    store_be(buf, v);
    const unsigned n = count_significant_bytes(v);
    return bytes(buf + (32 - n), buf + 32);
}

/// Decimal string.
std::string to_string(const uint256& v);

/// Hex with 0x prefix and no leading zeros ("0x0" for zero), as JSON-RPC quantities are written.
std::string to_hex_quantity(const uint256& v);

/// Parses a decimal or 0x-prefixed hex string. Returns nullopt on an empty string, a bad digit or overflow.
std::optional<uint256> parse_uint256(std::string_view s) noexcept;

}  // namespace swarm
