#pragma once
/// The robots' only source of randomness: a seeded xoshiro256** generator with its own conversions to
/// uniform doubles and integers, so a run is a pure function of its seed on every standard library
/// (std::uniform_real_distribution and friends are implementation-defined and are not used).

#include <cstdint>

namespace swarm::robots {

/// xoshiro256** (Blackman and Vigna, "Scrambled linear pseudorandom number generators", 2021), seeded by
/// expanding a 64-bit seed with SplitMix64 as its authors recommend. Not cryptographic.
/// A value type: copying it forks an identical stream. Not thread-safe; give each thread its own.
class Rng {
  public:
    /// A generator whose whole output is determined by `seed`.
    explicit Rng(uint64_t seed) noexcept;

    /// The next 64 uniformly distributed bits.
    uint64_t next_u64() noexcept;

    /// A uniform double in [0, 1): the top 53 bits of next_u64() times 2^-53, so every value is a multiple
    /// of 2^-53 and none is rounded.
    double uniform01() noexcept;

    /// A uniform double in [lo, hi) (lo when lo == hi). Requires lo <= hi.
    double uniform(double lo, double hi) noexcept;

    /// A uniform integer in [0, n) without modulo bias (rejection sampling). Returns 0 when n == 0.
    uint64_t below(uint64_t n) noexcept;

    /// True with probability p (p <= 0: never, p >= 1: always). Consumes exactly one draw.
    bool bernoulli(double p) noexcept;

    /// An independent generator for sub-stream `stream`, derived from this generator's seed material without
    /// advancing it. Used to give each component (walk, bandit, ...) its own stream from one robot seed.
    [[nodiscard]] Rng fork(uint64_t stream) const noexcept;

  private:
    Rng() = default;
    uint64_t s_[4] = {};
};

/// SplitMix64 step (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", 2014): advances
/// `state` and returns the next output. Exposed for seeding derived streams.
uint64_t splitmix64(uint64_t& state) noexcept;

}  // namespace swarm::robots
