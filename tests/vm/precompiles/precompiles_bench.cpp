// Timings of the expensive precompiles (not run by CTest): ecrecover, bn254 add/mul/pairing, modexp, blake2f
// and the KZG point evaluation (its input read from ../shared/fixtures/kzg at run time).

#include <benchmark/benchmark.h>

#include "tests/vm/precompiles/kzg_fixtures.hpp"
#include "vm/base/bytes.hpp"
#include "vm/crypto/hashes.hpp"
#include "vm/precompiles/bls12_381.hpp"
#include "vm/precompiles/bn254.hpp"
#include "vm/precompiles/precompiles.hpp"

namespace swarm::vm {
namespace {

bytes hex(std::string_view h) {
    return from_hex(h).value_or(bytes{});
}

Address precompile(uint8_t id) {
    Address a;
    a.bytes[19] = id;
    return a;
}

void run_case(benchmark::State& state, uint8_t id, const bytes& input) {
    for (auto _ : state) {
        ExecResult r = run_precompile(precompile(id), input, 100'000'000);
        benchmark::DoNotOptimize(r);
        if (r.status != StatusCode::success) state.SkipWithError("precompile failed");
    }
}

const std::string kG1 =
    "0000000000000000000000000000000000000000000000000000000000000001"
    "0000000000000000000000000000000000000000000000000000000000000002";
const std::string kG2 =
    "198e9393920d483a7260bfb731fb5d25f1aa493335a9e71297e485b7aef312c2"
    "1800deef121f1e76426a00665e5c4479674322d4f75edadd46debd5cd992f6ed"
    "090689d0585ff075ec9e99ad690c3395bc4b313370b38ef355acdadcd122975b"
    "12c85ea5db8c6deb4aab71808dcb408fe3d1e7690c43d37b4ce6cc0166fa7daa";

void BM_Ecrecover(benchmark::State& state) {
    run_case(state, 1,
             hex("18c547e4f7b0f325ad1e56f57e26c745b09a3e503d86e00e5255ff7f715d3d1c"
                 "000000000000000000000000000000000000000000000000000000000000001c"
                 "73b1693892219d736caba55bdb67216e485557ea6b6af75f37096c9aa6a5a75f"
                 "eeb940b1d03b21e36b0e47e79769f095fe2ab855bd91e3a38756b7d75a9c4549"));
}
BENCHMARK(BM_Ecrecover);

void BM_Bn254Add(benchmark::State& state) {
    run_case(state, 6,
             hex("18b18acfb4c2c30276db5411368e7185b311dd124691610c5d3b74034e093dc9063c909c4720840cb5134cb9f59fa74975"
                 "5796819658d32efc0d288198f3726607c2b7f58a84bd6145f00c9c2bc0bb1a187f20ff2c92963a88019e7c6a014eed0661"
                 "4e20c147e940f2d70da3f74c9a17df361706a4485c742bd6788478fa17d7"));
}
BENCHMARK(BM_Bn254Add);

void BM_Bn254Mul(benchmark::State& state) {
    run_case(state, 7, hex(kG1 + "1a2b3c4d5e6f708192a3b4c5d6e7f8091a2b3c4d5e6f708192a3b4c5d6e7f809"));
}
BENCHMARK(BM_Bn254Mul);

void BM_Bn254Pairing(benchmark::State& state) {
    // Pairs of e(P, Q) * e(-P, Q) repeated: state.range(0) pairs in total.
    const bytes neg =
        hex("0000000000000000000000000000000000000000000000000000000000000001"
            "30644e72e131a029b85045b68181585d97816a916871ca8d3c208c16d87cfd45");
    bytes input;
    for (int64_t i = 0; i < state.range(0); ++i) input += (i % 2 == 0 ? hex(kG1) : neg) + hex(kG2);
    run_case(state, 8, input);
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Bn254Pairing)->Arg(2)->Arg(4)->Arg(10)->Unit(benchmark::kMillisecond);

void BM_Bn254G2SubgroupCheck(benchmark::State& state) {
    const bn254::G2Affine q = bn254::g2_generator();
    for (auto _ : state) benchmark::DoNotOptimize(bn254::in_g2_subgroup(q));
}
BENCHMARK(BM_Bn254G2SubgroupCheck)->Unit(benchmark::kMicrosecond);

void BM_Modexp2048(benchmark::State& state) {
    // 2048-bit base, exponent and odd modulus (all bytes set), as in an RSA-2048 private-key operation.
    bytes input;
    for (int i = 0; i < 3; ++i) {
        bytes w(32, 0);
        w[30] = 0x01;  // 256 bytes
        input += w;
    }
    for (int i = 0; i < 256; ++i) input.push_back(static_cast<uint8_t>(0x5a ^ i));
    for (int i = 0; i < 256; ++i) input.push_back(static_cast<uint8_t>(0xc3 + 7 * i));
    for (int i = 0; i < 256; ++i) input.push_back(static_cast<uint8_t>(0xf1 - 3 * i));
    input.back() |= 1;
    run_case(state, 5, input);
}
BENCHMARK(BM_Modexp2048)->Unit(benchmark::kMillisecond);

void BM_Blake2f12Rounds(benchmark::State& state) {
    bytes input(213, 0);
    input[3] = 12;
    input[212] = 1;
    run_case(state, 9, input);
}
BENCHMARK(BM_Blake2f12Rounds);

// A correct proof of the consensus-spec vectors with a commitment and proof off infinity and z, y full-size
// field elements, so that both pairs enter the Miller loop and both scalar multiplications are full length.
void BM_KzgPointEvaluation(benchmark::State& state) {
    const auto c = test::read_kzg_case(test::kKzgFixtures / "tests/verify_kzg_proof/kzg-mainnet" /
                                       "verify_kzg_proof_case_correct_proof_2_5");
    if (!c) {
        state.SkipWithError(c.error().message.c_str());
        return;
    }
    const bytes& commitment = c->input.at("commitment");
    Hash h = sha256(commitment);
    h.bytes[0] = 0x01;
    run_case(state, 10, bytes(h.view()) + c->input.at("z") + c->input.at("y") + commitment + c->input.at("proof"));
}
BENCHMARK(BM_KzgPointEvaluation)->Unit(benchmark::kMicrosecond);

// The parts of a point evaluation: one G1 decompression (with its subgroup check) and the two-pair pairing.
void BM_Bls12381G1Decompress(benchmark::State& state) {
    const auto enc = bls12_381::compress_g1(bls12_381::g1_generator());
    for (auto _ : state) benchmark::DoNotOptimize(bls12_381::decompress_g1(enc));
}
BENCHMARK(BM_Bls12381G1Decompress)->Unit(benchmark::kMicrosecond);

void BM_Bls12381Pairing2(benchmark::State& state) {
    const bls12_381::G1Affine ps[] = {bls12_381::g1_generator(), bls12_381::g1_neg(bls12_381::g1_generator())};
    const bls12_381::G2Affine qs[] = {bls12_381::g2_generator(), bls12_381::g2_generator()};
    for (auto _ : state) benchmark::DoNotOptimize(bls12_381::multi_pairing(ps, qs));
}
BENCHMARK(BM_Bls12381Pairing2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace swarm::vm

BENCHMARK_MAIN();
