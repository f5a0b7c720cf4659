#include "vm/precompiles/bn254.hpp"

#include <cstring>

namespace swarm::vm::bn254 {

std::string_view to_string(Bn254Error e) noexcept {
    switch (e) {
        case Bn254Error::kCoordinateNotInField:
            return "coordinate not below the field modulus";
        case Bn254Error::kNotOnCurve:
            return "point not on curve";
        case Bn254Error::kNotInSubgroup:
            return "G2 point not in the order-r subgroup";
        case Bn254Error::kBadLength:
            return "pairing input length not a multiple of 192";
    }
    return "unknown bn254 error";
}

namespace {

// The twist coefficient b' = 3 / (9 + i) (EIP-197).
constexpr Fp2 kTwistB =
    detail::fp2_raw({0x3267e6dc24a138e5ULL, 0xb5b4c5e559dbefa3ULL, 0x81be18991be06ac3ULL, 0x2b149d40ceb8aaaeULL},
                    {0xe4a2bd0685c315d2ULL, 0xa74fa084e52d1852ULL, 0xcd2cafadeed8fdf4ULL, 0x009713b03af0fed4ULL});
constexpr Fp kCurveB = Fp::from_u64(3);

// 6u + 2 = 0x19d797039be763ba8 in non-adjacent form, least significant digit first. The Miller loop of the
// optimal ate pairing runs over these digits (a -1 digit adds -Q, which is as cheap as adding Q).
constexpr std::array<int8_t, 66> kAteLoopNaf = [] {
    std::array<int8_t, 66> naf{};
    u128 n = (u128{1} << 64) | 0x9d797039be763ba8ULL;  // 6u + 2
    for (size_t i = 0; n != 0; ++i) {
        int8_t d = 0;
        if (n & 1) {
            d = static_cast<int8_t>(2 - static_cast<int>(n & 3));
            n = d == 1 ? n - 1 : n + 1;
        }
        naf[i] = d;
        n >>= 1;
    }
    return naf;
}();
static_assert(kAteLoopNaf.back() == 1, "the Miller loop starts below the leading NAF digit");

// ---- Jacobian group law, generic over Fp (G1) and Fp2 (the twist); both curves have a = 0. ----------------

template <class F>
Jacobian<F> to_jacobian(const Affine<F>& a) noexcept {
    if (a.infinity) return {};
    return {a.x, a.y, F::one()};
}

template <class F>
Affine<F> to_affine(const Jacobian<F>& p) noexcept {
    if (p.is_infinity()) return {};
    const F zi = inv(p.z);
    const F zi2 = sqr(zi);
    return {p.x * zi2, p.y * zi2 * zi, false};
}

// dbl-2009-l (a = 0).
template <class F>
Jacobian<F> jac_dbl(const Jacobian<F>& p) noexcept {
    if (p.is_infinity()) return p;
    const F a = sqr(p.x);
    const F b = sqr(p.y);
    const F c = sqr(b);
    const F d = dbl(sqr(p.x + b) - a - c);
    const F e = dbl(a) + a;
    const F f = sqr(e);
    const F x3 = f - dbl(d);
    const F y3 = e * (d - x3) - dbl(dbl(dbl(c)));
    const F z3 = dbl(p.y * p.z);
    return {x3, y3, z3};
}

// add-2007-bl, made complete by falling back to doubling (p == q) and infinity (p == -q).
template <class F>
Jacobian<F> jac_add(const Jacobian<F>& p, const Jacobian<F>& q) noexcept {
    if (p.is_infinity()) return q;
    if (q.is_infinity()) return p;
    const F z1z1 = sqr(p.z);
    const F z2z2 = sqr(q.z);
    const F u1 = p.x * z2z2;
    const F u2 = q.x * z1z1;
    const F s1 = p.y * q.z * z2z2;
    const F s2 = q.y * p.z * z1z1;
    const F h = u2 - u1;
    const F rr = s2 - s1;
    if (h.is_zero()) {
        if (rr.is_zero()) return jac_dbl(p);
        return {};
    }
    const F i = sqr(dbl(h));
    const F j = h * i;
    const F r2 = dbl(rr);
    const F v = u1 * i;
    const F x3 = sqr(r2) - j - dbl(v);
    const F y3 = r2 * (v - x3) - dbl(s1 * j);
    const F z3 = (sqr(p.z + q.z) - z1z1 - z2z2) * h;
    return {x3, y3, z3};
}

// madd-2007-bl: p + q with q affine (z = 1), complete like jac_add.
template <class F>
Jacobian<F> jac_add_mixed(const Jacobian<F>& p, const Affine<F>& q) noexcept {
    if (q.infinity) return p;
    if (p.is_infinity()) return to_jacobian(q);
    const F z1z1 = sqr(p.z);
    const F u2 = q.x * z1z1;
    const F s2 = q.y * p.z * z1z1;
    const F h = u2 - p.x;
    const F rr = s2 - p.y;
    if (h.is_zero()) {
        if (rr.is_zero()) return jac_dbl(p);
        return {};
    }
    const F hh = sqr(h);
    const F i = dbl(dbl(hh));
    const F j = h * i;
    const F r2 = dbl(rr);
    const F v = p.x * i;
    const F x3 = sqr(r2) - j - dbl(v);
    const F y3 = r2 * (v - x3) - dbl(p.y * j);
    const F z3 = sqr(p.z + h) - z1z1 - hh;
    return {x3, y3, z3};
}

// Non-adjacent form of a 256-bit scalar, least significant digit first (at most 257 digits, about a third of
// them non-zero). Returns the number of digits.
struct Naf {
    std::array<int8_t, 257> digits{};
    size_t size = 0;
};

constexpr Naf to_naf(const Limbs& k) noexcept {
    Naf naf;
    uint64_t w[5] = {k[0], k[1], k[2], k[3], 0};
    while ((w[0] | w[1] | w[2] | w[3] | w[4]) != 0) {
        int8_t d = 0;
        if (w[0] & 1) {
            d = (w[0] & 2) ? -1 : 1;
            if (d == 1) {
                w[0] -= 1;
            } else {
                for (auto& limb : w)
                    if (++limb != 0) break;
            }
        }
        naf.digits[naf.size++] = d;
        for (int i = 0; i < 4; ++i) w[i] = (w[i] >> 1) | (w[i + 1] << 63);
        w[4] >>= 1;
    }
    return naf;
}

// k * p by signed double-and-add over the NAF of k, with mixed additions of +-p.
template <class F>
Jacobian<F> jac_mul_naf(const Affine<F>& p, const Naf& naf) noexcept {
    const Affine<F> neg{p.x, -p.y, p.infinity};
    Jacobian<F> r{};
    for (size_t i = naf.size; i-- > 0;) {
        r = jac_dbl(r);
        if (naf.digits[i] > 0) r = jac_add_mixed(r, p);
        if (naf.digits[i] < 0) r = jac_add_mixed(r, neg);
    }
    return r;
}

constexpr Naf kGroupOrderNaf = to_naf(kGroupOrder);

// ---- Miller loop ---------------------------------------------------------------------------------------
//
// Q' = (x', y') on the twist maps to Q = (x' w^2, y' w^3) on E(Fp12). The line through T and Q evaluated at
// P = (xp, yp) is yp - lambda' xp w + (lambda' x_T' - y_T') w^3 with lambda' the slope on the twist, which is
// sparse: l0 at w^0, l1 at w^1, l2 at w^3 (= v w). Factors in Fp2 are dropped: the final exponentiation
// maps every element of a proper subfield to 1.

struct Line {
    Fp2 l0, l1, l2;
};

// T <- 2T and the tangent at T, scaled by 2 Y Z^3 to stay projective:
// l0 = Z3 Z^2 yp, l1 = -3 X^2 Z^2 xp, l2 = 3 X^3 - 2 Y^2, where Z3 = 2 Y Z.
Line doubling_step(G2& t, const Fp& xp_neg, const Fp& yp) noexcept {
    const Fp2 a = sqr(t.x);
    const Fp2 b = sqr(t.y);
    const Fp2 c = sqr(b);
    const Fp2 d = dbl(sqr(t.x + b) - a - c);
    const Fp2 e = dbl(a) + a;
    const Fp2 zz = sqr(t.z);
    const Fp2 x3 = sqr(e) - dbl(d);
    const Fp2 y3 = e * (d - x3) - dbl(dbl(dbl(c)));
    const Fp2 z3 = dbl(t.y * t.z);
    const Line line{z3 * zz * yp, e * zz * xp_neg, e * t.x - dbl(b)};
    t = {x3, y3, z3};
    return line;
}

// T <- T + Q (Q affine) and the chord through them, scaled by Z3 = Z H:
// l0 = Z3 yp, l1 = -R xp, l2 = R xq - Z3 yq, with H = xq Z^2 - X and R = yq Z^3 - Y.
Line addition_step(G2& t, const Fp2& xq, const Fp2& yq, const Fp& xp_neg, const Fp& yp) noexcept {
    const Fp2 zz = sqr(t.z);
    const Fp2 h = xq * zz - t.x;
    const Fp2 r = yq * zz * t.z - t.y;
    const Fp2 hh = sqr(h);
    const Fp2 hhh = hh * h;
    const Fp2 v = t.x * hh;
    const Fp2 x3 = sqr(r) - hhh - dbl(v);
    const Fp2 y3 = r * (v - x3) - t.y * hhh;
    const Fp2 z3 = t.z * h;
    const Line line{z3 * yp, r * xp_neg, r * xq - z3 * yq};
    t = {x3, y3, z3};
    return line;
}

// pi(Q') on the twist: (conj(x') xi^((p-1)/3), conj(y') xi^((p-1)/2)).
G2Affine twist_frobenius(const G2Affine& q) noexcept {
    return {conj(q.x) * detail::kFrobenius[2], conj(q.y) * detail::kFrobenius[3], q.infinity};
}

struct PairState {
    Fp xp_neg, yp;
    G2Affine q;
    G2 t;
};

constexpr size_t kMaxBatch = 16;

// The product over the batch of f_{6u+2,Q}(P) * l_{T,pi(Q)}(P) * l_{T+pi(Q),-pi^2(Q)}(P).
Fp12 miller_loop_batch(std::span<PairState> pairs) noexcept {
    for (auto& s : pairs) s.t = to_jacobian(s.q);
    Fp12 f = Fp12::one();
    for (int i = static_cast<int>(kAteLoopNaf.size()) - 2; i >= 0; --i) {
        f = sqr(f);
        for (auto& s : pairs) {
            const Line l = doubling_step(s.t, s.xp_neg, s.yp);
            f = mul_by_line(f, l.l0, l.l1, l.l2);
        }
        const int8_t digit = kAteLoopNaf[static_cast<size_t>(i)];
        if (digit == 0) continue;
        for (auto& s : pairs) {
            const Fp2 yq = digit > 0 ? s.q.y : -s.q.y;
            const Line l = addition_step(s.t, s.q.x, yq, s.xp_neg, s.yp);
            f = mul_by_line(f, l.l0, l.l1, l.l2);
        }
    }
    for (auto& s : pairs) {
        const G2Affine q1 = twist_frobenius(s.q);
        const G2Affine q2 = twist_frobenius(q1);
        Line l = addition_step(s.t, q1.x, q1.y, s.xp_neg, s.yp);
        f = mul_by_line(f, l.l0, l.l1, l.l2);
        l = addition_step(s.t, q2.x, -q2.y, s.xp_neg, s.yp);
        f = mul_by_line(f, l.l0, l.l1, l.l2);
    }
    return f;
}

// Collects pairs and runs their Miller loops in batches of up to kMaxBatch, which share the squarings of f;
// the batches' Miller values multiply, so one final exponentiation follows.
class MillerAccumulator {
  public:
    void add(const G1Affine& p, const G2Affine& q) noexcept {
        if (p.infinity || q.infinity) return;
        batch_[n_++] = PairState{-p.x, p.y, q, {}};
        any_ = true;
        if (n_ == kMaxBatch) flush();
    }
    bool empty() const noexcept { return !any_; }
    Fp12 finish() noexcept {
        flush();
        return f_;
    }

