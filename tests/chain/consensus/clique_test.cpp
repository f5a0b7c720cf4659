#include "chain/consensus/clique.hpp"

#include <gtest/gtest.h>

#include <set>

namespace {

using namespace swarm;
using namespace swarm::chain;
using namespace swarm::chain::clique;
using E = ConsensusError;

class CliqueTest : public ::testing::Test {
  protected:
    CliqueTest()
        : keys{PrivateKey::from_seed("s0"), PrivateKey::from_seed("s1"), PrivateKey::from_seed("s2")},
          signers({keys[0].address(), keys[1].address(), keys[2].address()}) {
        config.clique.period = 2;
        config.clique.epoch = 100;
        parent.number = 0;
        parent.difficulty = 1;
        parent.gas_limit = 30'000'000;
        parent.timestamp = 100;
        parent.extra_data = checkpoint_extra_data(signers.signers());
    }

    const PrivateKey& key_of(size_t signer_index) const {
        for (const auto& k : keys)
            if (k.address() == signers.signers()[signer_index]) return k;
        return keys[0];
    }

    /// Block 1 sealed by the signer at sorted index `i`, with the difficulty that index deserves.
    Header child(size_t i) const {
        Header h;
        h.parent_hash = parent.hash();
        h.number = parent.number + 1;
        h.gas_limit = parent.gas_limit;
        h.timestamp = parent.timestamp + 2;
        h.extra_data = bytes(kExtraVanity + kExtraSeal, 0);
        h.difficulty = signers.difficulty(h.number, signers.signers()[i]);
        EXPECT_TRUE(seal(h, key_of(i)).has_value());
        return h;
    }

    Result<Address, ConsensusError> verify(const Header& h, std::span<const Address> recents = {}) const {
        return verify_header(h, parent, config, signers, recents);
    }

