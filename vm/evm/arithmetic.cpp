#include "vm/evm/arithmetic.hpp"

#include <bit>

namespace swarm::vm::arith {

namespace {

using u128 = unsigned __int128;

/// (hi:lo) / d and the remainder; requires hi < d so the quotient fits in 64 bits.
inline uint64_t div_2by1(uint64_t hi, uint64_t lo, uint64_t d, uint64_t& rem) noexcept {
#if defined(__x86_64__)
    uint64_t q;
    uint64_t r;
    __asm__("divq %[d]" : "=a"(q), "=d"(r) : "a"(lo), "d"(hi), [d] "rm"(d));
    rem = r;
    return q;
#else
    const u128 n = (u128{hi} << 64) | lo;
    rem = static_cast<uint64_t>(n % d);
    return static_cast<uint64_t>(n / d);
#endif
}

inline int significant_limbs(const uint64_t* a, int n) noexcept {
    while (n > 0 && a[n - 1] == 0) --n;
    return n;
}

struct Uint128 {
    uint64_t lo;
    uint64_t hi;
};

inline Uint128 umul(uint64_t a, uint64_t b) noexcept {
    const u128 p = u128{a} * b;
    return {static_cast<uint64_t>(p), static_cast<uint64_t>(p >> 64)};
}

/// Möller & Granlund, "Improved division by invariant integers" (IEEE Trans. Computers, 2011): the
/// reciprocal v = floor((B^3 - 1) / (d1:d0)) - B for a normalised two-limb divisor (d1's top bit set).
/// One hardware division here replaces one per quotient digit in the loop below.
uint64_t reciprocal_3by2(uint64_t d1, uint64_t d0) noexcept {
    // Algorithm 6 of the paper, starting from the 2-by-1 reciprocal floor((B^2 - 1) / d1) - B.
    uint64_t rem;
    uint64_t v = div_2by1(~d1, ~uint64_t{0}, d1, rem);
    uint64_t p = d1 * v + d0;
    if (p < d0) {
        --v;
        if (p >= d1) {
            --v;
            p -= d1;
        }
        p -= d1;
    }
    const Uint128 t = umul(v, d0);
    p += t.hi;
    if (p < t.hi) {
        --v;
        if (p >= d1 && (p > d1 || t.lo >= d0)) --v;
    }
    return v;
}

/// Algorithm 5 of the same paper: (u2:u1:u0) / (d1:d0) with u2:u1 < d1:d0, given the 3-by-2 reciprocal v.
/// Returns the one-limb quotient and writes the two-limb remainder.
inline uint64_t div_3by2(uint64_t u2, uint64_t u1, uint64_t u0, uint64_t d1, uint64_t d0, uint64_t v, uint64_t& r1_out,
                         uint64_t& r0_out) noexcept {
    const Uint128 qv = umul(v, u2);
    u128 q = (u128{qv.hi} << 64 | qv.lo) + (u128{u2} << 64 | u1);
    uint64_t q1 = static_cast<uint64_t>(q >> 64);
    const uint64_t q0 = static_cast<uint64_t>(q);
    const uint64_t r1 = u1 - q1 * d1;
    const u128 d = u128{d1} << 64 | d0;
    u128 r = (u128{r1} << 64 | u0) - u128{d0} * q1 - d;
    ++q1;
    if (static_cast<uint64_t>(r >> 64) >= q0) {
        --q1;
        r += d;
    }
    if (r >= d) {
        ++q1;
        r -= d;
    }
    r1_out = static_cast<uint64_t>(r >> 64);
    r0_out = static_cast<uint64_t>(r);
    return q1;
}

/// u[0..len) -= q * v[0..len); returns the limb to subtract from u[len].
inline uint64_t submul(uint64_t* u, const uint64_t* v, int len, uint64_t q) noexcept {
    uint64_t borrow = 0;
    for (int i = 0; i < len; ++i) {
        const u128 p = u128{q} * v[i] + borrow;
        const uint64_t lo = static_cast<uint64_t>(p);
        const uint64_t ui = u[i];
        u[i] = ui - lo;
        borrow = static_cast<uint64_t>(p >> 64) + static_cast<uint64_t>(ui < lo);
    }
    return borrow;
}

/// u[0..len) += v[0..len); returns the carry out.
inline uint64_t add_limbs(uint64_t* u, const uint64_t* v, int len) noexcept {
    uint64_t carry = 0;
    for (int i = 0; i < len; ++i) {
        const u128 s = u128{u[i]} + v[i] + carry;
        u[i] = static_cast<uint64_t>(s);
        carry = static_cast<uint64_t>(s >> 64);
    }
    return carry;
}

/// Knuth, TAOCP vol. 2, 4.3.1, Algorithm D, with each quotient digit from the 3-by-2 division above
/// (exact for the top three limbs, so at most one add-back). u has m limbs (m <= 8), the normalised
/// divisor v has N limbs; u is normalised in place (u[m] is the extra top limb) and ends holding the
/// normalised remainder in u[0..N).
template <int N>
void knuth_normalized(uint64_t* u, int m, const uint64_t* v, uint64_t reciprocal, uint64_t* q) noexcept {
    const uint64_t d1 = v[N - 1];
    const uint64_t d0 = v[N - 2];
    for (int j = m - N; j >= 0; --j) {
        const uint64_t u2 = u[j + N];
        const uint64_t u1 = u[j + N - 1];
        const uint64_t u0 = u[j + N - 2];
        uint64_t qhat;
        if (u2 == d1 && u1 == d0) [[unlikely]] {
            // The top limbs equal the divisor's: the digit is B - 1 (it cannot be B, the running
            // remainder is below v), and the generic subtraction leaves a non-negative remainder.
            qhat = ~uint64_t{0};
            u[j + N] -= submul(u + j, v, N, qhat);
        } else {
            uint64_t r1;
            uint64_t r0;
            qhat = div_3by2(u2, u1, u0, d1, d0, reciprocal, r1, r0);
            if constexpr (N > 2) {
                // Subtract qhat times the divisor's lower limbs; a borrow past r means qhat was one too big.
                const uint64_t borrow = submul(u + j, v, N - 2, qhat);
                const uint64_t new_r0 = r0 - borrow;
                const uint64_t b0 = r0 < borrow ? 1 : 0;
                const uint64_t new_r1 = r1 - b0;
                const bool negative = r1 < b0;
                u[j + N - 2] = new_r0;
                u[j + N - 1] = new_r1;
                if (negative) [[unlikely]] {
                    --qhat;
                    add_limbs(u + j, v, N);
                }
            } else {
                u[j + N - 2] = r0;
                u[j + N - 1] = r1;
            }
            u[j + N] = 0;
        }
        q[j] = qhat;
    }
}

/// A divisor of 2 to 4 limbs shifted so its top bit is set (Knuth D1), with its 3-by-2 reciprocal.
struct NormalizedDivisor {
    uint64_t v[4]{};
    int n = 0;
    int shift = 0;
    uint64_t reciprocal = 0;
};

NormalizedDivisor normalize_divisor(const uint64_t* v_in, int n) noexcept {
    NormalizedDivisor d;
    d.n = n;
    d.shift = std::countl_zero(v_in[n - 1]);
    const int s = d.shift;
    if (s == 0) {
        for (int i = 0; i < n; ++i) d.v[i] = v_in[i];
    } else {
        for (int i = n - 1; i > 0; --i) d.v[i] = (v_in[i] << s) | (v_in[i - 1] >> (64 - s));
        d.v[0] = v_in[0] << s;
    }
    d.reciprocal = reciprocal_3by2(d.v[n - 1], d.v[n - 2]);
    return d;
}

/// u has m limbs (m <= 8, m >= d.n); writes m - d.n + 1 quotient limbs to q and d.n remainder limbs to r.
void divrem_normalized(const uint64_t* u_in, int m, const NormalizedDivisor& d, uint64_t* q, uint64_t* r) noexcept {
    const int s = d.shift;
    uint64_t u[9]{};
    if (s == 0) {
        for (int i = 0; i < m; ++i) u[i] = u_in[i];
        u[m] = 0;
    } else {
        u[m] = u_in[m - 1] >> (64 - s);
        for (int i = m - 1; i > 0; --i) u[i] = (u_in[i] << s) | (u_in[i - 1] >> (64 - s));
        u[0] = u_in[0] << s;
    }
    switch (d.n) {
        case 2:
            knuth_normalized<2>(u, m, d.v, d.reciprocal, q);
            break;
        case 3:
            knuth_normalized<3>(u, m, d.v, d.reciprocal, q);
            break;
        default:
            knuth_normalized<4>(u, m, d.v, d.reciprocal, q);
            break;
    }
    // Knuth D8: un-normalise the remainder.
    for (int i = 0; i < d.n; ++i) r[i] = s == 0 ? u[i] : (u[i] >> s) | (u[i + 1] << (64 - s));
}

/// u has m limbs (m <= 8), v has n limbs (1 <= n <= 4, v[n-1] != 0), m >= n; writes m - n + 1 quotient
/// limbs to q and n remainder limbs to r. Limbs are least significant first.
void divrem_limbs(const uint64_t* u_in, int m, const uint64_t* v_in, int n, uint64_t* q, uint64_t* r) noexcept {
    if (n == 1) {
        const uint64_t d = v_in[0];
        uint64_t rem = 0;
        for (int i = m - 1; i >= 0; --i) q[i] = div_2by1(rem, u_in[i], d, rem);
        r[0] = rem;
        return;
    }
    divrem_normalized(u_in, m, normalize_divisor(v_in, n), q, r);
}

}  // namespace

DivResult divrem(const uint256& u, const uint256& d) noexcept {
    const int n = significant_limbs(d.w, 4);
    if (n == 0) return {};
    const int m = significant_limbs(u.w, 4);
    if (m < n) return {uint256{}, u};
    if (m == 1) return {uint256{u.w[0] / d.w[0]}, uint256{u.w[0] % d.w[0]}};
    // Division by a power of two (compiled Solidity extracts packed fields that way) is a shift.
    if (std::popcount(d.w[0]) + std::popcount(d.w[1]) + std::popcount(d.w[2]) + std::popcount(d.w[3]) == 1) {
        const unsigned k = static_cast<unsigned>(64 * (n - 1) + std::countr_zero(d.w[n - 1]));
        const uint256 mask = sub(d, uint256{1});
        return {shr(u, uint256{k}), u & mask};
    }
    DivResult res;
    divrem_limbs(u.w, m, d.w, n, res.quot.w, res.rem.w);
    return res;
}

uint256 sdiv(const uint256& a, const uint256& b) noexcept {
    const bool na = is_negative(a);
    const bool nb = is_negative(b);
    const uint256 q = divrem(na ? sub({}, a) : a, nb ? sub({}, b) : b).quot;
    return na != nb ? sub({}, q) : q;
}

uint256 smod(const uint256& a, const uint256& b) noexcept {
    const bool na = is_negative(a);
    const uint256 r = divrem(na ? sub({}, a) : a, is_negative(b) ? sub({}, b) : b).rem;
    return na ? sub({}, r) : r;
}

uint256 addmod(const uint256& a, const uint256& b, const uint256& m) noexcept {
    if (!m) return {};
    // Reduce the operands first; then the sum is below 2m and one subtraction finishes it.
    const uint256 x = lt(a, m) ? a : divrem(a, m).rem;
    const uint256 y = lt(b, m) ? b : divrem(b, m).rem;
    unsigned char carry;
    uint256 s;
    s.w[0] = add_carry(x.w[0], y.w[0], 0, carry);
    s.w[1] = add_carry(x.w[1], y.w[1], carry, carry);
    s.w[2] = add_carry(x.w[2], y.w[2], carry, carry);
    s.w[3] = add_carry(x.w[3], y.w[3], carry, carry);
    return carry || !lt(s, m) ? sub(s, m) : s;
}

uint256 mulmod(const uint256& a, const uint256& b, const uint256& m) noexcept {
    if (!m) return {};
    const uint512 p = mul_full(a, b);
    const int n = significant_limbs(m.w, 4);
    const int len = significant_limbs(p.w, 8);
    if (len < n) return {p.w[0], p.w[1], p.w[2], p.w[3]};
    uint64_t q[8];
    uint256 r;
    divrem_limbs(p.w, len, m.w, n, q, r.w);
    return r;
}

}  // namespace swarm::vm::arith
