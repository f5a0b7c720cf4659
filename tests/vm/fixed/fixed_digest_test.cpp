// Same bits in every build: a digest of exp, sqrt, mul, div, mul_div and accumulator results over a fixed
// grid must equal a constant recorded once. The test is run in Debug and Release builds (and under the
// sanitizers, where SWARM_SANITIZE is on); any optimisation-dependent result, such as one that relied on
// undefined behaviour, changes the digest.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <limits>

#include "tests/vm/fixed/fixed_test_util.hpp"
#include "vm/fixed/accumulator.hpp"
#include "vm/fixed/exp.hpp"
#include "vm/fixed/fixed.hpp"
#include "vm/fixed/sqrt.hpp"

using namespace swarm::vm;
using swarm::vm::test::SplitMix64;

namespace {

/// FNV-1a over 64-bit words.
class Fnv1a {
public:
    void word(uint64_t w) {
        for (int i = 0; i < 8; ++i) {
            h_ ^= (w >> (8 * i)) & 0xff;
            h_ *= 0x100000001b3ull;
        }
    }
    template <int F>
    void result(const FixedResult<F>& r) {
        if (r) {
            word(static_cast<uint64_t>(r->raw()));
        } else {
            word(0xe000000000000000ull | static_cast<uint64_t>(r.error()));
        }
    }
    uint64_t value() const { return h_; }

private:
    uint64_t h_ = 0xcbf29ce484222325ull;
};

int64_t clamp_raw(__int128 v) {
    if (v > std::numeric_limits<int64_t>::max()) return std::numeric_limits<int64_t>::max();
    if (v < std::numeric_limits<int64_t>::min()) return std::numeric_limits<int64_t>::min();
    return static_cast<int64_t>(v);
}

/// A digest of every operation's result (value or error) over a seeded grid of n points.
template <int F>
uint64_t digest(uint64_t seed, int n) {
    using X = Fixed<F>;
    SplitMix64 rng(seed);
    Fnv1a h;
    FixedAccumulator<F> acc;
    for (int i = 0; i < n; ++i) {
        const X a = X::from_raw(rng.log_uniform(63, true));
        const X b = X::from_raw(rng.log_uniform(F + 3, true));
        const X c = X::from_raw(rng.uniform(clamp_raw(-(__int128{F + 4} << F)), clamp_raw(__int128{12} << F)));
        h.result<F>(exp(c));
        h.result<F>(exp(b));
        h.result<F>(sqrt(a));
        h.result<F>(sqrt(b));
        h.result<F>(mul(a, b));
        h.result<F>(div(a, b));
        h.result<F>(div(b, a));
        h.result<F>(mul_div(a, b, c));
        acc.add_product(b, c);
        h.result<F>(acc.value());
    }
    return h.value();
}

}  // namespace

TEST(FixedDigestTest, SameBitsInEveryBuild) {
    const uint64_t d48 = digest<48>(0x5eed48, 200'000);
    const uint64_t d56 = digest<56>(0x5eed56, 50'000);
    const uint64_t d32 = digest<32>(0x5eed32, 50'000);
    std::printf("[ digest   ] Fixed48 %016llx Fixed56 %016llx Fixed32 %016llx\n", static_cast<unsigned long long>(d48),
                static_cast<unsigned long long>(d56), static_cast<unsigned long long>(d32));
    EXPECT_EQ(d48, 0x1a21504d2ca8d209ull);
    EXPECT_EQ(d56, 0x94ea304a6bc18651ull);
    EXPECT_EQ(d32, 0x0b61a536c29c9310ull);
}
