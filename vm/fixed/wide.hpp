#pragma once
/// 128-bit helpers for the fixed-point library: a full 128 x 128 -> 256-bit product and an exact integer square
/// root. Everything is constexpr, noexcept and free of undefined behaviour for every input, so the result is the
/// same bits at every optimisation level.

#include <bit>
#include <cstdint>

namespace swarm::vm::wide {

using u128 = unsigned __int128;
using i128 = __int128;

/// The 256-bit product of two 128-bit values as (hi, lo) halves.
struct U256Parts {
    u128 hi = 0;
    u128 lo = 0;
};

/// a * b exactly, as two 128-bit halves (schoolbook on 64-bit limbs).
constexpr U256Parts mul_full(u128 a, u128 b) noexcept {
    const uint64_t a0 = static_cast<uint64_t>(a), a1 = static_cast<uint64_t>(a >> 64);
    const uint64_t b0 = static_cast<uint64_t>(b), b1 = static_cast<uint64_t>(b >> 64);
    const u128 p00 = u128{a0} * b0;
    const u128 p01 = u128{a0} * b1;
    const u128 p10 = u128{a1} * b0;
    const u128 p11 = u128{a1} * b1;
    // Middle column: the high half of p00 plus the low halves of the cross products (at most 3 * 2^64).
    const u128 mid = (p00 >> 64) + static_cast<uint64_t>(p01) + static_cast<uint64_t>(p10);
    U256Parts r;
    r.lo = (mid << 64) | static_cast<uint64_t>(p00);
    r.hi = p11 + (p01 >> 64) + (p10 >> 64) + (mid >> 64);
    return r;
}

/// floor(a * b / 2^shift) for 0 < shift < 128. The caller guarantees that the result fits in 128 bits.
constexpr u128 mul_shr(u128 a, u128 b, unsigned shift) noexcept {
    const U256Parts p = mul_full(a, b);
    return (p.hi << (128 - shift)) | (p.lo >> shift);
}

/// floor(sqrt(n)) and the remainder n - floor(sqrt(n))^2, by the bitwise (digit-by-digit) method: one
/// comparison and subtraction per result bit, exact for every 128-bit input.
struct SqrtRem {
    u128 root = 0;
    u128 rem = 0;
};

constexpr SqrtRem isqrt(u128 n) noexcept {
    u128 rem = n;
    u128 root = 0;
    // The highest power of four not above n (n = 0 leaves bit = 0 and the loop does nothing).
    u128 bit = 0;
    if (n != 0) {
        const uint64_t hi = static_cast<uint64_t>(n >> 64);
        const int top = hi != 0 ? 127 - std::countl_zero(hi) : 63 - std::countl_zero(static_cast<uint64_t>(n));
        bit = u128{1} << (top & ~1);
    }
    while (bit != 0) {
        if (rem >= root + bit) {
            rem -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    return {root, rem};
}

/// |v| as an unsigned value (well defined for the most negative value).
constexpr u128 uabs(i128 v) noexcept { return v < 0 ? u128{0} - static_cast<u128>(v) : static_cast<u128>(v); }

}  // namespace swarm::vm::wide
