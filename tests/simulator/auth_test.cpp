// Client authentication proofs (simulator/protocol/auth.hpp): what a proof binds, and the secret files.
#include "simulator/protocol/auth.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "tests/support/process.hpp"

namespace swarm::sim::protocol {
namespace {

Hash nonce_of(uint8_t b) {
    return Hash::from_view(bytes(32, b));
}

TEST(AuthTest, ASignatureProofRecoversItsSignerForItsNonceOnly) {
    const PrivateKey key = PrivateKey::from_seed("auth-test/robot");
    Hello h{kProtocolVersion, Role::kRobot, 0, 4, {}};
    attach_proof(h, key, nonce_of(1));
    ASSERT_EQ(h.proof.size(), kSignatureProofBytes);
    auto who = proof_signer(nonce_of(1), h);
    ASSERT_TRUE(who);
    EXPECT_EQ(*who, key.address());
    // The same proof for another nonce (a replay on another connection) or other fields names someone else.
    auto replay = proof_signer(nonce_of(2), h);
    EXPECT_TRUE(!replay || *replay != key.address());
    for (int field = 0; field < 4; ++field) {
        Hello changed = h;
        if (field == 0) changed.id = 5;
        if (field == 1) changed.role = Role::kClock;
        if (field == 2) changed.flags = 1;
        if (field == 3) changed.version = kProtocolVersion + 1;
        auto other = proof_signer(nonce_of(1), changed);
        EXPECT_TRUE(!other || *other != key.address()) << "field " << field;
    }
    Hello truncated = h;
    truncated.proof.pop_back();
    EXPECT_FALSE(proof_signer(nonce_of(1), truncated));
}

TEST(AuthTest, AMacProofMatchesOnlyItsSecretNonceAndFields) {
    auto secret = generate_secret();
    auto other = generate_secret();
    ASSERT_TRUE(secret && other);
    EXPECT_NE(secret->bytes, other->bytes);
    Hello h{kProtocolVersion, Role::kControl, kHelloFlagSlotBarrier, 0, {}};
    attach_proof(h, *secret, nonce_of(7));
    ASSERT_EQ(h.proof.size(), kMacProofBytes);
    EXPECT_TRUE(mac_proof_matches(*secret, nonce_of(7), h));
    EXPECT_FALSE(mac_proof_matches(*other, nonce_of(7), h));
    EXPECT_FALSE(mac_proof_matches(*secret, nonce_of(8), h));
    Hello no_barrier = h;
    no_barrier.flags = 0;
    EXPECT_FALSE(mac_proof_matches(*secret, nonce_of(7), no_barrier));
    Hello flipped = h;
    flipped.proof[31] ^= 1;
    EXPECT_FALSE(mac_proof_matches(*secret, nonce_of(7), flipped));
    Hello empty = h;
    empty.proof.clear();
    EXPECT_FALSE(mac_proof_matches(*secret, nonce_of(7), empty));
    Hello none = h;
    attach_proof(none, Credential{}, nonce_of(7));
    EXPECT_TRUE(none.proof.empty());
}

TEST(AuthTest, ConstantTimeEqualComparesContentAndLength) {
    const bytes a{1, 2, 3}, b{1, 2, 3}, c{1, 2, 4}, d{1, 2};
    EXPECT_TRUE(constant_time_equal(a, b));
    EXPECT_FALSE(constant_time_equal(a, c));
    EXPECT_FALSE(constant_time_equal(a, d));
    EXPECT_TRUE(constant_time_equal(bytes{}, bytes{}));
}

TEST(AuthTest, SecretTextIsSixtyFourHexDigits) {
    const std::string hex(64, 'a');
    auto s = parse_secret("  0x" + hex + "\n");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->bytes[0], 0xaa);
    auto short_one = parse_secret(std::string(62, 'a'));
    ASSERT_FALSE(short_one);
    EXPECT_NE(short_one.error().message.find("64 hex digits"), std::string::npos);
    EXPECT_FALSE(parse_secret(std::string(63, 'a') + "g"));
    EXPECT_FALSE(parse_secret(""));
}

TEST(AuthTest, SecretFilesAreCreatedPrivateAndRefusedWhenOthersCanRead) {
    swarm::test::TempDir dir("auth-test");
    const std::string path = (dir.path() / "control.secret").string();
    auto s = generate_secret();
    ASSERT_TRUE(s);
    ASSERT_TRUE(write_secret_file(path, *s));
    struct stat st {};
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u);
    auto back = load_secret_file(path);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->bytes, s->bytes);
    EXPECT_FALSE(write_secret_file(path, *s));  // never overwrites

    ::chmod(path.c_str(), 0640);
    auto open_to_group = load_secret_file(path);
    ASSERT_FALSE(open_to_group);
    EXPECT_NE(open_to_group.error().message.find("chmod 600"), std::string::npos) << open_to_group.error().message;
    auto missing = load_secret_file(path + ".missing");
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().message.find(path + ".missing"), std::string::npos);
    const std::string bad = (dir.path() / "bad.secret").string();
    std::ofstream(bad) << "not a secret\n";
    ::chmod(bad.c_str(), 0600);
    auto garbage = load_secret_file(bad);
    ASSERT_FALSE(garbage);
    EXPECT_NE(garbage.error().message.find("64 hex digits"), std::string::npos);
}

}  // namespace
}  // namespace swarm::sim::protocol
