#include "vm/precompiles/bls12_381.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "tests/vm/precompiles/test_util.hpp"

namespace swarm::vm {
namespace {

using namespace bls12_381;
using field::Limbs;

class Rng : public test::TowerRng<Fp, kXi> {
  public:
    Rng() : TowerRng(4844) {}
};

// ---- a few natural-number operations, to derive the curve's constants from x independently ----------

/// A natural number, limbs least significant first, no leading zero limbs.
using Nat = std::vector<uint64_t>;

Nat trim(Nat a) {
    while (!a.empty() && a.back() == 0) a.pop_back();
    return a;
}
Nat nat(uint64_t v) {
    return trim({v});
}
Nat add(const Nat& a, const Nat& b) {
    Nat r(std::max(a.size(), b.size()) + 1, 0);
    unsigned __int128 carry = 0;
    for (size_t i = 0; i + 1 < r.size(); ++i) {
        carry += static_cast<unsigned __int128>(i < a.size() ? a[i] : 0) + (i < b.size() ? b[i] : 0);
        r[i] = static_cast<uint64_t>(carry);
        carry >>= 64;
    }
    r.back() = static_cast<uint64_t>(carry);
    return trim(r);
}
/// a - b for a >= b.
Nat sub(const Nat& a, const Nat& b) {
    Nat r(a.size(), 0);
    uint64_t borrow = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        const unsigned __int128 d = static_cast<unsigned __int128>(a[i]) - (i < b.size() ? b[i] : 0) - borrow;
        r[i] = static_cast<uint64_t>(d);
        borrow = static_cast<uint64_t>(d >> 64) & 1;
    }
    EXPECT_EQ(borrow, 0u) << "negative difference";
    return trim(r);
}
Nat mul(const Nat& a, const Nat& b) {
    Nat r(a.size() + b.size(), 0);
    for (size_t i = 0; i < a.size(); ++i) {
        unsigned __int128 carry = 0;
        for (size_t j = 0; j < b.size(); ++j) {
            carry += static_cast<unsigned __int128>(a[i]) * b[j] + r[i + j];
            r[i + j] = static_cast<uint64_t>(carry);
            carry >>= 64;
        }
        r[i + b.size()] = static_cast<uint64_t>(carry);
    }
    return trim(r);
}
Nat div_exact(const Nat& a, uint64_t d) {
    Nat q(a.size(), 0);
    unsigned __int128 rem = 0;
    for (size_t i = a.size(); i-- > 0;) {
        rem = (rem << 64) | a[i];
        q[i] = static_cast<uint64_t>(rem / d);
        rem %= d;
    }
    EXPECT_EQ(static_cast<uint64_t>(rem), 0u) << "not divisible by " << d;
    return trim(q);
}
Nat pow(const Nat& a, unsigned e) {
    Nat r = nat(1);
    for (unsigned i = 0; i < e; ++i) r = mul(r, a);
    return r;
}
template <size_t N>
Limbs<N> limbs(const Nat& a) {
    EXPECT_LE(a.size(), N);
    Limbs<N> r{};
    for (size_t i = 0; i < a.size() && i < N; ++i) r[i] = a[i];
    return r;
}
template <size_t N>
Nat nat(const Limbs<N>& a) {
    return trim(Nat(a.begin(), a.end()));
}

// |x|; x itself is negative, so every polynomial in x below is written in |x| with its signs.
const Nat kX = nat(kAbsX);

Nat modulus_from_x() {  // (x - 1)^2 (x^4 - x^2 + 1) / 3 + x
    const Nat r = sub(add(pow(kX, 4), nat(1)), pow(kX, 2));
    return sub(div_exact(mul(pow(add(kX, nat(1)), 2), r), 3), kX);
}
Nat order_from_x() {  // x^4 - x^2 + 1
    return sub(add(pow(kX, 4), nat(1)), pow(kX, 2));
}
Nat g1_cofactor() {  // (x - 1)^2 / 3
    return div_exact(pow(add(kX, nat(1)), 2), 3);
}
Nat g2_cofactor() {  // (x^8 - 4x^7 + 5x^6 - 4x^4 + 6x^3 - 4x^2 - 4x + 13) / 9
    Nat plus = add(add(pow(kX, 8), mul(nat(4), pow(kX, 7))), add(mul(nat(5), pow(kX, 6)), mul(nat(4), kX)));
    plus = add(plus, nat(13));
    const Nat minus = add(add(mul(nat(4), pow(kX, 4)), mul(nat(6), pow(kX, 3))), mul(nat(4), pow(kX, 2)));
    return div_exact(sub(plus, minus), 9);
}

// ---- fields ----------------------------------------------------------------------------------------------

TEST(Bls12381FieldTest, ConstantsFollowFromX) {
    EXPECT_EQ(limbs<6>(modulus_from_x()), kModulus);
    EXPECT_EQ(limbs<4>(order_from_x()), kGroupOrder);
    EXPECT_EQ(kModulus[0] & 3, 3u);  // p = 3 mod 4: i^2 = -1 has no root in Fp
}

TEST(Bls12381FieldTest, MontgomeryFormRoundTrips) {
    Rng rng;
    test::check_montgomery_form(rng);
}

TEST(Bls12381FieldTest, TowerLawsAndFrobenius) {
    Rng rng;
    test::check_tower_laws(rng, 10);
}

TEST(Bls12381FieldTest, SquareRoots) {
    Rng rng;
    for (int i = 0; i < 10; ++i) {
        const Fp a = rng.fp();
        const auto r = sqrt(sqr(a));
        ASSERT_TRUE(r.has_value());
        EXPECT_TRUE(*r == a || *r == -a);
        const Fp2 x = rng.fp2();
        const auto r2 = sqrt(sqr(x));
        ASSERT_TRUE(r2.has_value());
        EXPECT_TRUE(*r2 == x || *r2 == -x);
        // xi = 1 + u times a square is not a square (xi is a non-residue, which the tower needs).
        EXPECT_FALSE(sqrt(sqr(x) * Fp2{Fp::one(), Fp::one()}).has_value());
    }
    // Roots of elements of Fp inside Fp2: 4 = 2^2 and -4 = (2u)^2; -1 has no root in Fp but u in Fp2.
    EXPECT_EQ(sqr(*sqrt(Fp2{Fp::from_u64(4), Fp::zero()})), (Fp2{Fp::from_u64(4), Fp::zero()}));
    EXPECT_EQ(sqr(*sqrt(Fp2{-Fp::from_u64(4), Fp::zero()})), (Fp2{-Fp::from_u64(4), Fp::zero()}));
    EXPECT_FALSE(sqrt(-Fp::one()).has_value());
    EXPECT_EQ(*sqrt(Fp2::zero()), Fp2::zero());
    EXPECT_FALSE(is_square(-Fp::one()));
    EXPECT_TRUE(is_square(Fp::from_u64(4)));
}

TEST(Bls12381FieldTest, FinalExponentiationIsExact) {
    // f^((p^12 - 1) / r) by plain square-and-multiply over the whole exponent, with (p^4 - p^2 + 1) / r taken
    // from x's polynomials and checked by multiplying back.
    const Nat p = nat(kModulus), r = nat(kGroupOrder);
    const Nat hard = sub(add(pow(p, 4), nat(1)), pow(p, 2));
    // lambda_3 (x + p) (x^2 + p^2 - 1) + 1 with lambda_3 = (x - 1)^2 / 3 and x = -|x|.
    const Nat h = add(mul(mul(g1_cofactor(), sub(p, kX)), sub(add(pow(kX, 2), pow(p, 2)), nat(1))), nat(1));
    ASSERT_EQ(mul(h, r), hard);
    const Nat exponent = mul(mul(sub(pow(p, 6), nat(1)), add(pow(p, 2), nat(1))), h);
    Rng rng;
    const Fp12 f = rng.fp12();
    const Fp12 e = final_exponentiation(f);
    EXPECT_EQ(e, field::pow(f, limbs<72>(exponent)));
    EXPECT_EQ(field::pow(e, kGroupOrder), Fp12::one());  // GT has order r
    EXPECT_EQ(final_exponentiation(inv(f)), conj(e));    // GT inverses are conjugates
}

// ---- curves ----------------------------------------------------------------------------------------------

// The point with the smallest x >= x0 whose y is a square root: on the curve, and with overwhelming probability
// outside the order-r subgroup (the cofactors are 2^126 and 2^507 large).
G1Affine g1_point_from(uint64_t x0) {
    for (uint64_t x = x0;; ++x) {
        const Fp fx = Fp::from_u64(x);
        if (const auto y = sqrt(sqr(fx) * fx + Fp::from_u64(4))) return {fx, *y, false};
    }
}
G2Affine g2_point_from(uint64_t x0) {
    for (uint64_t x = x0;; ++x) {
        const Fp2 fx{Fp::from_u64(x), Fp::one()};
        if (const auto y = sqrt(sqr(fx) * fx + Fp2{Fp::from_u64(4), Fp::from_u64(4)})) return {fx, *y, false};
    }
}

TEST(Bls12381CurveTest, GeneratorsHaveOrderR) {
    EXPECT_TRUE(on_curve(g1_generator()));
    EXPECT_TRUE(on_curve(g2_generator()));
    EXPECT_TRUE(in_g1_subgroup(g1_generator()));
    EXPECT_TRUE(in_g2_subgroup(g2_generator()));
    EXPECT_TRUE(g1_mul(g1_generator(), kGroupOrder).infinity);
    EXPECT_TRUE(g2_mul(g2_generator(), kGroupOrder).infinity);
    const Limbs<4> r_minus_1 = field::sub_small(kGroupOrder, 1);
    EXPECT_EQ(g1_mul(g1_generator(), r_minus_1), g1_neg(g1_generator()));
    EXPECT_EQ(g2_mul(g2_generator(), r_minus_1), g2_neg(g2_generator()));
    EXPECT_TRUE(g1_add(g1_mul(g1_generator(), r_minus_1), g1_generator()).infinity);
    EXPECT_FALSE(g1_mul(g1_generator(), Limbs<4>{2, 0, 0, 0}).infinity);
}

TEST(Bls12381CurveTest, CurveOrdersAreCofactorTimesR) {
    // #E(Fp) = h1 r and #E'(Fp2) = h2 r: every point of either curve times h r is the point at infinity, while
    // points outside the subgroups are not killed by r alone, and h times any point lands in the subgroup.
    const Nat r = nat(kGroupOrder);
    const auto h1 = limbs<2>(g1_cofactor());
    const auto h1r = limbs<6>(mul(g1_cofactor(), r));
    const auto h2 = limbs<8>(g2_cofactor());
    const auto h2r = limbs<12>(mul(g2_cofactor(), r));
    for (uint64_t x0 : {1, 1000, 123456789}) {
        const G1Affine p = g1_point_from(x0);
        ASSERT_TRUE(on_curve(p));
        EXPECT_FALSE(in_g1_subgroup(p));
        EXPECT_TRUE(ec::mul(p, h1r).infinity);
        EXPECT_TRUE(in_g1_subgroup(ec::mul(p, h1)));
        const G2Affine q = g2_point_from(x0);
        ASSERT_TRUE(on_curve(q));
        EXPECT_FALSE(in_g2_subgroup(q));
        EXPECT_TRUE(ec::mul(q, h2r).infinity);
        EXPECT_TRUE(in_g2_subgroup(ec::mul(q, h2)));
    }
}

TEST(Bls12381CurveTest, EndomorphismSubgroupCheckAgreesWithMultiplicationByR) {
    // Points of G1, points with a component of every prime order dividing h1 = 3 11^2 10177^2 859267^2
    // 52437899^2, and those components plus a G1 point: in_g1_subgroup must say exactly what r P = O says.
    Rng rng;
    const Nat h1 = g1_cofactor();
    ASSERT_EQ(
        mul(mul(mul(nat(3), pow(nat(11), 2)), mul(pow(nat(10177), 2), pow(nat(859267), 2))), pow(nat(52437899), 2)),
        h1);
    const Nat r = nat(kGroupOrder);
    // E(Fp)'s q-part is Z/3 for q = 3 and Z/q x Z/q for the others, so h1 r / q^k (k the multiplicity of q in h1)
    // times a curve point has order 1 or q.
    for (uint64_t q : {3ULL, 11ULL, 10177ULL, 859267ULL, 52437899ULL}) {
        SCOPED_TRACE(q);
        int found = 0;
        for (uint64_t x0 : {2, 77, 5000}) {
            const Nat cofactor_q = div_exact(q == 3 ? h1 : div_exact(h1, q), q);
            const G1Affine t = ec::mul(g1_point_from(x0 * q), limbs<6>(mul(cofactor_q, r)));
            if (t.infinity) continue;
            ++found;
            EXPECT_TRUE(ec::mul(t, Limbs<1>{q}).infinity);
            EXPECT_FALSE(in_g1_subgroup(t));
            const G1Affine mixed = g1_add(t, g1_mul(g1_generator(), rng.scalar()));
            EXPECT_FALSE(g1_mul(mixed, kGroupOrder).infinity);
            EXPECT_FALSE(in_g1_subgroup(mixed));
        }
        EXPECT_GT(found, 0) << "no point of order " << q;
    }
    for (int i = 0; i < 8; ++i) {
        const G1Affine p = g1_mul(g1_generator(), rng.scalar());
        EXPECT_TRUE(in_g1_subgroup(p));
        const G1Affine any = g1_point_from(rng.scalar()[0] >> 8);
        EXPECT_EQ(in_g1_subgroup(any), g1_mul(any, kGroupOrder).infinity);
    }
    EXPECT_TRUE(in_g1_subgroup(G1Affine{}));
}

TEST(Bls12381CurveTest, GroupLaw) {
    Rng rng;
    const G1Affine g = g1_generator();
    const Limbs<4> a = rng.scalar(), b = rng.scalar();
    // (a + b) G = aG + bG, for both groups.
    Limbs<4> sum{};
    field::add_carry(sum, a, b);
    EXPECT_EQ(g1_mul(g, sum), g1_add(g1_mul(g, a), g1_mul(g, b)));
    const G2Affine q = g2_generator();
    EXPECT_EQ(g2_mul(q, sum), g2_add(g2_mul(q, a), g2_mul(q, b)));
    EXPECT_EQ(g1_add(g, g), g1_mul(g, Limbs<4>{2, 0, 0, 0}));
    EXPECT_TRUE(g1_add(g, g1_neg(g)).infinity);
    EXPECT_EQ(g1_add(G1Affine{}, g), g);
    EXPECT_TRUE(g1_mul(g, Limbs<4>{}).infinity);
}

// ---- encoding --------------------------------------------------------------------------------------------

TEST(Bls12381EncodingTest, RoundTripsAndSign) {
    Rng rng;
    for (int i = 0; i < 4; ++i) {
        const G1Affine p = g1_mul(g1_generator(), rng.scalar());
        const auto e = compress_g1(p);
        EXPECT_EQ(e[0] & 0x80, 0x80);
        EXPECT_EQ(*decompress_g1(e), p);
        // The sign flag selects the other root: -p.
        auto flipped = e;
        flipped[0] ^= 0x20;
        EXPECT_EQ(*decompress_g1(flipped), g1_neg(p));
        const G2Affine q = g2_mul(g2_generator(), rng.scalar());
        const auto eq = compress_g2(q);
        EXPECT_EQ(*decompress_g2(eq), q);
        auto flipped2 = eq;
        flipped2[0] ^= 0x20;
        EXPECT_EQ(*decompress_g2(flipped2), g2_neg(q));
    }
    std::array<uint8_t, 48> inf{};
    inf[0] = 0xc0;
    EXPECT_EQ(compress_g1(G1Affine{}), inf);
    EXPECT_TRUE(decompress_g1(inf)->infinity);
    std::array<uint8_t, 96> inf2{};
    inf2[0] = 0xc0;
    EXPECT_EQ(compress_g2(G2Affine{}), inf2);
    EXPECT_TRUE(decompress_g2(inf2)->infinity);
}

TEST(Bls12381EncodingTest, G2SignComparesTheImaginaryPartFirst) {
    // c1 decides unless it is zero; then c0 does.
    const G2Affine q = g2_generator();
    EXPECT_EQ(is_lexicographically_largest(q.y), is_lexicographically_largest(q.y.c1));
    EXPECT_TRUE(is_lexicographically_largest(Fp2{-Fp::one(), Fp::zero()}));
    EXPECT_FALSE(is_lexicographically_largest(Fp2{Fp::one(), Fp::zero()}));
    EXPECT_FALSE(is_lexicographically_largest(Fp2{-Fp::one(), Fp::one()}));
    EXPECT_TRUE(is_lexicographically_largest(Fp2{Fp::one(), -Fp::one()}));
}

// A G1 encoding of x with the given flag bits.
std::array<uint8_t, 48> g1_encoding(const Limbs<6>& x, uint8_t flags) {
    std::array<uint8_t, 48> out{};
    field::store_be(x, out.data());
    out[0] |= flags;
    return out;
}

// The checks on the flags, the same for G1 and G2 encodings: the compression flag must be set, and the point at
// infinity has the one encoding 0xc0 00...
template <size_t N, class Decode>
void expect_flag_checks(Decode decode, std::array<uint8_t, N> valid) {
    using E = Bls12381Error;
    valid[0] &= 0x7f;
    EXPECT_EQ(decode(valid).error(), E::kNotCompressed);
    std::array<uint8_t, N> inf{};
    EXPECT_EQ(decode(inf).error(), E::kNotCompressed);  // all zeros is not the infinity encoding
    inf[0] = 0xc0;
    EXPECT_TRUE(decode(inf)->infinity);
    for (size_t byte : {size_t{0}, size_t{1}, N / 2, N - 1}) {
        for (uint8_t bit : {0x20, 0x01}) {  // the sign flag, or a coordinate bit
            if (byte != 0 && bit == 0x20) continue;
            auto bad = inf;
            bad[byte] |= bit;
            EXPECT_EQ(decode(bad).error(), E::kBadInfinityEncoding) << byte << " " << int{bit};
        }
    }
}

TEST(Bls12381EncodingTest, DecompressionRejectsEveryInvalidEncoding) {
    using E = Bls12381Error;
    expect_flag_checks<48>([](const std::array<uint8_t, 48>& in) { return decompress_g1(in); },
                           compress_g1(g1_generator()));
    expect_flag_checks<96>([](const std::array<uint8_t, 96>& in) { return decompress_g2(in); },
                           compress_g2(g2_generator()));
    // x = p and x = 2^381 - 1 are not field elements.
    EXPECT_EQ(decompress_g1(g1_encoding(kModulus, 0x80)).error(), E::kCoordinateNotInField);
    auto all_ones = g1_encoding(Limbs<6>{~0ULL, ~0ULL, ~0ULL, ~0ULL, ~0ULL, (1ULL << 61) - 1}, 0x80);
    EXPECT_EQ(decompress_g1(all_ones).error(), E::kCoordinateNotInField);
    // x with x^3 + 4 not a square, and a point on the curve outside G1.
    uint64_t bad_x = 1;
    while (is_square(sqr(Fp::from_u64(bad_x)) * Fp::from_u64(bad_x) + Fp::from_u64(4))) ++bad_x;
    EXPECT_EQ(decompress_g1(g1_encoding(Limbs<6>{bad_x, 0, 0, 0, 0, 0}, 0x80)).error(), E::kNotOnCurve);
    const G1Affine outside = g1_point_from(1);
    EXPECT_EQ(decompress_g1(compress_g1(outside)).error(), E::kNotInSubgroup);

    // G2: the same checks, with x = x1 || x0.
    const auto q = compress_g2(g2_generator());
    auto x1_big = q;  // x1 = p
    field::store_be(kModulus, x1_big.data());
    x1_big[0] |= 0x80;
    EXPECT_EQ(decompress_g2(x1_big).error(), E::kCoordinateNotInField);
    auto x0_big = q;  // x0 = p
    field::store_be(kModulus, x0_big.data() + 48);
    EXPECT_EQ(decompress_g2(x0_big).error(), E::kCoordinateNotInField);
    const G2Affine outside2 = g2_point_from(1);
    EXPECT_EQ(decompress_g2(compress_g2(outside2)).error(), E::kNotInSubgroup);
    uint64_t bad_x0 = 1;  // x = bad_x0 + u with x^3 + b' not a square in Fp2
    const auto twist_rhs = [](uint64_t x0) {
        const Fp2 x{Fp::from_u64(x0), Fp::one()};
        return sqr(x) * x + Fp2{Fp::from_u64(4), Fp::from_u64(4)};
    };
    while (sqrt(twist_rhs(bad_x0)).has_value()) ++bad_x0;
    std::array<uint8_t, 96> off{};
    field::store_be(Limbs<6>{1, 0, 0, 0, 0, 0}, off.data());            // x1
    field::store_be(Limbs<6>{bad_x0, 0, 0, 0, 0, 0}, off.data() + 48);  // x0
    off[0] |= 0x80;
    EXPECT_EQ(decompress_g2(off).error(), E::kNotOnCurve);
}

// ---- pairing ---------------------------------------------------------------------------------------------

Fp12 pairing(const G1Affine& p, const G2Affine& q) {
    const G1Affine ps[] = {p};
    const G2Affine qs[] = {q};
    return multi_pairing(ps, qs);
}

TEST(Bls12381PairingTest, IsBilinearAndNonDegenerate) {
    Rng rng;
    const G1Affine p = g1_generator();
    const G2Affine q = g2_generator();
    const Fp12 e = pairing(p, q);
    EXPECT_NE(e, Fp12::one());
    EXPECT_EQ(field::pow(e, kGroupOrder), Fp12::one());
    const Limbs<4> a = rng.scalar(), b = rng.scalar();
    const Fp12 eab = field::pow(field::pow(e, a), b);
    EXPECT_EQ(pairing(g1_mul(p, a), g2_mul(q, b)), eab);
    EXPECT_EQ(pairing(g1_mul(g1_mul(p, a), b), q), eab);
    EXPECT_EQ(pairing(p, g2_mul(g2_mul(q, b), a)), eab);
    // Additive in each argument.
    const G1Affine p2 = g1_mul(p, b);
    EXPECT_EQ(pairing(g1_add(p, p2), q), e * pairing(p2, q));
    EXPECT_EQ(pairing(g1_neg(p), q), conj(e));
    // A product of pairings: e(aP, Q) e(-P, aQ) = 1, and not for aQ replaced by bQ.
    const G1Affine ps[] = {g1_mul(p, a), g1_neg(p)};
    const G2Affine qs[] = {q, g2_mul(q, a)};
    EXPECT_EQ(multi_pairing(ps, qs), Fp12::one());
    const G2Affine qs_bad[] = {q, g2_mul(q, b)};
    EXPECT_NE(multi_pairing(ps, qs_bad), Fp12::one());
}

TEST(Bls12381PairingTest, PreparedLinesGiveTheSamePairing) {
    Rng rng;
    std::vector<G1Affine> ps;
    std::vector<G2Affine> qs;
    std::vector<G2Prepared> prepared;
    for (int i = 0; i < 10; ++i) {  // more than a batch; one pair with the point at infinity
        ps.push_back(i == 3 ? G1Affine{} : g1_mul(g1_generator(), rng.scalar()));
        qs.push_back(i == 5 ? G2Affine{} : g2_mul(g2_generator(), rng.scalar()));
        prepared.push_back(prepare_g2(qs.back()));
    }
    std::vector<const G2Prepared*> ptrs;
    for (const auto& q : prepared) ptrs.push_back(&q);
    const Fp12 e = multi_pairing(ps, qs);
    EXPECT_NE(e, Fp12::one());
    EXPECT_EQ(multi_pairing(ps, std::span<const G2Prepared* const>(ptrs)), e);
    EXPECT_TRUE(prepared[5].infinity);
}

TEST(Bls12381PairingTest, ProductSpansBatches) {
    // 8 x e(P, Q) fill the first Miller-loop batch (not 1 on its own) and e(-8 P, Q) is in the second.
    const G1Affine p = g1_generator();
    const G2Affine q = g2_generator();
    std::vector<G1Affine> ps(8, p);
    std::vector<G2Affine> qs(9, q);
    ps.push_back(g1_neg(g1_mul(p, Limbs<4>{8, 0, 0, 0})));
    EXPECT_EQ(multi_pairing(ps, qs), Fp12::one());
    std::vector<G2Prepared> prepared(9, prepare_g2(q));
    std::vector<const G2Prepared*> ptrs;
    for (const auto& pq : prepared) ptrs.push_back(&pq);
    EXPECT_EQ(multi_pairing(ps, std::span<const G2Prepared* const>(ptrs)), Fp12::one());
    ps[0] = G1Affine{};
    EXPECT_EQ(multi_pairing(ps, qs), conj(pairing(p, q)));
}

TEST(Bls12381PairingTest, InfinityAndBatches) {
    const G1Affine p = g1_generator();
    const G2Affine q = g2_generator();
    EXPECT_EQ(pairing(G1Affine{}, q), Fp12::one());
    EXPECT_EQ(pairing(p, G2Affine{}), Fp12::one());
    EXPECT_EQ(multi_pairing(std::span<const G1Affine>{}, std::span<const G2Affine>{}), Fp12::one());
    // 17 pairs, more than two Miller-loop batches of 8: 8 x (e(P, Q) e(-P, Q)) e(O, Q) = 1; e(P, Q) in place of
    // the last pair gives e(P, Q).
    std::vector<G1Affine> ps;
    std::vector<G2Affine> qs;
    for (int i = 0; i < 8; ++i) {
        ps.push_back(p);
        ps.push_back(g1_neg(p));
        qs.push_back(q);
        qs.push_back(q);
    }
    ps.push_back(G1Affine{});
    qs.push_back(q);
    EXPECT_EQ(multi_pairing(ps, qs), Fp12::one());
    ps.back() = p;
    EXPECT_EQ(multi_pairing(ps, qs), pairing(p, q));
}

}  // namespace
}  // namespace swarm::vm
