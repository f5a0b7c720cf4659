#include "vm/base/uint256.hpp"

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <vector>

using namespace swarm;

namespace {

struct Uint256Vector {
    const char* op;
    const char* a;
    const char* b;
    const char* c;
    const char* expected;
};

#include "uint256_vectors.inc"

uint256 h(std::string_view s) {
    const auto v = parse_uint256(s);
    EXPECT_TRUE(v) << s;
    return v.value_or(uint256{});
}

const uint256 kMax = uint256::max();
const uint256 kMin = uint256{1} << 255;  // -2^255
const uint256 kMinusOne = kMax;

// ---------------------------------------------------------------------------------------------------------
// A slow reference that shares no code with uint256: 512-bit values as 16 32-bit limbs, addition by carries,
// schoolbook multiplication on 32-bit limbs, division bit by bit, shifts bit by bit.

struct Ref {
    std::array<uint32_t, 16> w{};

    static Ref from(const uint256& v) {
        Ref r;
        for (int i = 0; i < 4; ++i) {
            r.w[2 * i] = static_cast<uint32_t>(v.w[i]);
            r.w[2 * i + 1] = static_cast<uint32_t>(v.w[i] >> 32);
        }
        return r;
    }
    uint256 low256() const {
        uint256 v;
        for (int i = 0; i < 4; ++i) v.w[i] = (uint64_t{w[2 * i + 1]} << 32) | w[2 * i];
        return v;
    }
    bool bit(int i) const { return i >= 0 && i < 512 && ((w[i / 32] >> (i % 32)) & 1) != 0; }
    void set(int i) { w[i / 32] |= 1u << (i % 32); }
    bool zero() const {
        for (auto x : w)
            if (x) return false;
        return true;
    }
};

int cmp(const Ref& a, const Ref& b) {
    for (int i = 15; i >= 0; --i)
        if (a.w[i] != b.w[i]) return a.w[i] < b.w[i] ? -1 : 1;
    return 0;
}

Ref add(const Ref& a, const Ref& b) {
    Ref r;
    uint64_t carry = 0;
    for (int i = 0; i < 16; ++i) {
        const uint64_t s = uint64_t{a.w[i]} + b.w[i] + carry;
        r.w[i] = static_cast<uint32_t>(s);
        carry = s >> 32;
    }
    return r;
}

Ref sub(const Ref& a, const Ref& b) {  // modulo 2^512
    Ref r;
    int64_t borrow = 0;
    for (int i = 0; i < 16; ++i) {
        int64_t d = int64_t{a.w[i]} - b.w[i] - borrow;
        borrow = d < 0 ? 1 : 0;
        if (d < 0) d += int64_t{1} << 32;
        r.w[i] = static_cast<uint32_t>(d);
    }
    return r;
}

Ref mul(const Ref& a, const Ref& b) {  // low 512 bits
    Ref r;
    for (int i = 0; i < 16; ++i) {
        uint64_t carry = 0;
        for (int j = 0; i + j < 16; ++j) {
            const uint64_t p = uint64_t{a.w[i]} * b.w[j] + r.w[i + j] + carry;
            r.w[i + j] = static_cast<uint32_t>(p);
            carry = p >> 32;
        }
    }
    return r;
}

/// Restoring long division, one bit at a time. d must be non-zero.
void divmod(const Ref& n, const Ref& d, Ref& q, Ref& r) {
    q = Ref{};
    r = Ref{};
    for (int i = 511; i >= 0; --i) {
        // r = 2r + bit
        uint32_t carry = n.bit(i) ? 1 : 0;
        for (int k = 0; k < 16; ++k) {
            const uint32_t next = r.w[k] >> 31;
            r.w[k] = (r.w[k] << 1) | carry;
            carry = next;
        }
        if (cmp(r, d) >= 0) {
            r = sub(r, d);
            q.set(i);
        }
    }
}

uint256 ref_div(const uint256& a, const uint256& b) {
    if (!b) return {};
    Ref q, r;
    divmod(Ref::from(a), Ref::from(b), q, r);
    return q.low256();
}
uint256 ref_mod(const uint256& a, const uint256& b) {
    if (!b) return {};
    Ref q, r;
    divmod(Ref::from(a), Ref::from(b), q, r);
    return r.low256();
}
bool neg(const uint256& a) {
    return Ref::from(a).bit(255);
}
uint256 ref_negate(const uint256& a) {
    return sub(Ref{}, Ref::from(a)).low256();
}
uint256 ref_abs(const uint256& a) {
    return neg(a) ? ref_negate(a) : a;
}
uint256 ref_sdiv(const uint256& a, const uint256& b) {
    const uint256 q = ref_div(ref_abs(a), ref_abs(b));
    return neg(a) != neg(b) ? ref_negate(q) : q;
}
uint256 ref_smod(const uint256& a, const uint256& b) {
    const uint256 r = ref_mod(ref_abs(a), ref_abs(b));
    return neg(a) ? ref_negate(r) : r;
}
uint256 ref_addmod(const uint256& a, const uint256& b, const uint256& m) {
    if (!m) return {};
    Ref q, r;
    divmod(add(Ref::from(a), Ref::from(b)), Ref::from(m), q, r);
    return r.low256();
}
uint256 ref_mulmod(const uint256& a, const uint256& b, const uint256& m) {
    if (!m) return {};
    Ref q, r;
    divmod(mul(Ref::from(a), Ref::from(b)), Ref::from(m), q, r);
    return r.low256();
}
uint256 ref_exp(const uint256& base, const uint256& e) {  // left to right, unlike the library
    Ref r = Ref::from(uint256{1});
    const Ref b = Ref::from(base);
    const Ref x = Ref::from(e);
    for (int i = 255; i >= 0; --i) {
        r = Ref::from(mul(r, r).low256());
        if (x.bit(i)) r = Ref::from(mul(r, b).low256());
    }
    return r.low256();
}
uint256 ref_shift(const uint256& x, const uint256& n, int dir, bool arithmetic) {
    // Result bit i is source bit i - n (left) or i + n (right); vacated bits are 0 or the sign.
    const Ref s = Ref::from(x);
    const bool fill = arithmetic && s.bit(255);
    const uint64_t k = n.fits64() && n.w[0] < 512 ? n.w[0] : 512;
    Ref r;
    for (int i = 0; i < 256; ++i) {
        const int64_t src = dir < 0 ? int64_t{i} - static_cast<int64_t>(k) : int64_t{i} + static_cast<int64_t>(k);
        const bool b = (src >= 0 && src < 256) ? s.bit(static_cast<int>(src)) : (dir > 0 && fill);
        if (b) r.set(i);
    }
    return r.low256();
}
uint256 ref_signextend(const uint256& b, const uint256& x) {
    if (!b.fits64() || b.w[0] >= 31) return x;
    const int t = static_cast<int>(b.w[0]) * 8 + 7;
    const Ref s = Ref::from(x);
    Ref r;
    for (int i = 0; i < 256; ++i)
        if (i <= t ? s.bit(i) : s.bit(t)) r.set(i);
    return r.low256();
}
uint256 ref_byte(const uint256& i, const uint256& x) {
    if (!i.fits64() || i.w[0] >= 32) return {};
    const int first = 8 * (31 - static_cast<int>(i.w[0]));  // least significant bit of the byte
    const Ref s = Ref::from(x);
    Ref r;
    for (int k = 0; k < 8; ++k)
        if (s.bit(first + k)) r.set(k);
    return r.low256();
}

/// Operands that stress carries, limb boundaries and signs, plus seeded random ones of mixed shapes.
std::vector<uint256> operands() {
    std::vector<uint256> v = {0,
                              1,
                              2,
                              3,
                              255,
                              256,
                              uint256{~0ull},
                              uint256{0, 1, 0, 0},
                              uint256{~0ull, ~0ull, 0, 0},
                              uint256{0, 0, 1, 0},
                              uint256{0, 0, 0, 1},
                              kMin - 1,
                              kMin,
                              kMin + 1,
                              kMax - 1,
                              kMax,
                              uint256{0x8000000000000000ULL, 0, 0x8000000000000000ULL, 0},
                              uint256{1, 0, 0, 0x8000000000000000ULL}};
    std::mt19937_64 rng(0x5eed);
    for (int i = 0; i < 30; ++i) {
        uint256 x;
        for (auto& limb : x.w) {
            switch (rng() % 4) {
                case 0:
                    limb = 0;
                    break;
                case 1:
                    limb = ~0ull;
                    break;
                default:
                    limb = rng();
            }
        }
        if (rng() % 3 == 0) x = x >> (rng() % 256);
        v.push_back(x);
    }
    return v;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Python-computed vectors (gen_uint256_vectors.py).

TEST(Uint256Test, MatchesPythonVectors) {
    using Op = uint256 (*)(const uint256&, const uint256&, const uint256&);
    // Operand order as the opcodes take them from the stack: SHL/SHR/SAR(shift, value), BYTE(i, x).
    const std::map<std::string, Op> ops = {
        {"add", [](const uint256& a, const uint256& b, const uint256&) { return a + b; }},
        {"sub", [](const uint256& a, const uint256& b, const uint256&) { return a - b; }},
        {"mul", [](const uint256& a, const uint256& b, const uint256&) { return a * b; }},
        {"div", [](const uint256& a, const uint256& b, const uint256&) { return a / b; }},
        {"mod", [](const uint256& a, const uint256& b, const uint256&) { return a % b; }},
        {"sdiv", [](const uint256& a, const uint256& b, const uint256&) { return sdiv(a, b); }},
        {"smod", [](const uint256& a, const uint256& b, const uint256&) { return smod(a, b); }},
        {"addmod", [](const uint256& a, const uint256& b, const uint256& c) { return addmod(a, b, c); }},
        {"mulmod", [](const uint256& a, const uint256& b, const uint256& c) { return mulmod(a, b, c); }},
        {"exp", [](const uint256& a, const uint256& b, const uint256&) { return exp(a, b); }},
        {"shl", [](const uint256& a, const uint256& b, const uint256&) { return b << a; }},
        {"shr", [](const uint256& a, const uint256& b, const uint256&) { return b >> a; }},
        {"sar", [](const uint256& a, const uint256& b, const uint256&) { return sar(b, a); }},
        {"signextend", [](const uint256& a, const uint256& b, const uint256&) { return signextend(a, b); }},
        {"byte", [](const uint256& a, const uint256& b, const uint256&) { return byte(a, b); }},
        {"lt", [](const uint256& a, const uint256& b, const uint256&) { return uint256{a < b ? 1u : 0u}; }},
        {"slt", [](const uint256& a, const uint256& b, const uint256&) { return uint256{slt(a, b) ? 1u : 0u}; }},
    };
    std::map<std::string, size_t> checked;
    for (const auto& t : kUint256Vectors) {
        const auto op = ops.find(t.op);
        ASSERT_NE(op, ops.end()) << t.op;
        EXPECT_EQ(op->second(h(t.a), h(t.b), h(t.c)), h(t.expected))
            << t.op << "(" << t.a << ", " << t.b << ", " << t.c << ")";
        ++checked[t.op];
    }
    for (const auto& [name, fn] : ops) EXPECT_GE(checked[name], 20u) << name;
}

// ---------------------------------------------------------------------------------------------------------
// Every binary operation over all pairs of operands() against the bit-level reference.

TEST(Uint256Test, ArithmeticMatchesReference) {
    const auto ops = operands();
    for (const auto& a : ops) {
        for (const auto& b : ops) {
            EXPECT_EQ(a + b, add(Ref::from(a), Ref::from(b)).low256());
            EXPECT_EQ(a - b, sub(Ref::from(a), Ref::from(b)).low256());
            EXPECT_EQ(a * b, mul(Ref::from(a), Ref::from(b)).low256());
            const DivResult d = udivrem(a, b);
            EXPECT_EQ(d.quot, ref_div(a, b)) << to_string(a) << " / " << to_string(b);
            EXPECT_EQ(d.rem, ref_mod(a, b)) << to_string(a) << " % " << to_string(b);
            EXPECT_EQ(a / b, d.quot);
            EXPECT_EQ(a % b, d.rem);
            EXPECT_EQ(sdiv(a, b), ref_sdiv(a, b));
            EXPECT_EQ(smod(a, b), ref_smod(a, b));
            EXPECT_EQ(a < b, cmp(Ref::from(a), Ref::from(b)) < 0);
            EXPECT_EQ(a == b, cmp(Ref::from(a), Ref::from(b)) == 0);
            EXPECT_EQ(slt(a, b), neg(a) != neg(b) ? neg(a) : a < b);
            EXPECT_EQ(sgt(a, b), slt(b, a));
            const uint512 full = mul_full(a, b);
            const Ref prod = mul(Ref::from(a), Ref::from(b));
            for (int i = 0; i < 8; ++i) EXPECT_EQ(full.w[i], (uint64_t{prod.w[2 * i + 1]} << 32) | prod.w[2 * i]);
        }
    }
}

TEST(Uint256Test, ModularArithmeticMatchesReference) {
    const auto ops = operands();
    for (size_t i = 0; i < ops.size(); ++i) {
        for (size_t j = 0; j < ops.size(); ++j) {
            for (size_t k = (i + j) % 5; k < ops.size(); k += 5) {
                const uint256 &a = ops[i], &b = ops[j], &m = ops[k];
                EXPECT_EQ(addmod(a, b, m), ref_addmod(a, b, m)) << i << " " << j << " " << k;
                EXPECT_EQ(mulmod(a, b, m), ref_mulmod(a, b, m)) << i << " " << j << " " << k;
            }
        }
    }
}

TEST(Uint256Test, ShiftsAndBytesMatchReference) {
    const auto ops = operands();
    std::vector<uint256> amounts = {
        0,   1, 7, 8, 31, 32, 63, 64, 65, 127, 128, 129, 191, 192, 200, 254, 255, 256, 257, 1000, uint256{0, 1, 0, 0},
        kMax};
    for (const auto& x : ops) {
        for (const auto& n : amounts) {
            EXPECT_EQ(x << n, ref_shift(x, n, -1, false));
            EXPECT_EQ(x >> n, ref_shift(x, n, +1, false));
            EXPECT_EQ(sar(x, n), ref_shift(x, n, +1, true));
            if (n.fits64()) {
                EXPECT_EQ(shl(x, n.w[0]), x << n);
                EXPECT_EQ(shr(x, n.w[0]), x >> n);
            }
            EXPECT_EQ(signextend(n, x), ref_signextend(n, x));
            EXPECT_EQ(byte(n, x), ref_byte(n, x));
        }
        for (uint64_t b = 0; b < 34; ++b) {
            EXPECT_EQ(signextend(b, x), ref_signextend(b, x)) << b;
            EXPECT_EQ(byte(b, x), ref_byte(b, x)) << b;
        }
    }
}

TEST(Uint256Test, ExpMatchesReference) {
    const auto ops = operands();
    for (size_t i = 0; i < ops.size(); ++i)
        for (size_t j = i % 3; j < ops.size(); j += 3) EXPECT_EQ(exp(ops[i], ops[j]), ref_exp(ops[i], ops[j]));
}

// ---------------------------------------------------------------------------------------------------------
// The edge cases the Yellow Paper singles out.

TEST(Uint256Test, DivisionByZeroIsZero) {
    for (const auto& a : {uint256{0}, uint256{1}, kMax, kMin}) {
        EXPECT_EQ(a / 0, uint256{0});
        EXPECT_EQ(a % 0, uint256{0});
        EXPECT_EQ(sdiv(a, 0), uint256{0});
        EXPECT_EQ(smod(a, 0), uint256{0});
        EXPECT_EQ(addmod(a, kMax, 0), uint256{0});
        EXPECT_EQ(mulmod(a, kMax, 0), uint256{0});
    }
}

TEST(Uint256Test, SignedDivisionEdges) {
    EXPECT_EQ(sdiv(kMin, kMinusOne), kMin);  // overflow wraps: -2^255 / -1 = -2^255
    EXPECT_EQ(smod(kMin, kMinusOne), uint256{0});
    EXPECT_EQ(sdiv(uint256{7}, -uint256{2}), -uint256{3});  // truncates toward zero
    EXPECT_EQ(sdiv(-uint256{7}, uint256{2}), -uint256{3});
    EXPECT_EQ(sdiv(-uint256{7}, -uint256{2}), uint256{3});
    // SMOD takes the dividend's sign.
    EXPECT_EQ(smod(-uint256{7}, uint256{3}), -uint256{1});
    EXPECT_EQ(smod(uint256{7}, -uint256{3}), uint256{1});
    EXPECT_EQ(smod(-uint256{7}, -uint256{3}), -uint256{1});
    EXPECT_EQ(smod(-uint256{8}, uint256{3}), -uint256{2});
    EXPECT_TRUE(is_negative(kMin));
    EXPECT_FALSE(is_negative(kMin - 1));
    EXPECT_TRUE(slt(kMin, uint256{0}));
    EXPECT_TRUE(slt(kMinusOne, uint256{0}));
    EXPECT_TRUE(sgt(uint256{1}, kMinusOne));
}

// Pairs that drive Knuth's Algorithm D through its rare "add back" step and its q-hat correction, found by
// simulating the algorithm on 64-bit limbs (gen: python; checked here against Python's results).
TEST(Uint256Test, DivisionAddBackCases) {
    struct Case {
        const char *u, *v, *q, *r;
    };
    const Case cases[] = {
        {"0xfffffffffffffffd400000000000000040000000000000007fffffffffffffff",
         "0xfffffffffffffffd40000000000000007fffffffffffffff8000000000000001", "0x0",
         "0xfffffffffffffffd400000000000000040000000000000007fffffffffffffff"},
        {"0xffffffffffffffff000000000000000080000000000000000000000000000002",
         "0x3000000000000000000000000000000037ffffffffffffffe", "0x5555555555555554",
         "0x2ffffffffffffffff555555555555555aaaaaaaaaaaaaaaaa"},
        {"0xffffffffffffffff8000000000000001ffffffffffffffff8000000000000000", "0x100000000000000000000000000000001",
         "0xffffffffffffffff8000000000000000", "0x100000000000000000000000000000000"},
        {"0x8000000000000001ffffffffffffffff7ffffffffffffffe4000000000000000", "0x27ffffffffffffffffffffffffffffffe",
         "0x3333333333333333ffffffffffffffff", "0x266666666666666663ffffffffffffffe"},
        {"0x2000000000000000100000000000000000000000000000001", "0x100000000000000008000000000000000ffffffffffffffff",
         "0x1", "0x100000000000000007fffffffffffffff0000000000000002"},
        {"0xfffffffffffffffd80000000000000000000000000000000fffffffffffffffd",
         "0xfffffffffffffffd80000000000000008000000000000001", "0xffffffffffffffff",
         "0xfffffffffffffffd00000000000000007ffffffffffffffe"},
        {"0xfffffffffffffffdfffffffffffffffd00000000000000037fffffffffffffff",
         "0x1000000000000000100000000000000017fffffffffffffff", "0xfffffffffffffffc",
         "0xffffffffffffffff800000000000000a7ffffffffffffffb"},
        {"0x7fffffffffffffff0000000000000003fffffffffffffffd0000000000000003",
         "0x800000000000000180000000000000000000000000000000", "0xfffffffffffffffb",
         "0xb7ffffffffffffffd0000000000000003"},
        {"0xfffffffffffffffe8000000000000000fffffffffffffffe7fffffffffffffff", "0x80000000000000018000000000000001",
         "0x1fffffffffffffff70000000000000018", "0x7fffffffffffffe37fffffffffffffe7"},
        {"0xfffffffffffffffffffffffffffffffe00000000000000024000000000000000", "0x20000000000000002",
         "0x7fffffffffffffff7fffffffffffffff8000000000000001", "0x13ffffffffffffffe"},
    };
    for (const auto& c : cases) {
        const auto d = udivrem(h(c.u), h(c.v));
        EXPECT_EQ(d.quot, h(c.q)) << c.u << " / " << c.v;
        EXPECT_EQ(d.rem, h(c.r)) << c.u << " % " << c.v;
        EXPECT_EQ(ref_div(h(c.u), h(c.v)), h(c.q));
    }
}

TEST(Uint256Test, ModularWithWideIntermediates) {
    // (2^256 - 1) + (2^256 - 1) overflows 256 bits; the 257-bit sum is reduced exactly.
    EXPECT_EQ(addmod(kMax, kMax, kMax), uint256{0});
    EXPECT_EQ(addmod(kMax, uint256{1}, uint256{10}), uint256{6});  // 2^256 mod 10 = 6
    // 2^256 = 2 mod 7 (2^3 = 1 mod 7, 256 = 3 * 85 + 1), so 2 * (2^256 - 1) = 2 * 1 = 2 mod 7.
    EXPECT_EQ(addmod(kMax, kMax, uint256{7}), uint256{2});
    // (2^256 - 1)^2 mod (2^256 - 2) = 1.
    EXPECT_EQ(mulmod(kMax, kMax, kMax - 1), uint256{1});
    EXPECT_EQ(mulmod(kMax, kMax, kMax), uint256{0});
    EXPECT_EQ(mulmod(kMin, uint256{2}, kMax), uint256{1});  // 2^256 mod (2^256 - 1)
    EXPECT_EQ(mulmod(uint256{12}, uint256{12}, uint256{1}), uint256{0});
}

TEST(Uint256Test, ExpEdges) {
    EXPECT_EQ(exp(0, 0), uint256{1});
    EXPECT_EQ(exp(0, 5), uint256{0});
    EXPECT_EQ(exp(2, 255), kMin);
    EXPECT_EQ(exp(2, 256), uint256{0});
    EXPECT_EQ(exp(kMax, 2), uint256{1});
    EXPECT_EQ(exp(kMax, 3), kMax);
    EXPECT_EQ(exp(3, kMax), ref_exp(3, kMax));
    EXPECT_EQ(exp(10, 18), uint256{1000000000000000000ULL});
}

TEST(Uint256Test, SignExtendByteAndShiftEdges) {
    EXPECT_EQ(signextend(0, 0xff), kMax);
    EXPECT_EQ(signextend(0, 0x7f), uint256{0x7f});
    EXPECT_EQ(signextend(0, 0x1ff), kMax);  // bits above the byte are replaced
    EXPECT_EQ(signextend(1, 0x8000), kMax - 0x7fff);
    EXPECT_EQ(signextend(30, kMax >> 9), kMax >> 9);
    EXPECT_EQ(signextend(31, 0xff), uint256{0xff});
    EXPECT_EQ(signextend(kMax, 0xff), uint256{0xff});
    EXPECT_EQ(byte(0, kMin), uint256{0x80});
    EXPECT_EQ(byte(31, uint256{0x1234}), uint256{0x34});
    EXPECT_EQ(byte(30, uint256{0x1234}), uint256{0x12});
    EXPECT_EQ(byte(32, kMax), uint256{0});
    EXPECT_EQ(byte(kMax, kMax), uint256{0});
    EXPECT_EQ(sar(kMinusOne, 1), kMinusOne);
    EXPECT_EQ(sar(kMin, 255), kMinusOne);
    EXPECT_EQ(sar(kMin, 256), kMinusOne);
    EXPECT_EQ(sar(kMin, kMax), kMinusOne);
    EXPECT_EQ(sar(kMin - 1, 256), uint256{0});
    EXPECT_EQ(sar(-uint256{16}, 2), -uint256{4});
    EXPECT_EQ(sar(-uint256{17}, 2), -uint256{5});  // rounds toward minus infinity
    EXPECT_EQ(kMax << uint256{256}, uint256{0});
    EXPECT_EQ(kMax >> uint256{256}, uint256{0});
    EXPECT_EQ(kMax << uint256(0, 1, 0, 0), uint256{0});
    EXPECT_EQ(uint256{1} << 255, kMin);
    EXPECT_EQ(shl(kMax, 300), uint256{0});
    EXPECT_EQ(shr(kMax, 300), uint256{0});
}

TEST(Uint256Test, BitwiseAndCounting) {
    const uint256 a{0xf0f0, 1, 2, 3}, b{0x0ff0, 3, 0, 0x8000000000000000ULL};
    EXPECT_EQ(a & b, uint256(0x00f0, 1, 0, 0));
    EXPECT_EQ(a | b, uint256(0xfff0, 3, 2, 0x8000000000000003ULL));
    EXPECT_EQ(a ^ b, uint256(0xff00, 2, 2, 0x8000000000000003ULL));
    EXPECT_EQ(~uint256{0}, kMax);
    EXPECT_EQ(-uint256{1}, kMax);
    EXPECT_EQ(clz(uint256{0}), 256u);
    EXPECT_EQ(clz(uint256{1}), 255u);
    EXPECT_EQ(clz(kMin), 0u);
    EXPECT_EQ(clz(uint256{0, 1, 0, 0}), 191u);
    EXPECT_EQ(count_significant_bytes(uint256{0}), 0u);
    EXPECT_EQ(count_significant_bytes(uint256{0xff}), 1u);
    EXPECT_EQ(count_significant_bytes(uint256{0x100}), 2u);
    EXPECT_EQ(count_significant_bytes(kMax), 32u);
    bool carry = false;
    EXPECT_EQ(add_with_carry(kMax, 1, carry), uint256{0});
    EXPECT_TRUE(carry);
    EXPECT_EQ(add_with_carry(kMax - 1, 1, carry), kMax);
    EXPECT_FALSE(carry);
    EXPECT_TRUE(uint256(0, 0, 0, 1) > uint256(~0ull, ~0ull, ~0ull, 0));
    EXPECT_TRUE(uint256{5}.fits64());
    EXPECT_FALSE(uint256(0, 1, 0, 0).fits64());
    EXPECT_FALSE(static_cast<bool>(uint256{}));
    EXPECT_TRUE(static_cast<bool>(uint256(0, 0, 0, 1)));
    uint256 x = 10;
    x += 5;
    x -= 3;
    x *= 4;
    x /= 6;
    x %= 5;
    x <<= 8;
    x >>= 4;
    x |= 1;
    x &= 0xff;
    x ^= 0x10;
    EXPECT_EQ(x, uint256{0x21});  // ((((10 + 5 - 3) * 4 / 6) % 5) << 8 >> 4 | 1) & 0xff ^ 0x10
}

TEST(Uint256Test, ConstexprEvaluation) {
    static_assert(uint256{6} * uint256{7} == uint256{42});
    static_assert(udivrem(uint256{100}, uint256{7}).rem == uint256{2});
    static_assert(sdiv(-uint256{9}, uint256{2}) == -uint256{4});
    static_assert(exp(uint256{2}, uint256{10}) == uint256{1024});
    static_assert(mulmod(uint256::max(), uint256::max(), uint256{12}) == uint256{9});
    SUCCEED();
}

TEST(Uint256Test, BigEndianConversions) {
    const uint256 v = h("0x0102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f20");
    uint8_t buf[32];
    store_be(buf, v);
    for (int i = 0; i < 32; ++i) EXPECT_EQ(buf[i], i + 1);
    EXPECT_EQ(load_be32(buf), v);
    EXPECT_EQ(to_hex(to_be_bytes(v)), "0102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f20");
    EXPECT_EQ(to_hex(to_be_compact(uint256{0x1234})), "1234");
    EXPECT_TRUE(to_be_compact(uint256{0}).empty());
    const uint8_t short_in[] = {0x12, 0x34};
    EXPECT_EQ(load_be({short_in, 2}), uint256{0x1234});
    EXPECT_EQ(load_be({}), uint256{0});
    bytes long_in(40, 0xaa);
    long_in.back() = 0x01;
    EXPECT_EQ(load_be(long_in), load_be32(long_in.data() + 8));  // keeps the last 32 bytes
}

TEST(Uint256Test, StringConversions) {
    EXPECT_EQ(to_string(uint256{0}), "0");
    EXPECT_EQ(to_string(uint256{10000000000000000000ULL}), "10000000000000000000");
    EXPECT_EQ(to_string(uint256(0, 1, 0, 0)), "18446744073709551616");
    EXPECT_EQ(to_string(kMax), "115792089237316195423570985008687907853269984665640564039457584007913129639935");
    EXPECT_EQ(to_string(exp(10, 38)), "100000000000000000000000000000000000000");
    EXPECT_EQ(to_hex_quantity(uint256{0}), "0x0");
    EXPECT_EQ(to_hex_quantity(uint256{0x1f}), "0x1f");
    EXPECT_EQ(to_hex_quantity(kMin), "0x8" + std::string(63, '0'));
    EXPECT_EQ(parse_uint256("0").value(), uint256{0});
    EXPECT_EQ(parse_uint256("0x0").value(), uint256{0});
    EXPECT_EQ(parse_uint256("0xABCdef").value(), uint256{0xabcdef});
    EXPECT_EQ(parse_uint256("0x" + std::string(70, '0') + "1").value(), uint256{1});
    EXPECT_EQ(parse_uint256(to_string(kMax)).value(), kMax);
    EXPECT_FALSE(parse_uint256("115792089237316195423570985008687907853269984665640564039457584007913129639936"));
    EXPECT_FALSE(parse_uint256("0x1" + std::string(64, '0')));
    EXPECT_FALSE(parse_uint256(""));
    EXPECT_FALSE(parse_uint256("0x"));
    EXPECT_FALSE(parse_uint256("12a"));
    EXPECT_FALSE(parse_uint256("0xg"));
    EXPECT_FALSE(parse_uint256("-1"));
    for (const auto& v : operands()) {
        EXPECT_EQ(parse_uint256(to_string(v)).value(), v);
        EXPECT_EQ(parse_uint256(to_hex_quantity(v)).value(), v);
    }
}
