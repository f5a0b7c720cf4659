#include "chain/types/transaction.hpp"

#include <gtest/gtest.h>

#include <random>

#include "vm/crypto/secp256k1.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;

Address addr(uint8_t last) {
    Address a;
    a.bytes[19] = last;
    a.bytes[0] = 0xaa;
    return a;
}

Transaction make(TxType type) {
    Transaction tx;
    tx.type = type;
    tx.chain_id = 1;
    tx.nonce = 7;
    tx.gas_limit = 100000;
    tx.to = addr(1);
    tx.value = uint256{123456789};
    tx.data = bytes{0x00, 0x01, 0x02, 0xff};
    if (type == TxType::kLegacy || type == TxType::kAccessList) {
        tx.max_fee_per_gas = tx.max_priority_fee_per_gas = uint256{20'000'000'000ULL};
    } else {
        tx.max_fee_per_gas = uint256{30'000'000'000ULL};
        tx.max_priority_fee_per_gas = uint256{2'000'000'000ULL};
    }
    if (type != TxType::kLegacy) {
        Hash k1, k2;
        k2.bytes[31] = 5;
        tx.access_list = {{addr(2), {k1, k2}}, {addr(3), {}}};
    }
    if (type == TxType::kBlob) {
        Hash h;
        h.bytes[0] = 0x01;
        h.bytes[31] = 0x42;
        tx.blob_versioned_hashes = {h, h};
        tx.max_fee_per_blob_gas = uint256{1000};
    }
    return tx;
}

const PrivateKey& key() {
    static const PrivateKey k = PrivateKey::from_seed("swarm transaction test");
    return k;
}

Transaction make_signed(TxType type) {
    Transaction tx = make(type);
    EXPECT_TRUE(sign_transaction(tx, key()).has_value());
    return tx;
}

class TransactionTypesTest : public ::testing::TestWithParam<TxType> {};

TEST_P(TransactionTypesTest, EncodeDecodeRoundTrips) {
    const Transaction tx = make_signed(GetParam());
    const bytes enc = encode_transaction(tx);
    if (GetParam() == TxType::kLegacy)
        EXPECT_GE(enc[0], 0xc0);
    else
        EXPECT_EQ(enc[0], static_cast<uint8_t>(GetParam()));
    const auto dec = decode_transaction(enc);
    ASSERT_TRUE(dec.has_value()) << to_string(dec.error());
    EXPECT_EQ(*dec, tx);
    EXPECT_EQ(transaction_hash(*dec), transaction_hash(tx));
}

TEST_P(TransactionTypesTest, RecoversTheSigner) {
    const Transaction tx = make_signed(GetParam());
    const auto sender = recover_sender(*decode_transaction(encode_transaction(tx)));
    ASSERT_TRUE(sender.has_value());
    EXPECT_EQ(*sender, key().address());
}

TEST_P(TransactionTypesTest, ChangingASignedFieldChangesTheSender) {
    Transaction tx = make_signed(GetParam());
    tx.nonce += 1;
    const auto sender = recover_sender(tx);
    // Either recovery fails or it yields some other address; never the signer.
    if (sender) {
        EXPECT_NE(*sender, key().address());
    }
}

TEST_P(TransactionTypesTest, EveryTruncationIsAnError) {
    const bytes enc = encode_transaction(make_signed(GetParam()));
    for (size_t n = 0; n < enc.size(); ++n)
        EXPECT_FALSE(decode_transaction(bytes_view{enc.data(), n}).has_value()) << "prefix of " << n << " bytes";
}

TEST_P(TransactionTypesTest, TrailingBytesAreAnError) {
    bytes enc = encode_transaction(make_signed(GetParam()));
    enc.push_back(0x00);
    EXPECT_FALSE(decode_transaction(enc).has_value());
}

TEST_P(TransactionTypesTest, SingleByteCorruptionNeverCrashesAndStaysCanonical) {
    const bytes enc = encode_transaction(make_signed(GetParam()));
    for (size_t i = 0; i < enc.size(); ++i) {
        for (uint8_t delta : {uint8_t{1}, uint8_t{0x80}, uint8_t{0xff}}) {
            bytes bad = enc;
            bad[i] = static_cast<uint8_t>(bad[i] + delta);
            const auto dec = decode_transaction(bad);
            // Whatever decodes must be the unique (canonical) encoding of what it decoded to.
            if (dec) {
                EXPECT_EQ(encode_transaction(*dec), bad) << "byte " << i;
                (void)recover_sender(*dec);
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllTypes, TransactionTypesTest,
                         ::testing::Values(TxType::kLegacy, TxType::kAccessList, TxType::kDynamicFee, TxType::kBlob));

TEST(TransactionTest, LegacyWithoutChainIdUsesV27Or28) {
    Transaction tx = make(TxType::kLegacy);
    tx.chain_id.reset();
    ASSERT_TRUE(sign_transaction(tx, key()).has_value());
    const bytes enc = encode_transaction(tx);
    const auto dec = decode_transaction(enc);
    ASSERT_TRUE(dec.has_value());
    EXPECT_FALSE(dec->chain_id.has_value());
    EXPECT_EQ(*recover_sender(*dec), key().address());
    // The EIP-155 form of the same transaction has a different signing hash.
    Transaction protected_tx = tx;
    protected_tx.chain_id = 1;
    EXPECT_NE(signing_hash(tx), signing_hash(protected_tx));
}

TEST(TransactionTest, Eip155ChainIdComesFromV) {
    Transaction tx = make(TxType::kLegacy);
    tx.chain_id = 1337;
    ASSERT_TRUE(sign_transaction(tx, key()).has_value());
    const auto dec = decode_transaction(encode_transaction(tx));
    ASSERT_TRUE(dec.has_value());
    EXPECT_EQ(dec->chain_id, 1337u);
    EXPECT_EQ(*recover_sender(*dec), key().address());
}

TEST(TransactionTest, HighSIsRejected) {
    Transaction tx = make_signed(TxType::kDynamicFee);
    // (r, n - s) with the other parity is the same signature in high-s form (EIP-2 forbids it).
    tx.s = kSecp256k1N - tx.s;
    tx.y_parity ^= 1;
    EXPECT_EQ(recover_sender(tx).error(), TxError::kInvalidSignature);
}

TEST(TransactionTest, ZeroROrSIsRejected) {
    Transaction tx = make_signed(TxType::kDynamicFee);
    Transaction zero_r = tx;
    zero_r.r = 0;
    EXPECT_EQ(recover_sender(zero_r).error(), TxError::kInvalidSignature);
    Transaction zero_s = tx;
    zero_s.s = 0;
    EXPECT_EQ(recover_sender(zero_s).error(), TxError::kInvalidSignature);
    Transaction big_r = tx;
    big_r.r = kSecp256k1N;
    EXPECT_EQ(recover_sender(big_r).error(), TxError::kInvalidSignature);
}

TEST(TransactionTest, BadLegacyVIsRejected) {
    // [nonce, gasPrice, gasLimit, to, value, data, v = 29, r = 1, s = 1]
    const auto raw = from_hex("df800182520894000000000000000000000000000000000000000180801d0101");
    ASSERT_TRUE(raw.has_value());
    EXPECT_EQ(decode_transaction(*raw).error(), TxError::kInvalidV);
}

TEST(TransactionTest, MalformedInputsAreErrors) {
    const char* cases[] = {
        "",                      // empty
        "80",                    // an RLP string, not a list
        "b8",                    // truncated long string header
        "04c0",                  // unsupported type 4
        "00c0",                  // type 0 is not a typed envelope
        "02",                    // type without payload
        "02c0",                  // empty field list
        "c0",                    // legacy with no fields
        "ff0f000000000000005f",  // absurd length
        "f9ffff",                // list longer than the input
        "bf0000000000000001",    // long-form length with leading zeros
        "02f8",                  // truncated typed payload
    };
    for (const char* hex : cases) {
        const auto raw = from_hex(hex);
        ASSERT_TRUE(raw.has_value()) << hex;
        EXPECT_FALSE(decode_transaction(*raw).has_value()) << hex;
    }
}

TEST(TransactionTest, FieldLevelErrorsAreNamed) {
    // Legacy: nonce with a leading zero byte.
    EXPECT_EQ(decode_transaction(*from_hex("cb8200018080808080808080")).error(), TxError::kLeadingZeros);
    // Legacy: `to` of 3 bytes.
    EXPECT_EQ(decode_transaction(*from_hex("cc808080830102038080808080")).error(), TxError::kBadAddress);
    // Legacy: nonce as a list.
    EXPECT_EQ(decode_transaction(*from_hex("c9c08080808080808080")).error(), TxError::kFieldIsList);
    // Legacy: eight fields only.
    EXPECT_EQ(decode_transaction(*from_hex("c88080808080808080")).error(), TxError::kWrongFieldCount);
    // Legacy: ten fields.
    EXPECT_EQ(decode_transaction(*from_hex("ca80808080808080808080")).error(), TxError::kWrongFieldCount);
    // Legacy: 9-byte nonce.
    EXPECT_EQ(decode_transaction(*from_hex("d2890100000000000000008080808080808080")).error(),
              TxError::kIntegerOverflow);
}

TEST(TransactionTest, BlobTransactionsNeedARecipient) {
    Transaction tx = make_signed(TxType::kBlob);
    tx.to.reset();
    // The encoder writes an empty `to`; the decoder refuses it for type 3.
    EXPECT_EQ(decode_transaction(encode_transaction(tx)).error(), TxError::kBadAddress);
}

TEST(TransactionTest, RandomBytesNeverCrash) {
    std::mt19937 rng(20240513);  // seeded: the test is reproducible
    const bytes seeds[] = {encode_transaction(make_signed(TxType::kLegacy)),
                           encode_transaction(make_signed(TxType::kBlob))};
    size_t decoded = 0;
    for (int i = 0; i < 20000; ++i) {
        bytes b;
        if (i % 2 == 0) {
            b.resize(rng() % 64);
            for (auto& x : b) x = static_cast<uint8_t>(rng());
        } else {
            b = seeds[(i / 2) % 2];
            for (int k = 0; k < 3; ++k) b[rng() % b.size()] = static_cast<uint8_t>(rng());
        }
        if (const auto tx = decode_transaction(b)) {
            ++decoded;
            (void)recover_sender(*tx);
            (void)check_transaction(*tx, 1);
        }
    }
    EXPECT_LT(decoded, 20000u);
}

TEST(TransactionTest, IntrinsicGas) {
    Transaction tx;
    tx.to = addr(1);
    EXPECT_EQ(intrinsic_gas(tx), 21000u);
    tx.data = bytes{0x00, 0x00, 0x01};
    EXPECT_EQ(intrinsic_gas(tx), 21000u + 4 + 4 + 16);  // EIP-2028
    tx.access_list = {{addr(2), {Hash{}, Hash{}}}, {addr(3), {}}};
    EXPECT_EQ(intrinsic_gas(tx), 21000u + 24 + 2 * 2400 + 2 * 1900);  // EIP-2930
    Transaction create;
    create.data = bytes(33, 0x01);
    // 53,000 for a creation, 16 per non-zero byte, and EIP-3860's 2 per started 32-byte word.
    EXPECT_EQ(intrinsic_gas(create), 53000u + 33 * 16 + 2 * 2);
}

TEST(TransactionTest, StatelessChecks) {
    Transaction tx = make(TxType::kDynamicFee);
    EXPECT_TRUE(check_transaction(tx, 1).has_value());
    EXPECT_EQ(check_transaction(tx, 5).error(), TxError::kWrongChainId);
    Transaction low = tx;
    low.gas_limit = 20999;
    EXPECT_EQ(check_transaction(low, 1).error(), TxError::kIntrinsicGasTooLow);
    Transaction tip = tx;
    tip.max_priority_fee_per_gas = tip.max_fee_per_gas + 1;
    EXPECT_EQ(check_transaction(tip, 1).error(), TxError::kPriorityFeeAboveMaxFee);
    Transaction overflow = tx;
    overflow.max_fee_per_gas = overflow.max_priority_fee_per_gas = uint256::max() / 2;
    EXPECT_EQ(check_transaction(overflow, 1).error(), TxError::kGasLimitPriceOverflow);
    Transaction big = tx;
    big.to.reset();
    big.data = bytes(49153, 0);
    big.gas_limit = 10'000'000;
    EXPECT_EQ(check_transaction(big, 1).error(), TxError::kInitcodeTooLarge);
    big.data.pop_back();
    EXPECT_TRUE(check_transaction(big, 1).has_value());
}

}  // namespace
