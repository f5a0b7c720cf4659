#include "vm/precompiles/kzg.hpp"

#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "tests/vm/precompiles/kzg_fixtures.hpp"
#include "tests/vm/precompiles/test_util.hpp"
#include "vm/crypto/hashes.hpp"
#include "vm/precompiles/bls12_381.hpp"

namespace swarm::vm {
namespace {

using namespace bls12_381;
using kzg::KzgError;
using test::hex;
using test::run;

using test::KzgCase;
using test::TrustedSetup;

constexpr uint8_t kPointEvaluation = 0x0a;

std::vector<KzgCase> read_cases() {
    std::vector<KzgCase> cases;
    for (const auto& d : test::kzg_case_dirs()) {
        auto c = test::read_kzg_case(d);
        if (!c) {
            ADD_FAILURE() << c.error().message;
            continue;
        }
        cases.push_back(std::move(*c));
    }
    return cases;
}

TrustedSetup read_setup() {
    auto s = test::read_trusted_setup();
    EXPECT_TRUE(s.has_value()) << s.error().message;
    return s.value_or(TrustedSetup{});
}

// ---- helpers ---------------------------------------------------------------------------------------------

bytes versioned_hash(bytes_view commitment) {
    Hash h = sha256(commitment);
    h.bytes[0] = kzg::kVersionedHashVersion;
    return bytes(h.view());
}

// The precompile input for a case (lengths as given, so a wrong-length field gives a wrong-length input).
bytes precompile_input(const bytes& commitment, const bytes& z, const bytes& y, const bytes& proof) {
    return versioned_hash(commitment) + z + y + commitment + proof;
}

// FIELD_ELEMENTS_PER_BLOB and BLS_MODULUS as 32-byte words.
const std::string kSuccessOutput =
    "0000000000000000000000000000000000000000000000000000000000001000"
    "73eda753299d7d483339d80809a1d80553bda402fffe5bfeffffffff00000001";

template <size_t N>
std::optional<std::span<const uint8_t, N>> fixed(const bytes& b) {
    if (b.size() != N) return std::nullopt;
    return std::span<const uint8_t, N>(b.data(), N);
}

// The consensus specs' verify_kzg_proof_impl as written, e(P - y G1, -G2) e(proof, [tau] G2 - z G2) == 1, with
// the scalar products in G2 and no prepared lines, for inputs known to be valid.
bool spec_pairing_check(std::span<const uint8_t, 48> commitment, std::span<const uint8_t, 32> z,
                        std::span<const uint8_t, 32> y, std::span<const uint8_t, 48> proof) {
    const G1Affine p = *decompress_g1(commitment);
    const G1Affine pi = *decompress_g1(proof);
    const G2Affine tau = *decompress_g2(kzg::kTauG2);
    const auto scalar = [](std::span<const uint8_t, 32> b) { return field::load_be<4>(b.data()); };
    const G1Affine p_minus_y = g1_add(p, g1_neg(g1_mul(g1_generator(), scalar(y))));
    const G2Affine x_minus_z = g2_add(tau, g2_neg(g2_mul(g2_generator(), scalar(z))));
    const G1Affine ps[] = {p_minus_y, pi};
    const G2Affine qs[] = {g2_neg(g2_generator()), x_minus_z};
    return multi_pairing(ps, qs) == Fp12::one();
}

std::optional<KzgError> expected_error(const std::string& name) {
    if (name.find("invalid_commitment") != std::string::npos) return KzgError::kBadCommitment;
    if (name.find("invalid_proof") != std::string::npos) return KzgError::kBadProof;
    if (name.find("invalid_z") != std::string::npos) return KzgError::kZNotInField;
    if (name.find("invalid_y") != std::string::npos) return KzgError::kYNotInField;
    return std::nullopt;
}

// ---- the consensus-spec vectors --------------------------------------------------------------------------

TEST(KzgVectorsTest, EveryVerifyKzgProofCase) {
    const std::vector<KzgCase> cases = read_cases();
    ASSERT_GE(cases.size(), 122u) << "verify_kzg_proof cases in " << test::kKzgFixtures;
    std::map<std::string, size_t> outcomes;
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const bytes& commitment = c.input.at("commitment");
        const bytes &z = c.input.at("z"), &y = c.input.at("y"), &proof = c.input.at("proof");
        const auto cs = fixed<48>(commitment), ps = fixed<48>(proof);
        const auto zs = fixed<32>(z), ys = fixed<32>(y);
        if (cs && ps && zs && ys) {
            const auto r = kzg::verify_kzg_proof(*cs, *zs, *ys, *ps);
            if (c.output) {
                ASSERT_TRUE(r.has_value()) << to_string(r.error());
                EXPECT_EQ(*r, *c.output);
                EXPECT_EQ(spec_pairing_check(*cs, *zs, *ys, *ps), *c.output);
            } else {
                ASSERT_FALSE(r.has_value());
                const auto want = expected_error(c.name);
                ASSERT_TRUE(want.has_value()) << "an invalid case of an unknown kind";
                EXPECT_EQ(r.error(), *want) << to_string(r.error());
            }
        } else {
            // A field of the wrong length: an error in the specs; here the types cannot hold it, and the
            // precompile refuses the input's length.
            EXPECT_FALSE(c.output.has_value());
            EXPECT_EQ(kzg::point_evaluation(precompile_input(commitment, z, y, proof)).error(),
                      KzgError::kBadInputLength);
        }
        outcomes[!c.output ? "null" : *c.output ? "true" : "false"]++;
    }
    // The set's composition, so that a reader that lost cases or outputs cannot pass.
    EXPECT_EQ(outcomes["true"], 54u);
    EXPECT_EQ(outcomes["false"], 48u);
    EXPECT_EQ(outcomes["null"], 20u);
}

TEST(KzgVectorsTest, EveryCaseThroughThePrecompile) {
    const std::vector<KzgCase> cases = read_cases();
    ASSERT_GE(cases.size(), 122u);
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const bytes input =
            precompile_input(c.input.at("commitment"), c.input.at("z"), c.input.at("y"), c.input.at("proof"));
        const ExecResult r = run(kPointEvaluation, input, 60'000);
        if (c.output == true) {
            EXPECT_EQ(r.status, StatusCode::success);
            EXPECT_EQ(r.gas_left, 10'000);
            EXPECT_EQ(to_hex(r.output), kSuccessOutput);
        } else {
            // An incorrect proof and an invalid input both fail, consuming all gas (EIP-4844).
            EXPECT_EQ(r.status, StatusCode::precompile_failure);
            EXPECT_EQ(r.gas_left, 0);
            EXPECT_TRUE(r.output.empty());
        }
    }
}

// ---- the trusted setup -----------------------------------------------------------------------------------

TEST(KzgTrustedSetupTest, BuiltInTauIsTheSetupsG2PointOne) {
    const TrustedSetup s = read_setup();
    ASSERT_EQ(s.g2_monomial.size(), 65u);
    EXPECT_EQ(to_hex(bytes(kzg::kTauG2.data(), kzg::kTauG2.size())), s.g2_monomial[1]);
    // Point 0 of either monomial list is the generator.
    EXPECT_EQ(to_hex(bytes(compress_g2(g2_generator()).data(), 96)), s.g2_monomial[0]);
    ASSERT_FALSE(s.g1_monomial.empty());
    EXPECT_EQ(to_hex(bytes(compress_g1(g1_generator()).data(), 48)), s.g1_monomial[0]);
}

TEST(KzgTrustedSetupTest, SetupPointsDecodeAndPairConsistently) {
    const TrustedSetup s = read_setup();
    ASSERT_EQ(s.g2_monomial.size(), 65u);
    ASSERT_GE(s.g1_monomial.size(), 3u);
    std::vector<G2Affine> g2;
    for (const auto& h : s.g2_monomial) {
        const bytes b = hex(h);
        ASSERT_EQ(b.size(), 96u);
        const auto q = decompress_g2(std::span<const uint8_t, 96>(b.data(), 96));
        ASSERT_TRUE(q.has_value()) << h << ": " << to_string(q.error());
        EXPECT_EQ(to_hex(bytes(compress_g2(*q).data(), 96)), h);
        g2.push_back(*q);
    }
    std::vector<G1Affine> g1;
    // Every 64th G1 point of both forms (all 8192 would take a few seconds of subgroup checks).
    for (const auto* list : {&s.g1_monomial, &s.g1_lagrange}) {
        for (size_t i = 0; i < list->size(); i += i < 4 ? 1 : 64) {
            const bytes b = hex((*list)[i]);
            ASSERT_EQ(b.size(), 48u);
            const auto p = decompress_g1(std::span<const uint8_t, 48>(b.data(), 48));
            ASSERT_TRUE(p.has_value()) << (*list)[i] << ": " << to_string(p.error());
            if (list == &s.g1_monomial && i < 3) g1.push_back(*p);
        }
    }
    // The powers of tau agree across the groups: e([tau^i] G1, [tau^j] G2) depends on i + j only.
    const auto e = [](const G1Affine& p, const G2Affine& q) {
        const G1Affine ps[] = {p};
        const G2Affine qs[] = {q};
        return multi_pairing(ps, qs);
    };
    EXPECT_EQ(e(g1[1], g2[0]), e(g1[0], g2[1]));
    EXPECT_EQ(e(g1[2], g2[0]), e(g1[1], g2[1]));
    EXPECT_EQ(e(g1[2], g2[0]), e(g1[0], g2[2]));
    EXPECT_NE(e(g1[1], g2[0]), e(g1[0], g2[2]));
}

// ---- the precompile --------------------------------------------------------------------------------------

// A proof that needs no knowledge of tau: the constant polynomial c has commitment c G1 and, at any z, the
// value c and the quotient 0, whose commitment (the proof) is the point at infinity.
struct ConstantProof {
    bytes commitment, z, y, proof;
    bytes input() const { return precompile_input(commitment, z, y, proof); }
};

ConstantProof constant_proof(uint64_t c, uint64_t z) {
    ConstantProof p;
    const auto cg = compress_g1(g1_mul(g1_generator(), field::Limbs<4>{c, 0, 0, 0}));
    p.commitment = bytes(cg.data(), cg.size());
    p.z = bytes(32, 0);
    field::store_be(field::Limbs<4>{z, 0, 0, 0}, p.z.data());
    p.y = bytes(32, 0);
    field::store_be(field::Limbs<4>{c, 0, 0, 0}, p.y.data());
    p.proof = bytes(48, 0);
    p.proof[0] = 0xc0;
    return p;
}

bytes modulus_word() {
    bytes r(32, 0);
    field::store_be(kGroupOrder, r.data());
    return r;
}

TEST(KzgPrecompileTest, AddressGasAndOutput) {
    EXPECT_TRUE(is_precompile(test::precompile_address(0x0a)));
    EXPECT_FALSE(is_precompile(test::precompile_address(0x0b)));
    for (size_t len : {0, 1, 191, 192, 193, 100000})
        EXPECT_EQ(precompile_gas_cost(test::precompile_address(0x0a), bytes(len, 0)), 50'000) << len;

    const bytes input = constant_proof(7, 12345).input();
    ExecResult r = run(kPointEvaluation, input, 50'000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_EQ(to_hex(r.output), kSuccessOutput);
    r = run(kPointEvaluation, input, 1'000'000);
    EXPECT_EQ(r.gas_left, 950'000);
    // One gas short is out of gas, before the input is looked at.
    r = run(kPointEvaluation, input, 49'999);
    EXPECT_EQ(r.status, StatusCode::out_of_gas);
    EXPECT_EQ(r.gas_left, 0);
    EXPECT_TRUE(r.output.empty());
}

void expect_failure(const bytes& input, KzgError want) {
    const ExecResult r = run(kPointEvaluation, input, 1'000'000);
    EXPECT_EQ(r.status, StatusCode::precompile_failure);
    EXPECT_EQ(r.gas_left, 0) << "EIP-4844: a failure consumes all gas";
    EXPECT_TRUE(r.output.empty());
    const auto e = kzg::point_evaluation(input);
    ASSERT_FALSE(e.has_value());
    EXPECT_EQ(e.error(), want) << to_string(e.error());
}

TEST(KzgPrecompileTest, RejectsEveryInvalidInput) {
    const ConstantProof ok = constant_proof(7, 12345);
    const bytes good = ok.input();
    ASSERT_TRUE(kzg::point_evaluation(good).has_value());

    expect_failure(bytes{}, KzgError::kBadInputLength);
    expect_failure(good.substr(0, 191), KzgError::kBadInputLength);
    expect_failure(good + bytes(1, 0), KzgError::kBadInputLength);
    expect_failure(bytes(192, 0), KzgError::kVersionedHashMismatch);
    for (uint8_t version : {0x00, 0x02, 0xff}) {
        bytes bad = good;
        bad[0] = version;
        expect_failure(bad, KzgError::kVersionedHashMismatch);
    }
    bytes bad_hash = good;
    bad_hash[31] ^= 1;
    expect_failure(bad_hash, KzgError::kVersionedHashMismatch);
    // z and y must be below BLS_MODULUS; r - 1 is fine.
    ConstantProof big_z = ok;
    big_z.z = modulus_word();
    expect_failure(big_z.input(), KzgError::kZNotInField);
    big_z.z.back() -= 1;
    EXPECT_TRUE(kzg::point_evaluation(big_z.input()).has_value());
    // y + r is the same field element as y: it is refused, not reduced.
    ConstantProof big_y = ok;
    big_y.y = modulus_word();
    big_y.y.back() += 7;
    expect_failure(big_y.input(), KzgError::kYNotInField);
    // A wrong value.
    ConstantProof wrong = ok;
    wrong.y.back() += 1;
    expect_failure(wrong.input(), KzgError::kProofRejected);
    // An invalid commitment or proof encoding (the commitment's versioned hash made to match).
    ConstantProof bad_commitment = ok;
    bad_commitment.commitment[0] &= 0x7f;
    expect_failure(bad_commitment.input(), KzgError::kBadCommitment);
    ConstantProof bad_proof = ok;
    bad_proof.proof[47] = 1;  // infinity flag with a coordinate bit
    expect_failure(bad_proof.input(), KzgError::kBadProof);
    // A proof of another valid point fails the pairing check.
    ConstantProof other_proof = ok;
    const auto g = compress_g1(g1_generator());
    other_proof.proof = bytes(g.data(), g.size());
    expect_failure(other_proof.input(), KzgError::kProofRejected);
}

TEST(KzgPrecompileTest, ZeroCommitmentAndZeroValue) {
    // The zero polynomial: commitment and proof at infinity, y = 0, at any z (zeros_inputs_correct_versioned_hash
    // of the state tests is the case z = 0).
    ConstantProof zero = constant_proof(0, 0);
    EXPECT_EQ(zero.commitment[0], 0xc0);
    const ExecResult r = run(kPointEvaluation, zero.input(), 50'000);
    EXPECT_EQ(r.status, StatusCode::success);
    EXPECT_EQ(to_hex(r.output), kSuccessOutput);
}

TEST(KzgPrecompileTest, RandomInputsNeverCrash) {
    // Garbage with a matching versioned hash, so that the decoders see it: every call succeeds or fails cleanly.
    std::mt19937_64 rng(4844);
    for (int k = 0; k < 40; ++k) {
        bytes tail(160, 0);
        for (auto& b : tail) b = static_cast<uint8_t>(rng());
        if (k % 2 == 0) tail[64] |= 0x80;        // a compressed commitment, to reach the curve checks
        if (k % 4 == 0) tail[0] = tail[32] = 0;  // z and y in range
        const bytes commitment = tail.substr(64, 48);
        const bytes input = versioned_hash(commitment) + tail;
        test::expect_success_or_clean_failure(run(kPointEvaluation, input, 1'000'000));
    }
}

}  // namespace
}  // namespace swarm::vm
