#pragma once
// A deterministic trivial robot controller for protocol tests: random walk with its own seeded generator, turns
// away after a bump, steers towards a visible landmark. Its commands depend on the frames it gets, so two runs agree
// only if the frames agree.

#include <cmath>
#include <cstdint>

#include "simulator/protocol/messages.hpp"
#include "simulator/world/rng.hpp"

namespace swarm::sim::testing_support {

class TestController {
  public:
    explicit TestController(uint32_t robot_id) : rng_(0x5eed0000ULL + robot_id) {}

    protocol::Command decide(const protocol::SensorFrame& f) {
        protocol::Command c;
        c.tick = f.tick;
        if (f.flags & protocol::kFrameCollided) turning_ = 6;
        if (turning_ > 0) {
            --turning_;
            c.linear_mps = 0.0;
            c.angular_radps = 2.0;
            return c;
        }
        if (!f.landmarks.empty() && !(f.flags & protocol::kFrameInScrutable)) {
            c.linear_mps = 0.1;
            c.angular_radps = 2.0 * std::atan2(f.landmarks[0].dy_m, f.landmarks[0].dx_m);
            return c;
        }
        if (f.tick % 30 == 0) omega_ = rng_.uniform(-1.0, 1.0);
        c.linear_mps = 0.15;
        c.angular_radps = omega_;
        return c;
    }

  private:
    Rng rng_;
    int turning_ = 0;
    double omega_ = 0.0;
};

/// FNV-1a over bytes, for comparing long message streams.
inline void fnv1a(uint64_t& h, const uint8_t* p, size_t n) {
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
}

}  // namespace swarm::sim::testing_support
