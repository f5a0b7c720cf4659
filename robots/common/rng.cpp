#include "robots/common/rng.hpp"

namespace swarm::robots {

namespace {

constexpr uint64_t rotl(uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
}

}  // namespace

uint64_t splitmix64(uint64_t& state) noexcept {
    uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

Rng::Rng(uint64_t seed) noexcept {
    uint64_t state = seed;
    for (auto& word : s_) word = splitmix64(state);
}

uint64_t Rng::next_u64() noexcept {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
}

double Rng::uniform01() noexcept {
    // 53 bits fill a double's significand exactly; 0x1.0p-53 = 2^-53.
    return static_cast<double>(next_u64() >> 11) * 0x1.0p-53;
}

double Rng::uniform(double lo, double hi) noexcept {
    const double r = lo + (hi - lo) * uniform01();
    // lo + (hi - lo) * u can round up to hi for u close to 1; keep the interval half-open.
    return r < hi ? r : lo;
}

uint64_t Rng::below(uint64_t n) noexcept {
    if (n == 0) return 0;
    // Values below 2^64 mod n would make small residues more likely; reject them.
    const uint64_t threshold = (0 - n) % n;
    for (;;) {
        const uint64_t r = next_u64();
        if (r >= threshold) return r % n;
    }
}

bool Rng::bernoulli(double p) noexcept {
    return uniform01() < p;
}

Rng Rng::fork(uint64_t stream) const noexcept {
    // Mix every state word with the stream number through SplitMix64 so that forks of nearby streams and
    // the parent are unrelated.
    uint64_t state = s_[0] ^ rotl(s_[1], 13) ^ rotl(s_[2], 29) ^ rotl(s_[3], 43) ^ (stream * 0xd1b54a32d192ed03ULL);
    Rng child;
    for (auto& word : child.s_) word = splitmix64(state);
    return child;
}

}  // namespace swarm::robots
