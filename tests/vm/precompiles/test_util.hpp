#pragma once
// Helpers shared by the precompile tests: hex, addresses, and the JSON vector files beside the tests.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/precompiles/precompiles.hpp"
#include "vm/precompiles/tower.hpp"

namespace swarm::vm {
/// Readable status codes in test failure messages (found by GoogleTest through argument-dependent lookup).
inline void PrintTo(StatusCode s, std::ostream* os) {
    static constexpr const char* kNames[] = {"success",
                                             "revert",
                                             "out_of_gas",
                                             "invalid_instruction",
                                             "undefined_instruction",
                                             "stack_overflow",
                                             "stack_underflow",
                                             "bad_jump_destination",
                                             "invalid_memory_access",
                                             "call_depth_exceeded",
                                             "static_mode_violation",
                                             "precompile_failure",
                                             "contract_validation_failure",
                                             "argument_out_of_range",
                                             "insufficient_balance",
                                             "nonce_overflow",
                                             "address_collision",
                                             "internal_error"};
    const auto i = static_cast<size_t>(s);
    *os << (i < std::size(kNames) ? kNames[i] : "unknown status");
}
}  // namespace swarm::vm

namespace swarm::vm::test {

inline bytes hex(std::string_view h) {
    auto b = from_hex(h);
    EXPECT_TRUE(b.has_value()) << "bad hex in test: " << h;
    return b.value_or(bytes{});
}

inline Address precompile_address(uint8_t id) {
    Address a;
    a.bytes[19] = id;
    return a;
}

inline ExecResult run(uint8_t id, bytes_view input, int64_t gas) {
    return run_precompile(precompile_address(id), input, gas);
}

struct Vector {
    std::string name;
    bytes input;
    std::string expected;  // lower-case hex
    int64_t gas = 0;
};

/// Reads tests/vm/precompiles/vectors/<file>: {"source": ..., "vectors": [{name, input, expected, gas}]}.
inline std::vector<Vector> load_vectors(const std::string& file) {
    const std::string path = std::string(SWARM_SOURCE_DIR) + "/tests/vm/precompiles/vectors/" + file;
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << "cannot open " << path;
    std::vector<Vector> out;
    if (!in.good()) return out;
    const auto j = nlohmann::json::parse(in);
    for (const auto& v : j.at("vectors"))
        out.push_back({v.at("name").get<std::string>(), hex(v.at("input").get<std::string>()),
                       v.at("expected").get<std::string>(), v.at("gas").get<int64_t>()});
    EXPECT_FALSE(out.empty()) << path;
    return out;
}

/// Runs every vector at precompile `id` with exactly its gas (expecting gas_left 0 and the output), then with
/// one gas less (expecting out_of_gas).
inline void check_vectors(uint8_t id, const std::string& file) {
    for (const auto& v : load_vectors(file)) {
        SCOPED_TRACE(file + ": " + v.name);
        const ExecResult ok = run(id, v.input, v.gas);
        EXPECT_EQ(ok.status, StatusCode::success);
        EXPECT_EQ(ok.gas_left, 0);
        EXPECT_EQ(to_hex(ok.output), v.expected);
        EXPECT_EQ(precompile_gas_cost(precompile_address(id), v.input), v.gas);
        const ExecResult oog = run(id, v.input, v.gas - 1);
        EXPECT_EQ(oog.status, StatusCode::out_of_gas);
        EXPECT_EQ(oog.gas_left, 0);
        EXPECT_TRUE(oog.output.empty());
    }
}

/// Uniformly random elements of the tower over the prime field F (rejection sampling below p) and 256-bit
/// scalars below 2^252, from a fixed seed.
template <class F, unsigned kXi>
class TowerRng {
  public:
    explicit TowerRng(uint64_t seed) : rng_(seed) {}

    F fp() {
        constexpr auto& p = F::kMont.modulus;
        constexpr int top_bits = 64 - __builtin_clzll(p[F::kLimbs - 1]);
        typename F::Raw l{};
        do {
            for (auto& w : l) w = rng_();
            l[F::kLimbs - 1] &= top_bits == 64 ? ~0ULL : (1ULL << top_bits) - 1;
        } while (!field::less(l, p));
        return F::from_raw(l);
    }
    field::Fp2<F> fp2() { return {fp(), fp()}; }
    field::Fp6<F, kXi> fp6() { return {fp2(), fp2(), fp2()}; }
    field::Fp12<F, kXi> fp12() { return {fp6(), fp6()}; }
    field::Limbs<4> scalar() { return {rng_(), rng_(), rng_(), rng_() & 0x0fffffffffffffffULL}; }

