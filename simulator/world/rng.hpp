#pragma once
/// Seeded pseudo-random numbers for the world: xoshiro256** (Blackman and Vigna, "Scrambled linear pseudorandom
/// number generators", 2018) seeded through SplitMix64, with our own conversion to doubles.
///
/// Why not <random>: std::uniform_real_distribution is not specified bit-for-bit, so two standard libraries may give
/// different worlds for one seed. Everything here is plain integer arithmetic plus one exact scaling by 2^-53, so a
/// seed gives the same stream on every platform with IEEE-754 doubles.

#include <cstdint>

namespace swarm::sim {

/// One SplitMix64 step (Steele, Lea, Flood: "Fast splittable pseudorandom number generators", 2014): advances
/// `state` and returns the next output. Used to expand seeds, never as the world's generator.
constexpr uint64_t splitmix64(uint64_t& state) noexcept {
    state += 0x9e3779b97f4a7c15ULL;
    uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// Streams of one run. Each consumer draws from its own stream, so adding draws to one (say, a new sensor) never
/// shifts the numbers another consumer sees.
enum class RngStream : uint64_t {
    kRobotStart = 1,     ///< start poses
    kLandmarkStart = 2,  ///< initial landmark placement
    kRelocation = 3,     ///< landmark relocation after confirmation
    kSensor = 4,         ///< per-robot sensor noise (index = robot id)
};

/// The seed of stream `stream`, sub-stream `index`, of a run seeded with `seed`. Distinct (stream, index) pairs give
/// unrelated seeds. Pure function.
constexpr uint64_t derive_seed(uint64_t seed, RngStream stream, uint64_t index = 0) noexcept {
    uint64_t s = seed;
    uint64_t a = splitmix64(s);
    s = a ^ (static_cast<uint64_t>(stream) * 0xd1b54a32d192ed03ULL);
    uint64_t b = splitmix64(s);
    s = b ^ (index * 0x8cb92ba72f3d8dd7ULL + 0x2545f4914f6cdd1dULL);
    return splitmix64(s);
}

/// xoshiro256**: 256 bits of state, period 2^256 - 1. Not thread-safe; use one per thread or per stream.
class Rng {
  public:
    /// Seeds the four state words from SplitMix64(seed); every seed (0 included) gives a valid non-zero state.
    explicit Rng(uint64_t seed) noexcept;

    /// The next 64 uniformly distributed bits.
    uint64_t next_u64() noexcept;

    /// A double uniform on [0, 1): the top 53 bits of next_u64() times 2^-53, exact and platform-independent.
    double uniform01() noexcept { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

    /// A double uniform on [lo, hi) (lo + (hi - lo) * uniform01()). Requires lo <= hi.
    double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform01(); }

    /// Uniform white noise of amplitude `a`: a double on [-a, a). Returns 0 without drawing when a == 0, so a
    /// noiseless sensor consumes no randomness.
    double noise(double amplitude) noexcept {
        if (amplitude == 0.0) return 0.0;
        return amplitude * (2.0 * uniform01() - 1.0);
    }

    /// An integer uniform on [0, n) by rejection (no modulo bias). Requires n > 0.
    uint64_t below(uint64_t n) noexcept;

  private:
    uint64_t s_[4];
};

}  // namespace swarm::sim
