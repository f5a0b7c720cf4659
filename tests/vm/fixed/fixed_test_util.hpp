#pragma once
// Shared helpers of the fixed-point tests: a seeded generator and ulp errors measured against long double.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <string>

#include "vm/fixed/fixed.hpp"

namespace swarm::vm::test {

/// SplitMix64: a tiny, seeded, platform-independent generator (the grids must be the same everywhere).
class SplitMix64 {
public:
    explicit SplitMix64(uint64_t seed) : state_(seed) {}
    uint64_t next() {
        uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    /// Uniform in [lo, hi] (inclusive; modulo bias is irrelevant for test grids).
    int64_t uniform(int64_t lo, int64_t hi) {
        const uint64_t span = static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo) + 1;
        return static_cast<int64_t>(static_cast<uint64_t>(lo) + (span == 0 ? next() : next() % span));
    }
    /// A raw value with a log-uniform magnitude in [1, 2^max_bits) (max_bits is capped at 63) and a random
    /// sign when `signed_values`.
    int64_t log_uniform(int max_bits, bool signed_values) {
        max_bits = std::min(max_bits, 63);
        const int bits = static_cast<int>(next() % static_cast<uint64_t>(max_bits)) + 1;
        const int64_t v = static_cast<int64_t>((next() >> (64 - bits)) | (1ull << (bits - 1)));
        return signed_values && (next() & 1) ? -v : v;
    }

private:
    uint64_t state_;
};

/// x as long double (exact: a raw int64 fits in the 64-bit mantissa and the scaling is a power of two).
template <int F>
long double to_ld(Fixed<F> x) {
    return std::ldexp(static_cast<long double>(x.raw()), -F);
}

/// |got - ref| in ulps of Fixed<F>, where ref is the reference value (not scaled).
template <int F>
long double ulp_error(Fixed<F> got, long double ref) {
    return std::fabs(static_cast<long double>(got.raw()) - std::ldexp(ref, F));
}

/// The uncertainty in Fixed<F> ulps of a long double reference `ref` that is itself within `ld_ulps` long
/// double ulps of the exact value.
template <int F>
long double ld_reference_slack(long double ref, long double ld_ulps) {
    if (ref == 0) return 0;
    int e = 0;
    std::frexp(ref, &e);  // |ref| in [2^(e-1), 2^e): a long double ulp is 2^(e-64)
    return ld_ulps * std::ldexp(1.0L, e - 64 + F);
}

/// Tracks the largest error seen and reports it once.
struct MaxError {
    std::string what;
    long double max = 0;
    int64_t at_raw = 0;
    uint64_t points = 0;
    void add(long double err, int64_t raw) {
        ++points;
        if (err > max) {
            max = err;
            at_raw = raw;
        }
    }
    ~MaxError() {
        std::cout.precision(12);
        std::cout << "[ measured ] " << what << ": max error " << static_cast<long double>(max) << " ulp over "
                  << points << " points (worst raw input " << at_raw << ")\n";
    }
};

}  // namespace swarm::vm::test
