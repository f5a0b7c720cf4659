#include "robots/behaviour/wmsr.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace swarm::robots {

Point2 wmsr_merge(Point2 own, std::span<const PeerBelief> peers, uint32_t discard) {
    struct Ranked {
        double d2;
        uint32_t peer_id;
        Point2 p;
    };
    std::vector<Ranked> ranked;
    ranked.reserve(peers.size());
    for (const PeerBelief& b : peers) {
        if (!std::isfinite(b.position.x_m) || !std::isfinite(b.position.y_m)) continue;
        ranked.push_back({distance_sq(own, b.position), b.peer_id, b.position});
    }
    // Nearest first; among equal distances the larger peer id is discarded first (a fixed, order-free rule).
    std::sort(ranked.begin(), ranked.end(),
              [](const Ranked& a, const Ranked& b) { return std::tie(a.d2, a.peer_id) < std::tie(b.d2, b.peer_id); });
    const size_t keep = ranked.size() > discard ? ranked.size() - discard : 0;
    double sx = own.x_m;
    double sy = own.y_m;
    for (size_t i = 0; i < keep; ++i) {
        sx += ranked[i].p.x_m;
        sy += ranked[i].p.y_m;
    }
    const double n = static_cast<double>(keep + 1);
    return {sx / n, sy / n};
}

std::vector<Point2> wmsr_merge_map(std::span<const Point2> own, std::span<const PeerMap> peers,
                                   const WmsrConfig& config) {
    std::vector<Point2> merged;
    merged.reserve(own.size());
    std::vector<PeerBelief> beliefs;
    const double r2 = config.association_radius_m * config.association_radius_m;
    for (const Point2& mine : own) {
        beliefs.clear();
        for (const PeerMap& peer : peers) {
            double best = std::numeric_limits<double>::infinity();
            const Point2* nearest = nullptr;
            for (const Point2& theirs : peer.landmarks) {
                const double d2 = distance_sq(mine, theirs);
                if (d2 < best) {
                    best = d2;
                    nearest = &theirs;
                }
            }
            if (nearest != nullptr && best <= r2) beliefs.push_back({peer.peer_id, *nearest});
        }
        merged.push_back(wmsr_merge(mine, beliefs, config.discard));
    }
    return merged;
}

}  // namespace swarm::robots
