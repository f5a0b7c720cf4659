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
    fp2_raw({0x3267e6dc24a138e5ULL, 0xb5b4c5e559dbefa3ULL, 0x81be18991be06ac3ULL, 0x2b149d40ceb8aaaeULL},
            {0xe4a2bd0685c315d2ULL, 0xa74fa084e52d1852ULL, 0xcd2cafadeed8fdf4ULL, 0x009713b03af0fed4ULL});
constexpr Fp kCurveB = Fp::from_u64(3);

// 6u + 2 = 0x19d797039be763ba8 in non-adjacent form. The Miller loop of the optimal ate pairing runs over
// these digits (a -1 digit adds -Q, which is as cheap as adding Q).
constexpr field::Naf<2> kAteLoopNaf = field::to_naf(field::Limbs<2>{0x9d797039be763ba8ULL, 1});
static_assert(kAteLoopNaf.size == 66 && kAteLoopNaf.digits[65] == 1, "6u + 2 has 66 NAF digits");

using ec::jac_mul_naf;
using ec::to_affine;
using ec::to_jacobian;

constexpr field::Naf<4> kGroupOrderNaf = field::to_naf(kGroupOrder);

// ---- Miller loop ---------------------------------------------------------------------------------------
//
// Q' = (x', y') on the twist maps to Q = (x' w^2, y' w^3) on E(Fp12): a D-type twist, so the lines of
// ec::doubling_step and ec::addition_step go to w^0 (y term), w^1 (x term) and w^3 (constant).

Fp12 mul_by_line(const Fp12& f, const ec::Line<Fp2>& l) noexcept {
    return field::mul_by_w013(f, l.y_term, l.x_term, l.c);
}

// pi(Q') on the twist: (conj(x') xi^((p-1)/3), conj(y') xi^((p-1)/2)).
G2Affine twist_frobenius(const G2Affine& q) noexcept {
    const auto& g = field::kFrobenius<Fp, kXi>;
    return {conj(q.x) * g[2], conj(q.y) * g[3], q.infinity};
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
    // The leading digit is the initial T = Q.
    for (int i = static_cast<int>(kAteLoopNaf.size) - 2; i >= 0; --i) {
        f = sqr(f);
        for (auto& s : pairs) {
            f = mul_by_line(f, ec::doubling_step(s.t, s.xp_neg, s.yp));
        }
        const int8_t digit = kAteLoopNaf.digits[static_cast<size_t>(i)];
        if (digit == 0) continue;
        for (auto& s : pairs) {
            const Fp2 yq = digit > 0 ? s.q.y : -s.q.y;
            f = mul_by_line(f, ec::addition_step(s.t, s.q.x, yq, s.xp_neg, s.yp));
        }
    }
    for (auto& s : pairs) {
        const G2Affine q1 = twist_frobenius(s.q);
        const G2Affine q2 = twist_frobenius(q1);
        f = mul_by_line(f, ec::addition_step(s.t, q1.x, q1.y, s.xp_neg, s.yp));
        f = mul_by_line(f, ec::addition_step(s.t, q2.x, -q2.y, s.xp_neg, s.yp));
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

using field::cyclotomic_sqr;

// a^u on the cyclotomic subgroup.
Fp12 cyclotomic_exp_by_u(const Fp12& a) noexcept {
    return field::cyclotomic_pow(a, kCurveU);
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
    return field::load_be<4>(in);
}

Result<Fp, Bn254Error> decode_fp(const uint8_t* in32) noexcept {
    const Limbs raw = load_be256(in32);
    if (!field::less(raw, kModulus)) return fail(Bn254Error::kCoordinateNotInField);
    return Fp::from_raw(raw);
}

}  // namespace

// ---- public --------------------------------------------------------------------------------------------

G1Affine g1_generator() noexcept {
    return {Fp::from_u64(1), Fp::from_u64(2), false};
}

G2Affine g2_generator() noexcept {
    return {fp2_raw({0x46debd5cd992f6edULL, 0x674322d4f75edaddULL, 0x426a00665e5c4479ULL, 0x1800deef121f1e76ULL},
                    {0x97e485b7aef312c2ULL, 0xf1aa493335a9e712ULL, 0x7260bfb731fb5d25ULL, 0x198e9393920d483aULL}),
            fp2_raw({0x4ce6cc0166fa7daaULL, 0xe3d1e7690c43d37bULL, 0x4aab71808dcb408fULL, 0x12c85ea5db8c6debULL},
                    {0x55acdadcd122975bULL, 0xbc4b313370b38ef3ULL, 0xec9e99ad690c3395ULL, 0x090689d0585ff075ULL}),
            false};
}

bool on_curve(const G1Affine& p) noexcept {
    return ec::on_curve(p, kCurveB);
}

bool on_curve(const G2Affine& q) noexcept {
    return ec::on_curve(q, kTwistB);
}

bool in_g2_subgroup(const G2Affine& q) noexcept {
    // The twist has order r * c with a large cofactor c, so membership needs r * Q = O.
    return jac_mul_naf(q, kGroupOrderNaf).is_infinity();
}

G1Affine g1_add(const G1Affine& a, const G1Affine& b) noexcept {
    return to_affine(jac_add(to_jacobian(a), to_jacobian(b)));
}

G1Affine g1_mul(const G1Affine& a, const Limbs& k) noexcept {
    return ec::mul(a, k);
}

G2Affine g2_mul(const G2Affine& a, const Limbs& k) noexcept {
    return ec::mul(a, k);
}

G1Affine g1_neg(const G1Affine& a) noexcept {
    return ec::neg(a);
}

G2Affine g2_neg(const G2Affine& a) noexcept {
    return ec::neg(a);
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
    field::store_be(p.x.raw(), out.data());
    field::store_be(p.y.raw(), out.data() + 32);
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