    PrivateKey keys[3];
    SignerSet signers;
    ChainConfig config;
    Header parent;
};

TEST_F(CliqueTest, SealRecoversTheSealer) {
    const Header h = child(1);
    auto a = recover_sealer(h);
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(*a, signers.signers()[1]);
    auto s = seal_hash(h);
    ASSERT_TRUE(s.has_value());
    EXPECT_NE(*s, h.hash()) << "the seal hash excludes the seal";
}

TEST_F(CliqueTest, InTurnIsNumberModuloN) {
    EXPECT_TRUE(signers.in_turn(1, signers.signers()[1]));
    EXPECT_FALSE(signers.in_turn(1, signers.signers()[0]));
    EXPECT_TRUE(signers.in_turn(5, signers.signers()[2]));
    EXPECT_EQ(signers.difficulty(3, signers.signers()[0]), kDiffInTurn);
    EXPECT_EQ(signers.difficulty(3, signers.signers()[1]), kDiffNoTurn);
    EXPECT_EQ(signers.recent_limit(), 2u);
}

TEST_F(CliqueTest, AcceptsInTurnAndOutOfTurn) {
    auto in = verify(child(1));
    ASSERT_TRUE(in.has_value()) << to_string(in.error());
    EXPECT_EQ(*in, signers.signers()[1]);
    auto out = verify(child(2));
    ASSERT_TRUE(out.has_value()) << to_string(out.error());
}

TEST_F(CliqueTest, RejectsWrongDifficulty) {
    Header h = child(2);
    h.difficulty = kDiffInTurn;  // out of turn claiming in turn
    ASSERT_TRUE(seal(h, key_of(2)).has_value());
    EXPECT_EQ(verify(h).error(), E::kWrongDifficulty);
    h.difficulty = 3;
    ASSERT_TRUE(seal(h, key_of(2)).has_value());
    EXPECT_EQ(verify(h).error(), E::kInvalidDifficulty);
}

TEST_F(CliqueTest, RejectsNonSignerAndBadSeal) {
    Header h = child(1);
    ASSERT_TRUE(seal(h, PrivateKey::from_seed("mallory")).has_value());
    EXPECT_EQ(verify(h).error(), E::kUnauthorizedSigner);
    h = child(1);
    h.extra_data.back() = 7;  // v outside {0, 1}
    EXPECT_EQ(verify(h).error(), E::kBadSeal);
    h = child(1);
    h.extra_data[kExtraVanity] ^= 0xff;  // r changed: recovers another key or none
    EXPECT_FALSE(verify(h).has_value());
    h = child(1);
    h.timestamp += 1;  // changes the sealed content without re-sealing
    auto r = verify(h);
    ASSERT_TRUE(!r.has_value() || *r != signers.signers()[1]) << "a modified header cannot keep its sealer";
}

TEST_F(CliqueTest, RejectsRecentSigner) {
    const Address s1 = signers.signers()[1];
    const std::vector<Address> recents{s1};
    EXPECT_EQ(verify(child(1), recents).error(), E::kRecentlySigned);
    EXPECT_FALSE(may_seal(signers, s1, recents));
    EXPECT_TRUE(may_seal(signers, signers.signers()[0], recents));
    // With N = 3 the window is 2 blocks: a sealer two blocks back may seal again.
    const std::vector<Address> older{signers.signers()[0], s1};
    EXPECT_TRUE(verify(child(1), older).has_value());
}

TEST_F(CliqueTest, RejectsEarlyTimestamp) {
    Header h = child(1);
    h.timestamp = parent.timestamp + 1;
    ASSERT_TRUE(seal(h, key_of(1)).has_value());
    EXPECT_EQ(verify(h).error(), E::kInvalidTimestamp);
    h.timestamp = parent.timestamp - 1;
    ASSERT_TRUE(seal(h, key_of(1)).has_value());
    EXPECT_EQ(verify(h).error(), E::kInvalidTimestamp);
}

TEST_F(CliqueTest, RejectsBadLinkageAndFields) {
    Header h = child(1);
    h.parent_hash.bytes[0] ^= 1;
    EXPECT_EQ(verify(h).error(), E::kUnknownParent);
    h = child(1);
    h.number = 2;
    EXPECT_EQ(verify(h).error(), E::kBadNumber);
    h = child(1);
    h.mix_hash.bytes[0] = 1;
    EXPECT_EQ(verify(h).error(), E::kInvalidMixDigest);
    h = child(1);
    h.coinbase.bytes[0] = 1;
    EXPECT_EQ(verify(h).error(), E::kInvalidVote);
    h = child(1);
    h.nonce[0] = 0xff;
    EXPECT_EQ(verify(h).error(), E::kInvalidVote);
    h = child(1);
    h.gas_limit = parent.gas_limit * 2;
    EXPECT_EQ(verify(h).error(), E::kInvalidGasLimit);
    h = child(1);
    h.gas_used = h.gas_limit + 1;
    EXPECT_EQ(verify(h).error(), E::kGasUsedAboveLimit);
    h = child(1);
    h.base_fee_per_gas = 1;
    EXPECT_EQ(verify(h).error(), E::kInvalidBaseFee);
    h = child(1);
    h.blob_gas_used = 1;
    EXPECT_EQ(verify(h).error(), E::kInvalidCancunFields);
}

TEST_F(CliqueTest, ChecksExtraDataLayout) {
    Header h = child(1);
    h.extra_data.resize(10);
    EXPECT_EQ(verify(h).error(), E::kMissingVanity);
    h.extra_data.resize(kExtraVanity + 10);
    EXPECT_EQ(verify(h).error(), E::kMissingSeal);
    h = child(1);
    h.extra_data = checkpoint_extra_data(signers.signers());  // signers on a non-checkpoint block
    ASSERT_TRUE(seal(h, key_of(1)).has_value());
    EXPECT_EQ(verify(h).error(), E::kExtraSigners);
}

TEST_F(CliqueTest, CheckpointMustRepeatSigners) {
    config.clique.epoch = 1;  // every block is a checkpoint
    Header h = child(1);
    EXPECT_EQ(verify(h).error(), E::kInvalidCheckpoint) << "a checkpoint without signers";
    h.extra_data = checkpoint_extra_data(signers.signers());
    ASSERT_TRUE(seal(h, key_of(1)).has_value());
    EXPECT_TRUE(verify(h).has_value());
    std::vector<Address> two(signers.signers().begin(), signers.signers().begin() + 2);
    h.extra_data = checkpoint_extra_data(two);
    ASSERT_TRUE(seal(h, key_of(1)).has_value());
    EXPECT_EQ(verify(h).error(), E::kInvalidCheckpoint);
}

TEST_F(CliqueTest, CheckpointSignersParsesSortedList) {
    auto s = checkpoint_signers(checkpoint_extra_data(signers.signers()));
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(*s, signers.signers());
    std::vector<Address> reversed(signers.signers().rbegin(), signers.signers().rend());
    EXPECT_EQ(checkpoint_signers(checkpoint_extra_data(reversed)).error(), E::kInvalidCheckpoint);
    bytes odd = checkpoint_extra_data(signers.signers());
    odd.insert(odd.begin() + 40, 0);
    EXPECT_EQ(checkpoint_signers(odd).error(), E::kInvalidCheckpoint);
}

TEST(WiggleTest, DeterministicAndBounded) {
    std::set<uint64_t> seen;
    for (uint64_t n = 0; n < 200; ++n) {
        const uint64_t d = wiggle_delay_ms(42, n, 5);
        EXPECT_LT(d, 3 * kWiggleMs);
        EXPECT_EQ(d, wiggle_delay_ms(42, n, 5));
        seen.insert(d);
    }
    EXPECT_GT(seen.size(), 100u) << "spread over the range";
    EXPECT_NE(wiggle_delay_ms(1, 7, 5), wiggle_delay_ms(2, 7, 5));
    EXPECT_LT(wiggle_delay_ms(9, 9, 1), kWiggleMs);
}

TEST(ConsensusErrorTest, NamesTheRule) {
    EXPECT_EQ(to_string(E::kRecentlySigned), "signed recently");
    EXPECT_EQ(to_string(E::kUnauthorizedSigner), "not a signer");
    EXPECT_EQ(to_string(E::kBadSeal), "bad seal");
}

}  // namespace
