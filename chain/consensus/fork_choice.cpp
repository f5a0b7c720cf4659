#include "chain/consensus/fork_choice.hpp"

namespace swarm::chain::clique {

uint64_t in_turn_distance(const ForkCandidate& c, const SignerSet& signers) noexcept {
    const auto index = signers.index_of(c.sealer);
    if (!index || signers.size() == 0) return 0;
    const uint64_t n = signers.size();
    // (number - index) mod N with the subtraction kept non-negative: add N before reducing.
    return (c.number % n + n - *index) % n;
}

bool is_better(const ForkCandidate& a, const ForkCandidate& b, const SignerSet& signers) noexcept {
    if (a.total_difficulty != b.total_difficulty) return a.total_difficulty > b.total_difficulty;  // rule 1
    if (a.number != b.number) return a.number < b.number;                                          // rule 2
    const uint64_t da = in_turn_distance(a, signers);                                              // rule 3
    const uint64_t db = in_turn_distance(b, signers);
    if (da != db) return da > db;
    return a.hash < b.hash;  // rule 4: FixedBytes compares big-endian bytes, i.e. as uint256
}

}  // namespace swarm::chain::clique
