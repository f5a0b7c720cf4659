#include "vm/precompiles/bn254.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "tests/vm/precompiles/test_util.hpp"

namespace swarm::vm {
namespace {

using namespace bn254;
using test::hex;
using test::run;

constexpr std::string_view kG1Hex =
    "0000000000000000000000000000000000000000000000000000000000000001"
    "0000000000000000000000000000000000000000000000000000000000000002";
constexpr std::string_view kG2Hex =
    "198e9393920d483a7260bfb731fb5d25f1aa493335a9e71297e485b7aef312c2"
    "1800deef121f1e76426a00665e5c4479674322d4f75edadd46debd5cd992f6ed"
    "090689d0585ff075ec9e99ad690c3395bc4b313370b38ef355acdadcd122975b"
    "12c85ea5db8c6deb4aab71808dcb408fe3d1e7690c43d37b4ce6cc0166fa7daa";
// x = 2 + i with y = sqrt(x^3 + b'): on the twist but, like almost every twist point, not in G2.
constexpr std::string_view kTwistPointOutsideG2Hex =
    "0000000000000000000000000000000000000000000000000000000000000001"
    "0000000000000000000000000000000000000000000000000000000000000002"
    "2b76c179599bb92a963dac85546a005a777f7c13f6a7b75d5918b6b5808f5fde"
    "101f7278419308b95099eca02dcee0c5381f4d26d1d62313f057167f064101ce";
constexpr std::string_view kModulusHex = "30644e72e131a029b85045b68181585d97816a916871ca8d3c208c16d87cfd47";

class Rng : public test::TowerRng<Fp, kXi> {
  public:
    Rng() : TowerRng(1108) {}
};

// ---- fields ----------------------------------------------------------------------------------------------

TEST(Bn254FieldTest, MontgomeryFormRoundTrips) {
    Rng rng;
    test::check_montgomery_form(rng);
}

TEST(Bn254FieldTest, MontgomeryConstantsAreDerivedFromTheModulus) {
    // -p^-1 mod 2^64, R mod p and R^2 mod p, derived at compile time from p, against their published values.
    const auto& m = field::kMontgomery<FpParams>;
    EXPECT_EQ(m.inv, 0x87d20782e4866389ULL);
    EXPECT_EQ(m.r, (Limbs{0xd35d438dc58f0d9dULL, 0x0a78eb28f5c70b3dULL, 0x666ea36f7879462cULL, 0x0e0a77c19a07df2fULL}));
    EXPECT_EQ(m.r2,
              (Limbs{0xf32cfc5b538afa89ULL, 0xb5e71911d44501fbULL, 0x47ab1eff0a417ff6ULL, 0x06d89f71cab8351fULL}));
}

TEST(Bn254FieldTest, TowerLawsAndFrobenius) {
    Rng rng;
    test::check_tower_laws(rng, 20);
}

// ---- curves ----------------------------------------------------------------------------------------------

TEST(Bn254CurveTest, GeneratorsHaveOrderR) {
    EXPECT_TRUE(on_curve(g1_generator()));
    EXPECT_TRUE(on_curve(g2_generator()));
    EXPECT_TRUE(in_g2_subgroup(g2_generator()));
    EXPECT_TRUE(g1_mul(g1_generator(), kGroupOrder).infinity);
    EXPECT_TRUE(g2_mul(g2_generator(), kGroupOrder).infinity);
    const Limbs r_minus_1{kGroupOrder[0] - 1, kGroupOrder[1], kGroupOrder[2], kGroupOrder[3]};
    const G1Affine minus_g = g1_mul(g1_generator(), r_minus_1);
    EXPECT_EQ(minus_g.x, g1_generator().x);
    EXPECT_EQ(minus_g.y, -g1_generator().y);
    EXPECT_TRUE(g1_add(minus_g, g1_generator()).infinity);
}

TEST(Bn254CurveTest, AdditionMatchesScalarMultiplication) {
    const G1Affine g = g1_generator();
    const G1Affine two = g1_add(g, g);
    const G1Affine three = g1_add(two, g);
    const G1Affine three_mul = g1_mul(g, Limbs{3, 0, 0, 0});
    EXPECT_EQ(three.x, three_mul.x);
    EXPECT_EQ(three.y, three_mul.y);
    EXPECT_TRUE(on_curve(three));
    EXPECT_TRUE(g1_mul(g, Limbs{}).infinity);
    EXPECT_TRUE(g1_add(G1Affine{}, G1Affine{}).infinity);
}

TEST(Bn254CurveTest, SubgroupCheckRejectsTwistPointsOutsideG2) {
    const bytes enc = hex(kTwistPointOutsideG2Hex);
    auto q = decode_g2(enc.data());
    ASSERT_FALSE(q.has_value());
    // kNotInSubgroup (not kNotOnCurve): the point passed the curve check first.
    EXPECT_EQ(q.error(), Bn254Error::kNotInSubgroup);
    bytes moved = enc;
    moved[127] ^= 1;
    EXPECT_EQ(decode_g2(moved.data()).error(), Bn254Error::kNotOnCurve);
}

// ---- precompiles through run_precompile -----------------------------------------------------------------

TEST(Bn254PrecompileTest, AddVectors) {
    test::check_vectors(6, "bn254_add.json");
}
TEST(Bn254PrecompileTest, MulVectors) {
    test::check_vectors(7, "bn254_mul.json");
}
TEST(Bn254PrecompileTest, PairingVectors) {
    test::check_vectors(8, "bn254_pairing.json");
}

void expect_failure(uint8_t id, const bytes& input, Bn254Error want) {
    const ExecResult r = run(id, input, 1'000'000);
    EXPECT_EQ(r.status, StatusCode::precompile_failure);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_TRUE(r.output.empty());
    if (id == 6) {
        EXPECT_EQ(ecadd(input).error(), want);
    }
    if (id == 7) {
        EXPECT_EQ(ecmul(input).error(), want);
    }
    if (id == 8) {
        EXPECT_EQ(ecpairing(input).error(), want);
    }
}

TEST(Bn254PrecompileTest, AddRejectsInvalidPoints) {
    const bytes g = hex(kG1Hex);
    const bytes off_curve =
        hex("0000000000000000000000000000000000000000000000000000000000000001"
            "0000000000000000000000000000000000000000000000000000000000000003");
    const bytes p = hex(kModulusHex);
    expect_failure(6, off_curve + g, Bn254Error::kNotOnCurve);
    expect_failure(6, g + off_curve, Bn254Error::kNotOnCurve);
    expect_failure(6, p + bytes(32, 0), Bn254Error::kCoordinateNotInField);  // (p, 0) is not (0, 0)
    expect_failure(6, g + bytes(32, 0) + p, Bn254Error::kCoordinateNotInField);
    // (1, 3) fails even when it is the truncated part of a short input: (1, 0) is not on the curve.
    expect_failure(6, hex("0000000000000000000000000000000000000000000000000000000000000001"), Bn254Error::kNotOnCurve);
}

TEST(Bn254PrecompileTest, AddOfAPointAndItsNegationIsInfinity) {
    const G1Affine g = g1_generator();
    const auto neg = encode_g1(g1_neg(g));
    const ExecResult r = run(6, hex(kG1Hex) + bytes(neg.data(), neg.size()), 150);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, bytes(64, 0));
}

TEST(Bn254PrecompileTest, MulEdgeScalars) {
    const bytes g = hex(kG1Hex);
    ExecResult r = run(7, g + bytes(32, 0), 6000);  // 0 * G
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, bytes(64, 0));
    r = run(7, g, 6000);  // missing scalar reads as 0
    EXPECT_EQ(r.output, bytes(64, 0));
    r = run(7, bytes{}, 6000);  // 0 * infinity
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output, bytes(64, 0));
    const bytes r_plus_1 = hex("30644e72e131a029b85045b68181585d2833e84879b9709143e1f593f0000002");
    r = run(7, g + r_plus_1, 6000);
    EXPECT_EQ(r.output, g);
    // Trailing bytes after 96 are ignored.
    r = run(7, g + r_plus_1 + hex("ff"), 6000);
    EXPECT_EQ(r.output, g);
    EXPECT_EQ(run(7, g + r_plus_1, 5999).status, StatusCode::out_of_gas);
    EXPECT_EQ(run(6, g, 149).status, StatusCode::out_of_gas);
}