  private:
    void flush() noexcept {
        if (n_ == 0) return;
        // The batches' Miller values multiply (the loop's squarings must not reach the earlier batches).
        f_ = f_ * miller_loop_batch(std::span<PairState>(batch_.data(), n_));
        n_ = 0;
    }
    Fp12 f_ = Fp12::one();
    std::array<PairState, kMaxBatch> batch_{};
    size_t n_ = 0;
    bool any_ = false;
};

// Granger-Scott squaring for elements of the cyclotomic subgroup (norm 1 over Fp6 and Fp4), which is what the
// hard part of the final exponentiation works on. View a = sum g_k w^k and group the coefficients into the
// three Fp4 = Fp2[w^3] elements (g0, g3), (g4, g1), (g2, g5).
Fp12 cyclotomic_sqr(const Fp12& a) noexcept {
    const auto fp4_sqr = [](const Fp2& x, const Fp2& y, Fp2& out0, Fp2& out1) {
        // (x + y s)^2 with s^2 = xi: x^2 + xi y^2 + 2 x y s.
        const Fp2 t0 = sqr(x);
        const Fp2 t1 = sqr(y);
        out0 = mul_by_xi(t1) + t0;
        out1 = sqr(x + y) - t0 - t1;
    };
    Fp2 t0, t1, t2, t3, t4, t5;
    fp4_sqr(a.c0.c0, a.c1.c1, t0, t1);
    fp4_sqr(a.c1.c0, a.c0.c2, t2, t3);
    fp4_sqr(a.c0.c1, a.c1.c2, t4, t5);
    Fp12 r;
    // c0 coefficients: 3 t - 2 g; c1 coefficients: 3 t + 2 g (with the xi twist on one of them).
    r.c0.c0 = dbl(t0 - a.c0.c0) + t0;
    r.c0.c1 = dbl(t2 - a.c0.c1) + t2;
    r.c0.c2 = dbl(t4 - a.c0.c2) + t4;
    const Fp2 t3x = mul_by_xi(t5);
    r.c1.c0 = dbl(t3x + a.c1.c0) + t3x;
    r.c1.c1 = dbl(t1 + a.c1.c1) + t1;
    r.c1.c2 = dbl(t3 + a.c1.c2) + t3;
    return r;
}

// a^u on the cyclotomic subgroup (u = 0x44e992b44a6909f1, 63 bits).
Fp12 cyclotomic_exp_by_u(const Fp12& a) noexcept {
    Fp12 r = a;
    for (int i = 61; i >= 0; --i) {
        r = cyclotomic_sqr(r);
        if ((kCurveU >> i) & 1) r = r * a;
    }
    return r;
}

// f^((p^12 - 1) / r). Easy part f^((p^6 - 1)(p^2 + 1)), then the hard part (p^4 - p^2 + 1) / r written in
// base p with coefficients polynomial in u (Devegili, Scott, Dahab: lambda_3 = 1, lambda_2 = 6u^2 + 1,
// lambda_1 = -36u^3 - 18u^2 - 12u + 1, lambda_0 = -36u^3 - 30u^2 - 18u - 2), evaluated with the addition
// chain of Scott et al., "On the final exponentiation for calculating pairings on ordinary elliptic curves".
Fp12 final_exponentiation(const Fp12& f) noexcept {
    Fp12 t = conj(f) * inv(f);
    t = frobenius(frobenius(t)) * t;

    const Fp12 fu = cyclotomic_exp_by_u(t);
    const Fp12 fu2 = cyclotomic_exp_by_u(fu);
    const Fp12 fu3 = cyclotomic_exp_by_u(fu2);
    const Fp12 fp1 = frobenius(t);
    const Fp12 fp2 = frobenius(fp1);
    const Fp12 fp3 = frobenius(fp2);

    const Fp12 y0 = fp1 * fp2 * fp3;
    const Fp12 y1 = conj(t);
    const Fp12 y2 = frobenius(frobenius(fu2));
    const Fp12 y3 = conj(frobenius(fu));
    const Fp12 y4 = conj(fu * frobenius(fu2));
    const Fp12 y5 = conj(fu2);
    const Fp12 y6 = conj(fu3 * frobenius(fu3));

    Fp12 t0 = cyclotomic_sqr(y6) * y4 * y5;
    Fp12 t1 = y3 * y5 * t0;
    t0 = t0 * y2;
    t1 = cyclotomic_sqr(cyclotomic_sqr(t1) * t0);
    t0 = t1 * y1;
    t1 = t1 * y0;
    t0 = cyclotomic_sqr(t0);
    return t1 * t0;
}

// ---- wire format -----------------------------------------------------------------------------------------

Limbs load_be256(const uint8_t* in) noexcept {
    Limbs r{};
    for (int i = 0; i < 4; ++i) {
        uint64_t w = 0;
        for (int j = 0; j < 8; ++j) w = (w << 8) | in[8 * (3 - i) + j];
        r[static_cast<size_t>(i)] = w;
    }
    return r;
}

void store_be256(const Limbs& v, uint8_t* out) noexcept {
    for (int i = 0; i < 4; ++i) {
        const uint64_t w = v[static_cast<size_t>(3 - i)];
        for (int j = 0; j < 8; ++j) out[8 * i + j] = static_cast<uint8_t>(w >> (56 - 8 * j));
    }
}

Result<Fp, Bn254Error> decode_fp(const uint8_t* in32) noexcept {
    const Limbs raw = load_be256(in32);
    if (!detail::less(raw, kModulus)) return fail(Bn254Error::kCoordinateNotInField);
    return Fp::from_raw(raw);
}

}  // namespace

// ---- public --------------------------------------------------------------------------------------------

G1Affine g1_generator() noexcept {
    return {Fp::from_u64(1), Fp::from_u64(2), false};
}

G2Affine g2_generator() noexcept {
    return {
        detail::fp2_raw({0x46debd5cd992f6edULL, 0x674322d4f75edaddULL, 0x426a00665e5c4479ULL, 0x1800deef121f1e76ULL},
                        {0x97e485b7aef312c2ULL, 0xf1aa493335a9e712ULL, 0x7260bfb731fb5d25ULL, 0x198e9393920d483aULL}),
        detail::fp2_raw({0x4ce6cc0166fa7daaULL, 0xe3d1e7690c43d37bULL, 0x4aab71808dcb408fULL, 0x12c85ea5db8c6debULL},
                        {0x55acdadcd122975bULL, 0xbc4b313370b38ef3ULL, 0xec9e99ad690c3395ULL, 0x090689d0585ff075ULL}),
        false};
}

bool on_curve(const G1Affine& p) noexcept {
    if (p.infinity) return true;
    return sqr(p.y) == sqr(p.x) * p.x + kCurveB;
}

bool on_curve(const G2Affine& q) noexcept {
    if (q.infinity) return true;
    return sqr(q.y) == sqr(q.x) * q.x + kTwistB;
}

bool in_g2_subgroup(const G2Affine& q) noexcept {
    // The twist has order r * c with a large cofactor c, so membership needs r * Q = O.
    return jac_mul_naf(q, kGroupOrderNaf).is_infinity();
}

G1Affine g1_add(const G1Affine& a, const G1Affine& b) noexcept {
    return to_affine(jac_add(to_jacobian(a), to_jacobian(b)));
}

G1Affine g1_mul(const G1Affine& a, const Limbs& k) noexcept {
    return to_affine(jac_mul_naf(a, to_naf(k)));
}

G2Affine g2_mul(const G2Affine& a, const Limbs& k) noexcept {
    return to_affine(jac_mul_naf(a, to_naf(k)));
}

G1Affine g1_neg(const G1Affine& a) noexcept {
    return {a.x, -a.y, a.infinity};
}

G2Affine g2_neg(const G2Affine& a) noexcept {
    return {a.x, -a.y, a.infinity};
}

Fp12 multi_pairing(std::span<const G1Affine> ps, std::span<const G2Affine> qs) noexcept {
    MillerAccumulator acc;
    const size_t count = ps.size() < qs.size() ? ps.size() : qs.size();
    for (size_t i = 0; i < count; ++i) acc.add(ps[i], qs[i]);
    return final_exponentiation(acc.finish());
}

Result<G1Affine, Bn254Error> decode_g1(const uint8_t* in64) noexcept {
    auto x = decode_fp(in64);
    if (!x) return fail(x.error());
    auto y = decode_fp(in64 + 32);
    if (!y) return fail(y.error());
    if (x->is_zero() && y->is_zero()) return G1Affine{};
    const G1Affine p{*x, *y, false};
    if (!on_curve(p)) return fail(Bn254Error::kNotOnCurve);
    return p;
}

Result<G2Affine, Bn254Error> decode_g2(const uint8_t* in128) noexcept {
    Fp c[4];
    for (int i = 0; i < 4; ++i) {
        auto v = decode_fp(in128 + 32 * i);
        if (!v) return fail(v.error());
        c[i] = *v;
    }
    // EIP-197: x = c[0] * i + c[1], y = c[2] * i + c[3].
    const Fp2 x{c[1], c[0]};
    const Fp2 y{c[3], c[2]};
    if (x.is_zero() && y.is_zero()) return G2Affine{};
    const G2Affine q{x, y, false};
    if (!on_curve(q)) return fail(Bn254Error::kNotOnCurve);
    if (!in_g2_subgroup(q)) return fail(Bn254Error::kNotInSubgroup);
    return q;
}

std::array<uint8_t, 64> encode_g1(const G1Affine& p) noexcept {
    std::array<uint8_t, 64> out{};
    if (p.infinity) return out;
    store_be256(p.x.raw(), out.data());
    store_be256(p.y.raw(), out.data() + 32);
    return out;
}

Result<std::array<uint8_t, 64>, Bn254Error> ecadd(bytes_view input) noexcept {
    uint8_t buf[128]{};
    if (!input.empty()) std::memcpy(buf, input.data(), input.size() < sizeof buf ? input.size() : sizeof buf);
    auto a = decode_g1(buf);
    if (!a) return fail(a.error());
    auto b = decode_g1(buf + 64);
    if (!b) return fail(b.error());
    return encode_g1(g1_add(*a, *b));
}

Result<std::array<uint8_t, 64>, Bn254Error> ecmul(bytes_view input) noexcept {
    uint8_t buf[96]{};
    if (!input.empty()) std::memcpy(buf, input.data(), input.size() < sizeof buf ? input.size() : sizeof buf);
    auto a = decode_g1(buf);
    if (!a) return fail(a.error());
    return encode_g1(g1_mul(*a, load_be256(buf + 64)));
}

Result<bool, Bn254Error> ecpairing(bytes_view input) noexcept {
    constexpr size_t kPairSize = 192;
    if (input.size() % kPairSize != 0) return fail(Bn254Error::kBadLength);
    // Any invalid point fails the whole call; pairs with a point at infinity contribute 1.
    MillerAccumulator acc;
    for (size_t off = 0; off < input.size(); off += kPairSize) {
        auto p = decode_g1(input.data() + off);
        if (!p) return fail(p.error());
        auto q = decode_g2(input.data() + off + 64);
        if (!q) return fail(q.error());
        acc.add(*p, *q);
    }
    if (acc.empty()) return true;
    return final_exponentiation(acc.finish()) == Fp12::one();
}

}  // namespace swarm::vm::bn254
