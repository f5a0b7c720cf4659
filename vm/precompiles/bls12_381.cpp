#include "vm/precompiles/bls12_381.hpp"

#include <algorithm>
#include <bit>
#include <optional>

namespace swarm::vm::bls12_381 {

std::string_view to_string(Bls12381Error e) noexcept {
    switch (e) {
        case Bls12381Error::kNotCompressed:
            return "point encoding without the compression flag";
        case Bls12381Error::kBadInfinityEncoding:
            return "point at infinity with other bits set";
        case Bls12381Error::kCoordinateNotInField:
            return "coordinate not below the field modulus";
        case Bls12381Error::kNotOnCurve:
            return "point not on curve";
        case Bls12381Error::kNotInSubgroup:
            return "point not in the order-r subgroup";
    }
    return "unknown BLS12-381 error";
}

namespace {

using field::Limbs;

constexpr Fp kCurveB = Fp::from_u64(4);
// The twist coefficient b' = 4 (1 + u).
constexpr Fp2 kTwistB{Fp::from_u64(4), Fp::from_u64(4)};

// a^2 as a 128-bit integer.
constexpr Limbs<2> square(unsigned __int128 a) noexcept {
    const unsigned __int128 sq = a * a;
    return {static_cast<uint64_t>(sq), static_cast<uint64_t>(sq >> 64)};
}

constexpr field::Naf<4> kGroupOrderNaf = field::to_naf(kGroupOrder);
constexpr field::Naf<2> kXSquaredNaf = field::to_naf(square(kAbsX));  // x^2 = |x|^2

// The primitive cube root of unity beta for which sigma(x, y) = (beta x, y) acts on G1 as multiplication by
// -x^2 (the other root, beta^2, acts as x^2 - 1).
constexpr Fp kBeta = Fp::from_raw({0x2e01fffffffefffeULL, 0xde17d813620a0002ULL, 0xddb3a93be6f89688ULL,
                                   0xba69c6076a0f77eaULL, 0x5f19672fdf76ce51ULL, 0});
static_assert(kBeta * kBeta * kBeta == Fp::one() && !(kBeta == Fp::one()), "beta is a cube root of unity");

// ---- Miller loop ---------------------------------------------------------------------------------------
//
// Q' = (x', y') on the twist maps to Q = (x' / w^2, y' / w^3) on E(Fp12) (M-type: (y'/w^3)^2 = y'^2 / xi and
// (x'/w^2)^3 = x'^3 / xi). The line at P, multiplied by w^3 (an element of the subfield Fp4, which the
// final exponentiation maps to 1), is l_c + l_x xp w^2 + l_y yp w^3 with the coefficients of ec::Line.

Fp12 mul_by_line(const Fp12& f, const ec::Line<Fp2>& l) noexcept {
    return field::mul_by_w023(f, l.c, l.x_term, l.y_term);
}

static_assert(kAbsX >> 63 == 1, "the Miller loop starts below bit 63 of |x|");

// The steps of the Miller loop over |x|, T starting at Q: square() then step(false) (doubling) for each bit
// below the top one, and step(true) (adding Q) after it when the bit is set. T never meets +-Q or the point
// at infinity, since its multiples of Q stay below r.
template <class Square, class Step>
void miller_schedule(Square&& square, Step&& step) noexcept {
    for (int i = 62; i >= 0; --i) {
        square();
        step(false);
        if (((kAbsX >> i) & 1) != 0) step(true);
    }
}
static_assert(63 + std::popcount(kAbsX) - 1 == kMillerSteps, "one line per doubling and per addition");

// A pair whose lines are computed as the loop runs.
struct StepPair {
    Fp xp_neg, yp;
    G2Affine q;
    G2 t;
    ec::Line<Fp2> step(bool add) noexcept {
        return add ? ec::addition_step(t, q.x, q.y, xp_neg, yp) : ec::doubling_step(t, xp_neg, yp);
    }
};

// A pair whose lines were computed ahead: only P is folded in.
struct PreparedPair {
    Fp xp_neg, yp;
    const G2Prepared* q = nullptr;
    size_t next = 0;
    ec::Line<Fp2> step(bool) noexcept {
        const ec::Line<Fp2>& l = q->lines[next++];
        return {l.y_term * yp, l.x_term * xp_neg, l.c};
    }
};

constexpr size_t kMaxBatch = 8;

// The product over the batch of f_{|x|,Q}(P), the pairs sharing the squarings of f.
template <class Pair>
Fp12 miller_loop_batch(std::span<Pair> pairs) noexcept {
    Fp12 f = Fp12::one();
    miller_schedule([&] { f = sqr(f); },
                    [&](bool add) {
                        for (auto& s : pairs) f = mul_by_line(f, s.step(add));
                    });
    return f;
}

// a^x = (a^|x|)^-1 on the cyclotomic subgroup, where the inverse is the conjugate.
Fp12 cyclotomic_exp_by_x(const Fp12& a) noexcept {
    return conj(field::cyclotomic_pow(a, kAbsX));
}

// lambda_3 = (x - 1)^2 / 3 = (|x| + 1)^2 / 3 (an integer: x = 1 mod 3), in non-adjacent form for the final
// exponentiation.
constexpr field::Naf<2> kLambda3Naf = [] {
    uint64_t rem = 0;
    const Limbs<2> l3 = field::div_small(square(static_cast<unsigned __int128>(kAbsX) + 1), 3, rem);
    return rem == 0 ? field::to_naf(l3) : field::Naf<2>{};
}();
static_assert(kLambda3Naf.size == 127, "(x - 1)^2 / 3 has 127 NAF digits");

// The Fp2 element a + b u from raw values below p.
constexpr Fp2 fp2_raw(const Limbs<6>& a, const Limbs<6>& b) noexcept {
    return {Fp::from_raw(a), Fp::from_raw(b)};
}

// ---- encoding ------------------------------------------------------------------------------------------

constexpr uint8_t kCompressedFlag = 0x80;
constexpr uint8_t kInfinityFlag = 0x40;
constexpr uint8_t kSignFlag = 0x20;
constexpr uint8_t kFlagMask = 0xe0;

// An encoding's flags, and its bytes with the flag bits cleared (x, for G2 x1 || x0).
template <size_t N>
struct Compressed {
    bool infinity = false;
    bool sign = false;
    std::array<uint8_t, N> x{};
};

// Reads the flags, after the checks every encoding shares: the compression flag, and for the point at
// infinity the unique encoding 0xc0 followed by zeros.
template <size_t N>
Result<Compressed<N>, Bls12381Error> read_compressed(std::span<const uint8_t, N> in) noexcept {
    if ((in[0] & kCompressedFlag) == 0) return fail(Bls12381Error::kNotCompressed);
    Compressed<N> c;
    c.infinity = (in[0] & kInfinityFlag) != 0;
    c.sign = (in[0] & kSignFlag) != 0;
    std::copy(in.begin(), in.end(), c.x.begin());
    c.x[0] &= static_cast<uint8_t>(~kFlagMask);
    if (c.infinity && (c.sign || !std::all_of(c.x.begin(), c.x.end(), [](uint8_t b) { return b == 0; })))
        return fail(Bls12381Error::kBadInfinityEncoding);
    return c;
}

// The Fp element of 48 big-endian bytes (flag bits already cleared), or kCoordinateNotInField.
Result<Fp, Bls12381Error> read_fp(const uint8_t* in48) noexcept {
    const Limbs<6> raw = field::load_be<6>(in48);
    if (!field::less(raw, kModulus)) return fail(Bls12381Error::kCoordinateNotInField);
    return Fp::from_raw(raw);
}

// The point of its curve with the given x and the root y picked by the sign flag, or kNotOnCurve.
template <class F>
Result<ec::Affine<F>, Bls12381Error> lift_x(const F& x, const F& b, bool sign) noexcept {
    const std::optional<F> y = sqrt(sqr(x) * x + b);
    if (!y) return fail(Bls12381Error::kNotOnCurve);
    const F root = is_lexicographically_largest(*y) == sign ? *y : -*y;
    return ec::Affine<F>{x, root, false};
}

}  // namespace

// ---- public --------------------------------------------------------------------------------------------

G1Affine g1_generator() noexcept {
    return {Fp::from_raw({0xfb3af00adb22c6bbULL, 0x6c55e83ff97a1aefULL, 0xa14e3a3f171bac58ULL, 0xc3688c4f9774b905ULL,
                          0x2695638c4fa9ac0fULL, 0x17f1d3a73197d794ULL}),
            Fp::from_raw({0x0caa232946c5e7e1ULL, 0xd03cc744a2888ae4ULL, 0x00db18cb2c04b3edULL, 0xfcf5e095d5d00af6ULL,
                          0xa09e30ed741d8ae4ULL, 0x08b3f481e3aaa0f1ULL}),
            false};
}

G2Affine g2_generator() noexcept {
    const Fp2 x = fp2_raw({0xd48056c8c121bdb8ULL, 0x0bac0326a805bbefULL, 0xb4510b647ae3d177ULL, 0xc6e47ad4fa403b02ULL,
                           0x260805272dc51051ULL, 0x024aa2b2f08f0a91ULL},
                          {0xe5ac7d055d042b7eULL, 0x334cf11213945d57ULL, 0xb5da61bbdc7f5049ULL, 0x596bd0d09920b61aULL,
                           0x7dacd3a088274f65ULL, 0x13e02b6052719f60ULL});
    const Fp2 y = fp2_raw({0xe193548608b82801ULL, 0x923ac9cc3baca289ULL, 0x6d429a695160d12cULL, 0xadfd9baa8cbdd3a7ULL,
                           0x8cc9cdc6da2e351aULL, 0x0ce5d527727d6e11ULL},
                          {0xaaa9075ff05f79beULL, 0x3f370d275cec1da1ULL, 0x267492ab572e99abULL, 0xcb3e287e85a763afULL,
                           0x32acd2b02bc28b99ULL, 0x0606c4a02ea734ccULL});
    return {x, y, false};
}

bool on_curve(const G1Affine& p) noexcept {
    return ec::on_curve(p, kCurveB);
}

bool on_curve(const G2Affine& q) noexcept {
    return ec::on_curve(q, kTwistB);
}

bool in_g1_subgroup(const G1Affine& p) noexcept {
    // E(Fp) has order h1 r with a cofactor h1 coprime to r. sigma + sigma^2 + 1 = 0 on the whole curve (P,
    // sigma(P) and sigma^2(P) are the three points on the line Y = y_P), so sigma(P) = -x^2 P implies
    // r P = (x^4 - x^2 + 1) P = 0; and on G1, sigma is multiplication by -x^2 for kBeta (checked by the tests).
    if (p.infinity) return true;
    const G1 x2p = ec::jac_mul_naf(p, kXSquaredNaf);
    if (x2p.is_infinity()) return false;
    // (beta xp, yp) == -(X / Z^2, Y / Z^3), without an inversion.
    const Fp zz = sqr(x2p.z);
    return kBeta * p.x * zz == x2p.x && p.y * zz * x2p.z == -x2p.y;
}

bool in_g2_subgroup(const G2Affine& q) noexcept {
    // The twist has order h2 r with a cofactor h2 coprime to r: membership is r Q = O.
    return ec::jac_mul_naf(q, kGroupOrderNaf).is_infinity();
}

G1Affine g1_add(const G1Affine& a, const G1Affine& b) noexcept {
    return ec::to_affine(ec::jac_add_mixed(ec::to_jacobian(a), b));
}

G2Affine g2_add(const G2Affine& a, const G2Affine& b) noexcept {
    return ec::to_affine(ec::jac_add_mixed(ec::to_jacobian(a), b));
}

G1Affine g1_mul(const G1Affine& a, const Limbs<4>& k) noexcept {
    return ec::mul(a, k);
}

G2Affine g2_mul(const G2Affine& a, const Limbs<4>& k) noexcept {
    return ec::mul(a, k);
}

G1Affine g1_neg(const G1Affine& a) noexcept {
    return ec::neg(a);
}

G2Affine g2_neg(const G2Affine& a) noexcept {
    return ec::neg(a);
}

// The easy part f^((p^6 - 1)(p^2 + 1)) puts f in the cyclotomic subgroup. The hard part (p^4 - p^2 + 1) / r
// equals lambda_3 (x + p) (x^2 + p^2 - 1) + 1 with lambda_3 = (x - 1)^2 / 3 (Hayashida, Hayasaka and
// Teruya's decomposition, divided by 3 so that the result is the pairing itself rather than its cube).
Fp12 final_exponentiation(const Fp12& f) noexcept {
    Fp12 t = conj(f) * inv(f);
    t = frobenius(frobenius(t)) * t;

    const Fp12 a = field::cyclotomic_pow(t, kLambda3Naf);
    const Fp12 b = cyclotomic_exp_by_x(a) * frobenius(a);  // a^(x + p)
    const Fp12 c =
        cyclotomic_exp_by_x(cyclotomic_exp_by_x(b)) * frobenius(frobenius(b)) * conj(b);  // b^(x^2 + p^2 - 1)
    return c * t;
}

namespace {

// The product of the Miller values of the first `count` pairs, make(i) giving pair i or nullopt for a pair
// that contributes 1, in batches of up to kMaxBatch; then the conjugate for x < 0 and the final
// exponentiation.
template <class Pair, class Make>
Fp12 pairing_product(size_t count, Make&& make) noexcept {
    std::array<Pair, kMaxBatch> batch{};
    size_t n = 0;
    Fp12 f = Fp12::one();
    for (size_t i = 0; i < count; ++i) {
        const std::optional<Pair> pair = make(i);
        if (!pair) continue;
        batch[n++] = *pair;
        if (n == kMaxBatch) {
            // The batches' Miller values multiply (the loop's squarings must not reach the earlier batches).
            f = f * miller_loop_batch(std::span<Pair>(batch.data(), n));
            n = 0;
        }
    }
    if (n != 0) f = f * miller_loop_batch(std::span<Pair>(batch.data(), n));
    // x < 0: f_{x,Q} = 1 / (f_{|x|,Q} v_{|x|Q}) with the vertical line v in Fp6, and 1/f equals the conjugate up
    // to a factor in Fp6; the final exponentiation removes both.
    return final_exponentiation(conj(f));
}

}  // namespace

Fp12 multi_pairing(std::span<const G1Affine> ps, std::span<const G2Affine> qs) noexcept {
    return pairing_product<StepPair>(std::min(ps.size(), qs.size()), [&](size_t i) -> std::optional<StepPair> {
        if (ps[i].infinity || qs[i].infinity) return std::nullopt;
        return StepPair{-ps[i].x, ps[i].y, qs[i], ec::to_jacobian(qs[i])};
    });
}

Fp12 multi_pairing(std::span<const G1Affine> ps, std::span<const G2Prepared* const> qs) noexcept {
    return pairing_product<PreparedPair>(std::min(ps.size(), qs.size()), [&](size_t i) -> std::optional<PreparedPair> {
        if (ps[i].infinity || qs[i]->infinity) return std::nullopt;
        return PreparedPair{-ps[i].x, ps[i].y, qs[i], 0};
    });
}

G2Prepared prepare_g2(const G2Affine& q) noexcept {
    G2Prepared out;
    if (q.infinity) return out;
    out.infinity = false;
    // Evaluated at xp_neg = 1 and yp = 1, the lines are their coefficients.
    StepPair s{Fp::one(), Fp::one(), q, ec::to_jacobian(q)};
    size_t n = 0;
    miller_schedule([] {}, [&](bool add) { out.lines[n++] = s.step(add); });
    return out;
}

Result<G1Affine, Bls12381Error> decompress_g1(std::span<const uint8_t, 48> in) noexcept {
    const auto c = read_compressed(in);
    if (!c) return fail(c.error());
    if (c->infinity) return G1Affine{};
    const auto x = read_fp(c->x.data());
    if (!x) return fail(x.error());
    const auto p = lift_x(*x, kCurveB, c->sign);
    if (!p) return fail(p.error());
    if (!in_g1_subgroup(*p)) return fail(Bls12381Error::kNotInSubgroup);
    return *p;
}

Result<G2Affine, Bls12381Error> decompress_g2(std::span<const uint8_t, 96> in) noexcept {
    const auto c = read_compressed(in);
    if (!c) return fail(c.error());
    if (c->infinity) return G2Affine{};
    const auto x1 = read_fp(c->x.data());
    if (!x1) return fail(x1.error());
    const auto x0 = read_fp(c->x.data() + 48);
    if (!x0) return fail(x0.error());
    const auto q = lift_x(Fp2{*x0, *x1}, kTwistB, c->sign);
    if (!q) return fail(q.error());
    if (!in_g2_subgroup(*q)) return fail(Bls12381Error::kNotInSubgroup);
    return *q;
}

std::array<uint8_t, 48> compress_g1(const G1Affine& p) noexcept {
    std::array<uint8_t, 48> out{};
    if (p.infinity) {
        out[0] = kCompressedFlag | kInfinityFlag;
        return out;
    }
    field::store_be(p.x.raw(), out.data());
    out[0] |= kCompressedFlag;
    if (is_lexicographically_largest(p.y)) out[0] |= kSignFlag;
    return out;
}

std::array<uint8_t, 96> compress_g2(const G2Affine& q) noexcept {
    std::array<uint8_t, 96> out{};
    if (q.infinity) {
        out[0] = kCompressedFlag | kInfinityFlag;
        return out;
    }
    field::store_be(q.x.c1.raw(), out.data());
    field::store_be(q.x.c0.raw(), out.data() + 48);
    out[0] |= kCompressedFlag;
    if (is_lexicographically_largest(q.y)) out[0] |= kSignFlag;
    return out;
}

}  // namespace swarm::vm::bls12_381
