#pragma once
/// The chain-free baseline of paper V-C: robots merge landmark beliefs received from peers with the
/// weighted-mean-subsequence-reduced (W-MSR) rule of LeBlanc et al. (IEEE JSAC 31(4), 2013).
///
/// Our reading. In W-MSR with parameter F a node sorts its neighbours' scalar values, removes the F largest
/// values above its own and the F smallest below it (all of them on a side that has fewer than F), and moves
/// to a weighted mean of its own value and the values kept. The paper applies it to 2-D landmark beliefs by
/// "discarding the five beliefs that are furthest from their own": distance from the own belief replaces the
/// scalar order (the own belief is at distance 0, so there is one side), F = 5, and we use equal weights
/// over the own belief and the kept ones (W-MSR only requires positive weights summing to one).

#include <cstdint>
#include <span>
#include <vector>

#include "robots/common/geometry.hpp"

namespace swarm::robots {

/// One peer's belief of a landmark position.
struct PeerBelief {
    uint32_t peer_id = 0;
    Point2 position;
};

/// W-MSR parameters.
struct WmsrConfig {
    uint32_t discard = 5;  ///< F: beliefs furthest from the own one that are discarded (paper V-C: 5)
    /// For map merging: a peer's landmark is a belief of one of ours when it is the peer's nearest landmark to
    /// ours and within this distance.
    double association_radius_m = 0.3;
};

/// One W-MSR step for one landmark: discards the `discard` peer beliefs furthest from `own` (all of them if
/// there are no more than `discard`; equal distances are broken by larger peer id first, so the result does
/// not depend on the order of `peers`) and returns the mean of `own` and the beliefs kept.
/// Non-finite peer beliefs are dropped before the rule is applied.
Point2 wmsr_merge(Point2 own, std::span<const PeerBelief> peers, uint32_t discard = 5);

/// One peer's landmark map.
struct PeerMap {
    uint32_t peer_id = 0;
    std::span<const Point2> landmarks;
};

/// Merges each of the robot's own landmark beliefs with its peers' maps: for own landmark i, each peer
/// contributes its landmark nearest to own[i] if it lies within association_radius_m; then wmsr_merge.
/// Returns one merged position per own landmark, in order.
std::vector<Point2> wmsr_merge_map(std::span<const Point2> own, std::span<const PeerMap> peers,
                                   const WmsrConfig& config = {});

}  // namespace swarm::robots
