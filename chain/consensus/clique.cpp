#include "chain/consensus/clique.hpp"

#include <algorithm>

#include "vm/crypto/keccak.hpp"

namespace swarm::chain::clique {

std::string_view to_string(ConsensusError e) noexcept {
    switch (e) {
        case ConsensusError::kUnknownParent:
            return "unknown parent";
        case ConsensusError::kBadNumber:
            return "bad block number";
        case ConsensusError::kMissingVanity:
            return "extra data missing vanity";
        case ConsensusError::kMissingSeal:
            return "extra data missing seal";
        case ConsensusError::kExtraSigners:
            return "signers in non-checkpoint extra data";
        case ConsensusError::kInvalidCheckpoint:
            return "invalid checkpoint signers";
        case ConsensusError::kInvalidMixDigest:
            return "non-zero mix digest";
        case ConsensusError::kInvalidOmmersHash:
            return "non-empty ommers hash";
        case ConsensusError::kInvalidVote:
            return "coinbase or nonce set (votes unsupported)";
        case ConsensusError::kInvalidDifficulty:
            return "invalid difficulty";
        case ConsensusError::kWrongDifficulty:
            return "difficulty does not match turn";
        case ConsensusError::kInvalidTimestamp:
            return "timestamp before parent + period";
        case ConsensusError::kInvalidGasLimit:
            return "invalid gas limit";
        case ConsensusError::kGasUsedAboveLimit:
            return "gas used above gas limit";
        case ConsensusError::kInvalidBaseFee:
            return "invalid base fee";
        case ConsensusError::kInvalidCancunFields:
            return "invalid withdrawals/blob/beacon fields";
        case ConsensusError::kBadSeal:
            return "bad seal";
        case ConsensusError::kUnauthorizedSigner:
            return "not a signer";
        case ConsensusError::kRecentlySigned:
            return "signed recently";
    }
    return "unknown consensus error";
}

Result<Hash, ConsensusError> seal_hash(const Header& header) {
    if (header.extra_data.size() < kExtraSeal) return fail(ConsensusError::kMissingSeal);
    Header unsealed = header;
    unsealed.extra_data.resize(header.extra_data.size() - kExtraSeal);
    return unsealed.hash();
}

Result<void, ConsensusError> seal(Header& header, const PrivateKey& key) {
    if (header.extra_data.size() < kExtraVanity + kExtraSeal) return fail(ConsensusError::kMissingSeal);
    auto h = seal_hash(header);
    if (!h) return fail(h.error());
    auto sig = key.sign(*h);
    if (!sig) return fail(ConsensusError::kBadSeal);
    uint8_t* out = header.extra_data.data() + header.extra_data.size() - kExtraSeal;
    store_be(out, sig->r);
    store_be(out + 32, sig->s);
    out[64] = sig->recovery_id;
    return {};
}

Result<Address, ConsensusError> recover_sealer(const Header& header) {
    if (header.extra_data.size() < kExtraSeal) return fail(ConsensusError::kMissingSeal);
    const uint8_t* in = header.extra_data.data() + header.extra_data.size() - kExtraSeal;
    Signature sig;
    sig.r = load_be32(in);
    sig.s = load_be32(in + 32);
    if (in[64] > 1) return fail(ConsensusError::kBadSeal);
    sig.recovery_id = in[64];
    auto h = seal_hash(header);
    if (!h) return fail(h.error());
    // Low s is required so a seal cannot be re-encoded into a second valid block hash (EIP-2 malleability).
    auto a = recover_address(*h, sig, LowS::kRequire);
    if (!a) return fail(ConsensusError::kBadSeal);
    return *a;
}

Result<std::vector<Address>, ConsensusError> checkpoint_signers(bytes_view extra) {
    if (extra.size() < kExtraVanity) return fail(ConsensusError::kMissingVanity);
    if (extra.size() < kExtraVanity + kExtraSeal) return fail(ConsensusError::kMissingSeal);
    const size_t n = extra.size() - kExtraVanity - kExtraSeal;
    if (n == 0 || n % 20 != 0) return fail(ConsensusError::kInvalidCheckpoint);
    std::vector<Address> out;
    for (size_t off = kExtraVanity; off < kExtraVanity + n; off += 20) {
        out.push_back(Address::from_view(extra.substr(off, 20)));
        if (out.size() > 1 && !(out[out.size() - 2] < out.back())) return fail(ConsensusError::kInvalidCheckpoint);
    }
    return out;
}

SignerSet::SignerSet(std::vector<Address> signers) : signers_(std::move(signers)) {
    std::sort(signers_.begin(), signers_.end());
    signers_.erase(std::unique(signers_.begin(), signers_.end()), signers_.end());
}

std::optional<size_t> SignerSet::index_of(const Address& a) const noexcept {
    auto it = std::lower_bound(signers_.begin(), signers_.end(), a);
    if (it == signers_.end() || *it != a) return std::nullopt;
    return static_cast<size_t>(it - signers_.begin());
}

bool SignerSet::in_turn(uint64_t number, const Address& a) const noexcept {
    const auto i = index_of(a);
    return i.has_value() && !signers_.empty() && *i == number % signers_.size();
}

bool may_seal(const SignerSet& signers, const Address& signer, std::span<const Address> recent_sealers) noexcept {
    // EIP-225: with limit = floor(N/2) + 1, the signer must not appear among the previous limit - 1 blocks.
    const size_t look = std::min(recent_sealers.size(), signers.recent_limit() - 1);
    for (size_t i = 0; i < look; ++i)
        if (recent_sealers[i] == signer) return false;
    return true;
}

Result<Address, ConsensusError> verify_header(const Header& header, const Header& parent, const ChainConfig& config,
                                              const SignerSet& signers, std::span<const Address> recent_sealers) {
    using E = ConsensusError;
    if (header.parent_hash != parent.hash()) return fail(E::kUnknownParent);
    if (header.number != parent.number + 1) return fail(E::kBadNumber);
    if (!header.mix_hash.is_zero()) return fail(E::kInvalidMixDigest);
    if (header.ommers_hash != kEmptyOmmersHash) return fail(E::kInvalidOmmersHash);
    const bool zero_nonce = std::all_of(header.nonce.begin(), header.nonce.end(), [](uint8_t b) { return b == 0; });
    if (!header.coinbase.is_zero() || !zero_nonce) return fail(E::kInvalidVote);
    // Yellow Paper 4.3.4 bound on gas-limit drift, as Clique chains keep it.
    const uint64_t bound = parent.gas_limit / 1024;
    const uint64_t diff =
        header.gas_limit > parent.gas_limit ? header.gas_limit - parent.gas_limit : parent.gas_limit - header.gas_limit;
    if (header.gas_limit < 5000 || (diff >= bound && diff != 0)) return fail(E::kInvalidGasLimit);
    if (header.gas_used > header.gas_limit) return fail(E::kGasUsedAboveLimit);
    if (header.base_fee_per_gas != config.base_fee_per_gas) return fail(E::kInvalidBaseFee);
    if (header.withdrawals_root != kEmptyTrieRoot || header.blob_gas_used != 0 || header.excess_blob_gas != 0 ||
        !header.parent_beacon_block_root.is_zero())
        return fail(E::kInvalidCancunFields);

    const bytes& extra = header.extra_data;
    if (extra.size() < kExtraVanity) return fail(E::kMissingVanity);
    if (extra.size() < kExtraVanity + kExtraSeal) return fail(E::kMissingSeal);
    if (is_checkpoint(header.number, config.clique)) {
        auto listed = checkpoint_signers(extra);
        if (!listed) return fail(listed.error());
        if (*listed != signers.signers()) return fail(E::kInvalidCheckpoint);
    } else if (extra.size() != kExtraVanity + kExtraSeal) {
        return fail(E::kExtraSigners);
    }

    if (header.difficulty != uint256{kDiffInTurn} && header.difficulty != uint256{kDiffNoTurn})
        return fail(E::kInvalidDifficulty);
    if (header.timestamp < parent.timestamp || header.timestamp - parent.timestamp < config.clique.period)
        return fail(E::kInvalidTimestamp);

    auto sealer = recover_sealer(header);
    if (!sealer) return fail(sealer.error());
    if (!signers.contains(*sealer)) return fail(E::kUnauthorizedSigner);
    if (!may_seal(signers, *sealer, recent_sealers)) return fail(E::kRecentlySigned);
    if (header.difficulty != uint256{signers.difficulty(header.number, *sealer)}) return fail(E::kWrongDifficulty);
    return *sealer;
}

uint64_t wiggle_delay_ms(uint64_t seed, uint64_t number, size_t signer_count) noexcept {
    // splitmix64 of (seed, number): a seeded, platform-independent draw.
    uint64_t z = seed ^ (number * 0x9e3779b97f4a7c15ULL) ^ 0xd1b54a32d192ed03ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    const uint64_t range = (signer_count / 2 + 1) * kWiggleMs;
    return z % range;
}

}  // namespace swarm::chain::clique
