#pragma once
/// EIP-3436 ("Expanded Clique Block Choice Rule"): the fork choice between two chain heads.
///
/// When two heads compete, prefer, in order:
///   1. the higher total difficulty;
///   2. then the lower block number (the shorter chain);
///   3. then the head whose sealer had the least recent in-turn assignment: the larger
///      (number - sealer_index) mod N, where sealer_index is the sealer's position in the sorted signer list
///      and N the number of signers (an in-turn block scores 0, the most recent possible assignment);
///   4. then the lower hash, read as an unsigned 256-bit big-endian integer.
/// Pure functions, thread-safe.

#include <cstdint>

#include "chain/consensus/clique.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::chain::clique {

/// What the fork choice needs to know about a chain head.
struct ForkCandidate {
    uint256 total_difficulty;
    uint64_t number = 0;
    Hash hash;
    /// The head's sealer (ignored for genesis, which has none).
    Address sealer;
};

/// EIP-3436 rule 3's score: (number - sealer_index) mod N, computed without underflow. A sealer outside the
/// set scores 0 (it cannot be a valid head; this keeps the function total).
uint64_t in_turn_distance(const ForkCandidate& c, const SignerSet& signers) noexcept;

/// True when `a` is strictly preferred over `b` by EIP-3436. Exactly one of is_better(a, b), is_better(b, a)
/// holds unless a and b have the same hash.
bool is_better(const ForkCandidate& a, const ForkCandidate& b, const SignerSet& signers) noexcept;

}  // namespace swarm::chain::clique
