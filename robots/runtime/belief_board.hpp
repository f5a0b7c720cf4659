#pragma once
/// The W-MSR baseline's robot-to-robot channel (paper V-C). The simulator protocol has no channel between robots
/// and no neighbour information, so robots exchange beliefs through a shared directory: at every exchange k
/// (every `every_ticks` ticks) robot i writes its pose estimate and landmark beliefs to
/// `DIR/belief-<i>-<k mod 2>.txt` (written to a temporary name, then renamed, so a reader never sees half a
/// file), and reads every other robot's file of exchange k - 1. Peers are those whose published position lies
/// within the communication range of the robot's own estimate.
///
/// In lockstep mode this is deterministic: a robot handles tick t only after every robot has answered tick
/// t - 1, and nobody can be at exchange k + 1 while someone still reads exchange k - 1, so the file of the other
/// parity is always exactly exchange k - 1.
///
/// File format (text): `v1 <robot id> <exchange> <x_m> <y_m> <n>` then n lines `<x_m> <y_m>` (doubles printed
/// with 17 significant digits). Unreadable or malformed files are skipped.

#include <cstdint>
#include <string>
#include <vector>

#include "robots/common/geometry.hpp"
#include "vm/base/result.hpp"

namespace swarm::robots {

/// One robot's published belief.
struct PublishedBelief {
    uint32_t robot_id = 0;
    uint64_t exchange = 0;
    Point2 position;
    std::vector<Point2> landmarks;
};

/// The shared directory. Not thread-safe.
class BeliefBoard {
  public:
    /// `dir` is created if missing (at publish time).
    BeliefBoard(std::string dir, uint32_t robot_id, uint32_t robot_count);

    /// Writes this robot's belief for `exchange`. Fails with a message naming the file.
    Result<void> publish(const PublishedBelief& belief);

    /// Reads every other robot's belief of exchange `exchange` (those that exist and parse), in robot id order.
    std::vector<PublishedBelief> read(uint64_t exchange) const;

    /// The file robot `id` writes for `exchange`.
    std::string path_of(uint32_t id, uint64_t exchange) const;

  private:
    std::string dir_;
    uint32_t robot_id_;
    uint32_t robot_count_;
    bool dir_made_ = false;
};

}  // namespace swarm::robots
