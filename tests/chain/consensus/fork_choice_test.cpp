#include "chain/consensus/fork_choice.hpp"

#include <gtest/gtest.h>

namespace {

using namespace swarm;
using namespace swarm::chain;
using namespace swarm::chain::clique;

Address addr(uint8_t b) {
    Address a;
    a.bytes[19] = b;
    return a;
}

// Signers 1..8 sort as their last byte: index = byte - 1.
const SignerSet kEight({addr(1), addr(2), addr(3), addr(4), addr(5), addr(6), addr(7), addr(8)});

ForkCandidate cand(uint64_t td, uint64_t number, uint8_t sealer, uint8_t hash_byte = 0) {
    ForkCandidate c;
    c.total_difficulty = td;
    c.number = number;
    c.sealer = addr(sealer);
    c.hash.bytes[0] = hash_byte;
    return c;
}

TEST(ForkChoiceTest, HigherTotalDifficultyWins) {
    EXPECT_TRUE(is_better(cand(10, 9, 1), cand(9, 5, 1), kEight));
    EXPECT_FALSE(is_better(cand(9, 5, 1), cand(10, 9, 1), kEight));
}

TEST(ForkChoiceTest, ThenLowerNumberWins) {
    EXPECT_TRUE(is_better(cand(10, 5, 1), cand(10, 6, 1), kEight));
    EXPECT_FALSE(is_better(cand(10, 6, 1), cand(10, 5, 1), kEight));
}

TEST(ForkChoiceTest, ThenLeastRecentInTurnWins) {
    // Block 10: in turn is index 10 % 8 = 2 (signer 3): distance 0. Signer 4 (index 3): (10 - 3) % 8 = 7.
    // Signer 2 (index 1): (10 - 1) % 8 = 1.
    EXPECT_EQ(in_turn_distance(cand(1, 10, 3), kEight), 0u);
    EXPECT_EQ(in_turn_distance(cand(1, 10, 4), kEight), 7u);
    EXPECT_EQ(in_turn_distance(cand(1, 10, 2), kEight), 1u);
    EXPECT_TRUE(is_better(cand(20, 10, 4, 0xff), cand(20, 10, 2, 0x00), kEight));
    EXPECT_TRUE(is_better(cand(20, 10, 2, 0xff), cand(20, 10, 3, 0x00), kEight));
    EXPECT_FALSE(is_better(cand(20, 10, 3, 0x00), cand(20, 10, 2, 0xff), kEight));
}

TEST(ForkChoiceTest, ThenLowestHashWins) {
    EXPECT_TRUE(is_better(cand(20, 10, 4, 0x01), cand(20, 10, 4, 0x02), kEight));
    EXPECT_FALSE(is_better(cand(20, 10, 4, 0x02), cand(20, 10, 4, 0x01), kEight));
    EXPECT_FALSE(is_better(cand(20, 10, 4, 0x01), cand(20, 10, 4, 0x01), kEight)) << "strict";
}

TEST(ForkChoiceTest, DistanceNeverUnderflows) {
    // Block 1 sealed by index 7: (1 - 7) mod 8 = 2.
    EXPECT_EQ(in_turn_distance(cand(1, 1, 8), kEight), 2u);
    EXPECT_EQ(in_turn_distance(cand(1, 1, 99), kEight), 0u) << "non-signer scores 0";
}

}  // namespace
