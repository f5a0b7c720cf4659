#pragma once
/// Word arithmetic for the interpreter (internal to vm/evm). Same results as vm/base/uint256.hpp, written
/// for speed in the dispatch loop: add/sub/mul/compare/shift limb by limb in registers, and DIV, SDIV, MOD,
/// SMOD, ADDMOD and MULMOD with hardware 128-by-64 division and Möller-Granlund reciprocals instead of a
/// 128-bit library division per quotient digit.

#include <bit>
#include <cstdint>

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

#include "vm/base/uint256.hpp"

namespace swarm::vm::arith {

// The generic loops over 128-bit temporaries in uint256.hpp compile (GCC 12) to stack traffic, several
// times slower in the dispatch loop; these keep every limb in a register and use add-with-carry chains.

/// a + b + carry_in on one limb, returning the carry out.
inline uint64_t add_carry(uint64_t a, uint64_t b, unsigned char carry_in, unsigned char& carry_out) noexcept {
#if defined(__x86_64__)
    unsigned long long r;
    carry_out = _addcarry_u64(carry_in, a, b, &r);
    return r;
#else
    const uint64_t s = a + b;
    const uint64_t r = s + carry_in;
    carry_out = static_cast<unsigned char>((s < a) | (r < s));
    return r;
#endif
}

/// a - b - borrow_in on one limb, returning the borrow out.
inline uint64_t sub_borrow(uint64_t a, uint64_t b, unsigned char borrow_in, unsigned char& borrow_out) noexcept {
#if defined(__x86_64__)
    unsigned long long r;
    borrow_out = _subborrow_u64(borrow_in, a, b, &r);
    return r;
#else
    const uint64_t d = a - b;
    const uint64_t r = d - borrow_in;
    borrow_out = static_cast<unsigned char>((a < b) | (d < borrow_in));
    return r;
#endif
}

inline uint256 add(const uint256& a, const uint256& b) noexcept {
#if defined(__x86_64__)
    // One add/adc chain; the intrinsics would make GCC keep each limb's result in memory as well.
    uint64_t r0 = a.w[0], r1 = a.w[1], r2 = a.w[2], r3 = a.w[3];
    __asm__("addq %[b0], %[r0]\n\tadcq %[b1], %[r1]\n\tadcq %[b2], %[r2]\n\tadcq %[b3], %[r3]"
            : [r0] "+&r"(r0), [r1] "+&r"(r1), [r2] "+&r"(r2), [r3] "+r"(r3)
            : [b0] "rm"(b.w[0]), [b1] "rm"(b.w[1]), [b2] "rm"(b.w[2]), [b3] "rm"(b.w[3])
            : "cc");
    return {r0, r1, r2, r3};
#else
    unsigned char c;
    uint256 r;
    r.w[0] = add_carry(a.w[0], b.w[0], 0, c);
    r.w[1] = add_carry(a.w[1], b.w[1], c, c);
    r.w[2] = add_carry(a.w[2], b.w[2], c, c);
    r.w[3] = add_carry(a.w[3], b.w[3], c, c);
    return r;
#endif
}

inline uint256 sub(const uint256& a, const uint256& b) noexcept {
#if defined(__x86_64__)
    uint64_t r0 = a.w[0], r1 = a.w[1], r2 = a.w[2], r3 = a.w[3];
    __asm__("subq %[b0], %[r0]\n\tsbbq %[b1], %[r1]\n\tsbbq %[b2], %[r2]\n\tsbbq %[b3], %[r3]"
            : [r0] "+&r"(r0), [r1] "+&r"(r1), [r2] "+&r"(r2), [r3] "+r"(r3)
            : [b0] "rm"(b.w[0]), [b1] "rm"(b.w[1]), [b2] "rm"(b.w[2]), [b3] "rm"(b.w[3])
            : "cc");
    return {r0, r1, r2, r3};
#else
    unsigned char c;
    uint256 r;
    r.w[0] = sub_borrow(a.w[0], b.w[0], 0, c);
    r.w[1] = sub_borrow(a.w[1], b.w[1], c, c);
    r.w[2] = sub_borrow(a.w[2], b.w[2], c, c);
    r.w[3] = sub_borrow(a.w[3], b.w[3], c, c);
    return r;
#endif
}

/// a < b (unsigned): the borrow out of a - b.
inline bool lt(const uint256& a, const uint256& b) noexcept {
    unsigned char c;
    sub_borrow(a.w[0], b.w[0], 0, c);
    sub_borrow(a.w[1], b.w[1], c, c);
    sub_borrow(a.w[2], b.w[2], c, c);
    sub_borrow(a.w[3], b.w[3], c, c);
    return c != 0;
}

/// a < b as two's complement numbers: flip the sign bits and compare unsigned.
inline bool slt(const uint256& a, const uint256& b) noexcept {
    constexpr uint64_t kSign = uint64_t{1} << 63;
    return lt({a.w[0], a.w[1], a.w[2], a.w[3] ^ kSign}, {b.w[0], b.w[1], b.w[2], b.w[3] ^ kSign});
}

/// The low 256 bits of a * b (schoolbook, dropping every partial product at or above 2^256).
inline uint256 mul(const uint256& a, const uint256& b) noexcept {
    using u128 = unsigned __int128;
    u128 p;
    uint64_t r0, r1, r2, r3;
    p = u128{a.w[0]} * b.w[0];
    r0 = static_cast<uint64_t>(p);
    p = u128{a.w[0]} * b.w[1] + static_cast<uint64_t>(p >> 64);
    r1 = static_cast<uint64_t>(p);
    p = u128{a.w[0]} * b.w[2] + static_cast<uint64_t>(p >> 64);
    r2 = static_cast<uint64_t>(p);
    r3 = a.w[0] * b.w[3] + static_cast<uint64_t>(p >> 64);

    p = u128{a.w[1]} * b.w[0] + r1;
    r1 = static_cast<uint64_t>(p);
    p = u128{a.w[1]} * b.w[1] + r2 + static_cast<uint64_t>(p >> 64);
    r2 = static_cast<uint64_t>(p);
    r3 += a.w[1] * b.w[2] + static_cast<uint64_t>(p >> 64);

    p = u128{a.w[2]} * b.w[0] + r2;
    r2 = static_cast<uint64_t>(p);
    r3 += a.w[2] * b.w[1] + static_cast<uint64_t>(p >> 64);

    r3 += a.w[3] * b.w[0];
    return {r0, r1, r2, r3};
}

/// x << n; 0 for n >= 256 (EVM SHL with the shift as a full word).
inline uint256 shl(const uint256& x, const uint256& n) noexcept {
    if (!n.fits64() || n.w[0] >= 256) return {};
    const unsigned s = static_cast<unsigned>(n.w[0] % 64);
    // (v >> 1) >> (63 - s) is v >> (64 - s) without the undefined shift by 64 when s == 0.
    const uint64_t t0 = x.w[0] << s;
    const uint64_t t1 = (x.w[1] << s) | ((x.w[0] >> 1) >> (63 - s));
    const uint64_t t2 = (x.w[2] << s) | ((x.w[1] >> 1) >> (63 - s));
    const uint64_t t3 = (x.w[3] << s) | ((x.w[2] >> 1) >> (63 - s));
    switch (n.w[0] / 64) {
        case 0:
            return {t0, t1, t2, t3};
        case 1:
            return {0, t0, t1, t2};
        case 2:
            return {0, 0, t0, t1};
        default:
            return {0, 0, 0, t0};
    }
}

/// x >> n (logical); 0 for n >= 256.
inline uint256 shr(const uint256& x, const uint256& n) noexcept {
    if (!n.fits64() || n.w[0] >= 256) return {};
    const unsigned s = static_cast<unsigned>(n.w[0] % 64);
    const uint64_t t0 = (x.w[0] >> s) | ((x.w[1] << 1) << (63 - s));
    const uint64_t t1 = (x.w[1] >> s) | ((x.w[2] << 1) << (63 - s));
    const uint64_t t2 = (x.w[2] >> s) | ((x.w[3] << 1) << (63 - s));
    const uint64_t t3 = x.w[3] >> s;
    switch (n.w[0] / 64) {
        case 0:
            return {t0, t1, t2, t3};
        case 1:
            return {t1, t2, t3, 0};
        case 2:
            return {t2, t3, 0, 0};
        default:
            return {t3, 0, 0, 0};
    }
}

/// Arithmetic x >> n: the sign fills in; all ones (or 0) for n >= 256.
inline uint256 sar(const uint256& x, const uint256& n) noexcept {
    if (!is_negative(x)) return shr(x, n);
    return ~shr(~x, n);
}

/// base^exponent mod 2^256 by left-to-right square-and-multiply from the exponent's top set bit.
inline uint256 exp(const uint256& base, const uint256& exponent) noexcept {
    int limb = 3;
    while (limb >= 0 && exponent.w[limb] == 0) --limb;
    if (limb < 0) return uint256{1};
    uint256 result = base;
    int bit = 62 - std::countl_zero(exponent.w[limb]);
    for (; limb >= 0; --limb, bit = 63) {
        const uint64_t e = exponent.w[limb];
        for (; bit >= 0; --bit) {
            result = mul(result, result);
            if ((e >> bit) & 1) result = mul(result, base);
        }
    }
    return result;
}

/// Unsigned quotient and remainder; both 0 when d is 0.
DivResult divrem(const uint256& u, const uint256& d) noexcept;

/// SDIV and SMOD (Yellow Paper): truncating signed division, remainder with the dividend's sign.
uint256 sdiv(const uint256& a, const uint256& b) noexcept;
uint256 smod(const uint256& a, const uint256& b) noexcept;

/// (a + b) mod m and (a * b) mod m with full-width intermediates; 0 when m is 0.
uint256 addmod(const uint256& a, const uint256& b, const uint256& m) noexcept;
uint256 mulmod(const uint256& a, const uint256& b, const uint256& m) noexcept;

/// a / b and a % b with a 64-bit fast path kept inline.
inline uint256 div(const uint256& a, const uint256& b) noexcept {
    if (((a.w[1] | a.w[2] | a.w[3]) | (b.w[1] | b.w[2] | b.w[3])) == 0) return b.w[0] ? a.w[0] / b.w[0] : 0;
    return divrem(a, b).quot;
}
inline uint256 mod(const uint256& a, const uint256& b) noexcept {
    if (((a.w[1] | a.w[2] | a.w[3]) | (b.w[1] | b.w[2] | b.w[3])) == 0) return b.w[0] ? a.w[0] % b.w[0] : 0;
    return divrem(a, b).rem;
}

}  // namespace swarm::vm::arith