  private:
    std::mt19937_64 rng_;
};

/// Montgomery form: small values, p - 1 = -1 and round trips of random elements.
template <class F, unsigned kXi>
void check_montgomery_form(TowerRng<F, kXi>& rng) {
    typename F::Raw five{}, one{};
    five[0] = 5;
    one[0] = 1;
    EXPECT_EQ(F::from_u64(5).raw(), five);
    EXPECT_EQ(F::one().raw(), one);
    const auto p_minus_1 = field::sub_small(F::kMont.modulus, 1);
    EXPECT_EQ(F::from_raw(p_minus_1) + F::one(), F::zero());
    EXPECT_EQ((F::zero() - F::one()).raw(), p_minus_1);
    EXPECT_EQ(F::from_raw(p_minus_1) * F::from_raw(p_minus_1), F::one());  // (-1)^2
    EXPECT_EQ(F::from_u64(6) * F::from_u64(7), F::from_u64(42));
    EXPECT_EQ(F::kMont.modulus[0] * F::kMont.inv, ~0ULL);  // p * (-p^-1) = -1 mod 2^64
    for (int i = 0; i < 50; ++i) {
        const F a = rng.fp();
        EXPECT_EQ(F::from_raw(a.raw()), a);
    }
}

/// The laws of the tower over F with xi = kXi + i on random elements: ring laws, inverses (zero to zero),
/// squaring, the sparse products against dense ones, i^2 = -1, v^3 = xi, w^2 = v, and the Frobenius map as the
/// p-th power (of order 12, its sixth power the conjugation).
template <class F, unsigned kXi>
void check_tower_laws(TowerRng<F, kXi>& rng, int iterations) {
    using Fp2 = field::Fp2<F>;
    using Fp6 = field::Fp6<F, kXi>;
    using Fp12 = field::Fp12<F, kXi>;
    const Fp2 xi{F::from_u64(kXi), F::one()};
    for (int i = 0; i < iterations; ++i) {
        const F a = rng.fp(), b = rng.fp(), c = rng.fp();
        EXPECT_EQ(a * inv(a), F::one());
        EXPECT_EQ(a * (b + c), a * b + a * c);
        EXPECT_EQ((a - b) + b, a);
        const Fp2 x = rng.fp2(), y = rng.fp2();
        EXPECT_EQ(x * inv(x), Fp2::one());
        EXPECT_EQ(sqr(x), x * x);
        EXPECT_EQ(field::mul_by_xi<kXi>(x), x * xi);
        EXPECT_EQ(x * y, y * x);
        const Fp6 s = rng.fp6(), t = rng.fp6();
        EXPECT_EQ(s * inv(s), Fp6::one());
        EXPECT_EQ(sqr(s), s * s);
        EXPECT_EQ(mul_by_01(s, x, y), (s * Fp6{x, y, Fp2::zero()}));
        EXPECT_EQ(mul_by_1(s, x), (s * Fp6{Fp2::zero(), x, Fp2::zero()}));
        EXPECT_EQ(mul_by_v(s), (s * Fp6{Fp2::zero(), Fp2::one(), Fp2::zero()}));
        EXPECT_EQ(s * t, t * s);
        const Fp12 f = rng.fp12(), g = rng.fp12();
        EXPECT_EQ(f * inv(f), Fp12::one());
        EXPECT_EQ(inv(inv(f)), f);
        EXPECT_EQ(sqr(f), f * f);
        EXPECT_EQ((f * g) * f, f * (g * f));
        // Line values: l0 + l1 w + l3 w^3 = l0 + (l1 + l3 v) w and l0 + l2 w^2 + l3 w^3 = (l0 + l2 v) + (l3 v) w.
        EXPECT_EQ(field::mul_by_w013(f, x, y, x + y),
                  (f * Fp12{{x, Fp2::zero(), Fp2::zero()}, {y, x + y, Fp2::zero()}}));
        EXPECT_EQ(field::mul_by_w023(f, x, y, x + y),
                  (f * Fp12{{x, y, Fp2::zero()}, {Fp2::zero(), x + y, Fp2::zero()}}));
    }
    EXPECT_EQ(inv(F::zero()), F::zero());
    EXPECT_EQ(inv(Fp12{}), Fp12{});
    EXPECT_EQ(sqr(Fp2{F::zero(), F::one()}), -Fp2::one());
    const Fp6 v{Fp2::zero(), Fp2::one(), Fp2::zero()};
    EXPECT_EQ(v * v * v, (Fp6{xi, Fp2::zero(), Fp2::zero()}));
    EXPECT_EQ(sqr(Fp12{Fp6::zero(), Fp6::one()}), (Fp12{v, Fp6::zero()}));

    const Fp12 f = rng.fp12();
    EXPECT_EQ(frobenius(f), field::pow(f, F::kMont.modulus));
    EXPECT_EQ(frobenius(f * f), frobenius(f) * frobenius(f));
    Fp12 g = f;
    for (int i = 0; i < 6; ++i) g = frobenius(g);
    EXPECT_EQ(g, conj(f));
    for (int i = 0; i < 6; ++i) g = frobenius(g);
    EXPECT_EQ(g, f);
}

/// A call on garbage either succeeds or fails cleanly: precompile_failure with no gas left.
inline void expect_success_or_clean_failure(const ExecResult& r) {
    EXPECT_TRUE(r.status == StatusCode::success || r.status == StatusCode::precompile_failure);
    if (r.status == StatusCode::precompile_failure) {
        EXPECT_EQ(r.gas_left, 0);
        EXPECT_TRUE(r.output.empty());
    }
}

}  // namespace swarm::vm::test