TEST(Bn254PrecompileTest, MulRejectsInvalidPoints) {
    const bytes off_curve =
        hex("0000000000000000000000000000000000000000000000000000000000000001"
            "0000000000000000000000000000000000000000000000000000000000000003");
    expect_failure(7, off_curve + bytes(32, 0), Bn254Error::kNotOnCurve);  // even with scalar 0
    expect_failure(7, hex(kModulusHex) + bytes(32, 0) + bytes(32, 1), Bn254Error::kCoordinateNotInField);
}

bytes g1_bytes(const G1Affine& p) {
    const auto e = encode_g1(p);
    return bytes(e.data(), e.size());
}

// EIP-197 encoding of a twist point.
bytes g2_bytes(const G2Affine& q) {
    bytes out(128, 0);
    if (q.infinity) return out;
    const Fp coords[4] = {q.x.c1, q.x.c0, q.y.c1, q.y.c0};
    for (int i = 0; i < 4; ++i) {
        const Limbs raw = coords[i].raw();
        for (int j = 0; j < 32; ++j)
            out[static_cast<size_t>(32 * i + j)] = static_cast<uint8_t>(raw[(31 - j) / 8] >> (8 * ((31 - j) % 8)));
    }
    return out;
}

TEST(Bn254PrecompileTest, PairingIsBilinear) {
    // e(aP, bQ) * e(-abP, Q) = 1 and e(aP, Q) * e(P, -aQ) = 1, while e(aP, bQ) * e(-aP, Q) != 1 for b != 1.
    const Limbs a{0x1234567890abcdefULL, 0x42, 0, 0}, b{0xfedcba9876543210ULL, 0, 7, 0};
    const G1Affine p = g1_generator();
    const G2Affine q = g2_generator();
    const G1Affine ap = g1_mul(p, a);
    const G1Affine abp = g1_mul(ap, b);
    const G2Affine bq = g2_mul(q, b);
    const G2Affine aq = g2_mul(q, a);
    ExecResult r = run(8, g1_bytes(ap) + g2_bytes(bq) + g1_bytes(g1_neg(abp)) + g2_bytes(q), 113000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output.back(), 1);
    r = run(8, g1_bytes(ap) + g2_bytes(q) + g1_bytes(p) + g2_bytes(g2_neg(aq)), 113000);
    EXPECT_EQ(r.output.back(), 1);
    r = run(8, g1_bytes(ap) + g2_bytes(bq) + g1_bytes(g1_neg(ap)) + g2_bytes(q), 113000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(to_hex(r.output), std::string(64, '0'));
    // The same through multi_pairing directly.
    const G1Affine ps[] = {ap, g1_neg(abp)};
    const G2Affine qs[] = {bq, q};
    EXPECT_EQ(multi_pairing(ps, qs), Fp12::one());
    const G1Affine single[] = {p};
    const G2Affine single_q[] = {q};
    EXPECT_NE(multi_pairing(single, single_q), Fp12::one());
}

TEST(Bn254PrecompileTest, PairingOverManyPairsCrossesTheBatchSize) {
    // 17 pairs (one more than a Miller-loop batch): 8 x (e(P, Q) * e(-P, Q)) * e(O, Q) = 1.
    const bytes g = hex(kG1Hex), q = hex(kG2Hex);
    const bytes neg = g1_bytes(g1_neg(g1_generator()));
    bytes input;
    for (int i = 0; i < 8; ++i) input += g + q + neg + q;
    input += bytes(64, 0) + q;
    ExecResult r = run(8, input, 45000 + 17 * 34000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_EQ(r.output.back(), 1);
    // Replacing the last pair by e(P, Q) breaks the balance.
    input.replace(input.size() - 192, 64, g);
    r = run(8, input, 45000 + 17 * 34000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output.back(), 0);
}

TEST(Bn254PrecompileTest, PairingProductSpansBatches) {
    // 16 x e(P, Q) in the first Miller-loop batch (not 1 on its own) and e(-16 P, Q) in the second: the product
    // is 1 only if the batches' Miller values are multiplied, not the first one raised further by the second
    // batch's squarings.
    const bytes q = hex(kG2Hex);
    bytes input;
    for (int i = 0; i < 16; ++i) input += hex(kG1Hex) + q;
    input += g1_bytes(g1_neg(g1_mul(g1_generator(), Limbs{16, 0, 0, 0}))) + q;
    ExecResult r = run(8, input, 45000 + 17 * 34000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output.back(), 1);
    // And 33 pairs (three batches): 32 x e(P, Q) e(-32 P, Q).
    input.clear();
    for (int i = 0; i < 32; ++i) input += hex(kG1Hex) + q;
    input += g1_bytes(g1_neg(g1_mul(g1_generator(), Limbs{32, 0, 0, 0}))) + q;
    r = run(8, input, 45000 + 33 * 34000);
    EXPECT_EQ(r.output.back(), 1);
    // One pair fewer in the first batch breaks it.
    input.replace(0, 192, bytes(64, 0) + q);
    r = run(8, input, 45000 + 33 * 34000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.output.back(), 0);
}

TEST(Bn254PrecompileTest, PairingRejectsInvalidInput) {
    const bytes g = hex(kG1Hex), q = hex(kG2Hex);
    expect_failure(8, g + q + bytes(1, 0), Bn254Error::kBadLength);
    expect_failure(8, (g + q).substr(1), Bn254Error::kBadLength);
    expect_failure(8, g, Bn254Error::kBadLength);
    expect_failure(8, g + hex(kTwistPointOutsideG2Hex), Bn254Error::kNotInSubgroup);
    // Invalid points fail even when paired with the point at infinity.
    expect_failure(8, bytes(64, 0) + hex(kTwistPointOutsideG2Hex), Bn254Error::kNotInSubgroup);
    bytes bad_g1 = g;
    bad_g1[63] = 3;
    expect_failure(8, bad_g1 + bytes(128, 0), Bn254Error::kNotOnCurve);
    bytes bad_q = q;
    bad_q[127] ^= 1;
    expect_failure(8, g + bad_q, Bn254Error::kNotOnCurve);
    bytes big_coord = q;
    std::copy_n(hex(kModulusHex).begin(), 32, big_coord.begin() + 32);
    expect_failure(8, g + big_coord, Bn254Error::kCoordinateNotInField);
    // An invalid second pair fails the whole call.
    expect_failure(8, g + q + g + bad_q, Bn254Error::kNotOnCurve);
    // Too little gas is out of gas, whatever the input.
    EXPECT_EQ(run(8, g + q, 78999).status, StatusCode::out_of_gas);
    EXPECT_EQ(run(8, g + q + bytes(1, 0), 44999).status, StatusCode::out_of_gas);
}

TEST(Bn254PrecompileTest, PairingWithInfinityContributesOne) {
    const bytes g = hex(kG1Hex), q = hex(kG2Hex);
    for (const bytes& input : {bytes(64, 0) + q, g + bytes(128, 0), bytes(192, 0), bytes(384, 0)}) {
        const ExecResult r = run(8, input, 1'000'000);
        EXPECT_EQ(r.status, StatusCode::success);
        EXPECT_EQ(r.output, bytes(31, 0) + bytes(1, 1));
    }
}

// ethereum/tests GeneralStateTests/stZeroKnowledge/ecpairing_*.json pass their precompile input as the `bytes`
// argument of an ABI call (selector, offset, length, data). The expected outcome of each file, from its name
// and the EIP-197 rules.
TEST(Bn254PrecompileTest, EthereumTestsPairingInputs) {
    const std::filesystem::path dir =
        std::filesystem::path(SWARM_FIXTURES_DIR) / "ethereum-tests/GeneralStateTests/stZeroKnowledge";
    if (!std::filesystem::exists(dir)) GTEST_SKIP() << "fixtures not found: " << dir;
    enum Outcome { kTrue, kFalse, kFail };
    const std::map<std::string, Outcome> expected = {
        {"ecpairing_bad_length_191", kFail},
        {"ecpairing_bad_length_193", kFail},
        {"ecpairing_empty_data", kTrue},
        {"ecpairing_empty_data_insufficient_gas", kTrue},
        {"ecpairing_one_point_fail", kFalse},
        {"ecpairing_one_point_insufficient_gas", kFalse},
        {"ecpairing_one_point_not_in_subgroup", kFail},
        {"ecpairing_one_point_with_g1_zero", kTrue},
        {"ecpairing_one_point_with_g2_zero", kTrue},
        {"ecpairing_one_point_with_g2_zero_and_g1_invalid", kFail},
        {"ecpairing_perturb_g2_by_curve_order", kFail},
        {"ecpairing_perturb_g2_by_field_modulus", kFail},
        {"ecpairing_perturb_g2_by_field_modulus_again", kFail},
        {"ecpairing_perturb_g2_by_one", kFail},
        {"ecpairing_perturb_zeropoint_by_curve_order", kFail},
        {"ecpairing_perturb_zeropoint_by_field_modulus", kFail},
        {"ecpairing_perturb_zeropoint_by_one", kFail},
        {"ecpairing_three_point_fail_1", kFalse},
        {"ecpairing_three_point_match_1", kTrue},
        {"ecpairing_two_point_fail_1", kFalse},
        {"ecpairing_two_point_fail_2", kFalse},
        {"ecpairing_two_point_match_1", kTrue},
        {"ecpairing_two_point_match_2", kTrue},
        {"ecpairing_two_point_match_3", kTrue},
        {"ecpairing_two_point_match_4", kTrue},
        {"ecpairing_two_point_match_5", kTrue},
        {"ecpairing_two_point_oog", kTrue},
        {"ecpairing_two_points_with_one_g2_zero", kFalse},
    };
    size_t checked = 0;
    for (const auto& [name, outcome] : expected) {
        SCOPED_TRACE(name);
        std::ifstream in(dir / (name + ".json"));
        ASSERT_TRUE(in.good());
        const auto j = nlohmann::json::parse(in);
        const bytes data = hex(j.begin()->at("transaction").at("data").at(0).get<std::string>());
        ASSERT_GE(data.size(), 68u);
        const auto word_at = [&](size_t off) {
            uint64_t v = 0;
            for (size_t i = off + 24; i < off + 32; ++i) v = (v << 8) | data.at(i);
            return v;
        };
        const uint64_t offset = word_at(4);
        const uint64_t length = word_at(4 + offset);
        ASSERT_LE(4 + offset + 32 + length, data.size());
        const bytes input = data.substr(4 + offset + 32, length);
        const ExecResult r = run(8, input, 10'000'000);
        if (outcome == kFail) {
            EXPECT_EQ(r.status, StatusCode::precompile_failure);
        } else {
            EXPECT_EQ(r.status, StatusCode::success);
            EXPECT_EQ(r.output, bytes(31, 0) + bytes(1, outcome == kTrue ? 1 : 0));
        }
        ++checked;
    }
    EXPECT_EQ(checked, expected.size());
}

TEST(Bn254PrecompileTest, RandomInputsNeverCrash) {
    // Garbage of every length around the fixed input sizes: each call either succeeds or fails cleanly.
    std::mt19937_64 rng(197);
    for (size_t len : {0, 1, 31, 63, 64, 65, 95, 96, 127, 128, 129, 191, 192, 193, 384}) {
        for (int k = 0; k < 4; ++k) {
            bytes input(len, 0);
            for (auto& b : input) b = static_cast<uint8_t>(rng());
            for (uint8_t id : {6, 7, 8}) test::expect_success_or_clean_failure(run(id, input, 10'000'000));
        }
    }
}

}  // namespace
}  // namespace swarm::vm
