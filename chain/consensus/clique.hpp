#pragma once
/// Clique proof of authority (EIP-225) as a swarm chain uses it: sealing hash, seal and sealer recovery, the
/// signer list of a checkpoint's extra data, in-turn order, difficulty, the recent-signer rule, the block
/// period, extra-data layout and the wiggle delay of out-of-turn sealers.
///
/// Signer votes (coinbase/nonce proposals) are not supported: the signer set is fixed by the genesis
/// checkpoint, so a header must carry coinbase 0 and nonce 0, and every checkpoint must repeat the genesis
/// signers. Pure functions, thread-safe.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "chain/block/block.hpp"
#include "chain/block/genesis.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::chain::clique {

/// EIP-225: bytes of signer vanity at the front of extra data.
inline constexpr size_t kExtraVanity = 32;
/// EIP-225: bytes of the secp256k1 seal (r || s || v, v in {0, 1}) at the end of extra data.
inline constexpr size_t kExtraSeal = 65;
/// EIP-225: difficulty of a block sealed by the in-turn signer.
inline constexpr uint64_t kDiffInTurn = 2;
/// EIP-225: difficulty of a block sealed out of turn.
inline constexpr uint64_t kDiffNoTurn = 1;
/// EIP-225 (geth's wiggleTime): out-of-turn sealers wait up to (N/2 + 1) times this.
inline constexpr uint64_t kWiggleMs = 500;

/// Why a header breaks a Clique rule (or a general header rule checked with it).
enum class [[nodiscard]] ConsensusError : uint8_t{
    kUnknownParent,        ///< parent_hash is not the given parent's hash
    kBadNumber,            ///< number != parent.number + 1
    kMissingVanity,        ///< extra data shorter than the 32-byte vanity
    kMissingSeal,          ///< extra data too short to hold vanity and seal
    kExtraSigners,         ///< a non-checkpoint header lists signers in its extra data
    kInvalidCheckpoint,    ///< a checkpoint's signer list is malformed or differs from the signer set
    kInvalidMixDigest,     ///< mix_hash is not zero
    kInvalidOmmersHash,    ///< ommers hash is not keccak(rlp([]))
    kInvalidVote,          ///< coinbase or nonce non-zero (votes are not supported)
    kInvalidDifficulty,    ///< difficulty is neither 1 nor 2
    kWrongDifficulty,      ///< difficulty does not match the sealer's turn
    kInvalidTimestamp,     ///< timestamp < parent.timestamp + period
    kInvalidGasLimit,      ///< gas limit changed by more than parent/1024 or below 5000
    kGasUsedAboveLimit,    ///< gas_used > gas_limit
    kInvalidBaseFee,       ///< base fee differs from the chain's constant
    kInvalidCancunFields,  ///< withdrawals root not empty, or blob gas / beacon root non-zero
    kBadSeal,              ///< the seal does not recover to a public key
    kUnauthorizedSigner,   ///< the sealer is not in the signer set
    kRecentlySigned,       ///< the sealer sealed one of the last floor(N/2) blocks
};

/// The name of the rule ("bad seal", "signed recently", ...).
std::string_view to_string(ConsensusError e) noexcept;

/// The hash a sealer signs: keccak256(rlp(header)) with the last 65 bytes (the seal) cut from extra data.
/// Fails with kMissingSeal when extra data is shorter than 65 bytes.
Result<Hash, ConsensusError> seal_hash(const Header& header);

/// Writes the seal of `key` into the last 65 bytes of header.extra_data (which must already have room for
/// vanity and seal: kMissingSeal otherwise).
Result<void, ConsensusError> seal(Header& header, const PrivateKey& key);

/// The address that sealed `header`. Fails with kMissingSeal or kBadSeal (v not 0/1, r/s out of range, no key).
Result<Address, ConsensusError> recover_sealer(const Header& header);

/// The signer list of a checkpoint header's extra data, in the order written. Fails with kMissingVanity,
/// kMissingSeal or kInvalidCheckpoint (length not a multiple of 20, unsorted or duplicate addresses, empty).
Result<std::vector<Address>, ConsensusError> checkpoint_signers(bytes_view extra_data);

/// The sorted, fixed set of authorized signers.
class SignerSet {
  public:
    /// `signers` in any order; duplicates are removed.
    explicit SignerSet(std::vector<Address> signers);

    /// The signers, sorted ascending.
    const std::vector<Address>& signers() const noexcept { return signers_; }
    /// N, the number of signers.
    size_t size() const noexcept { return signers_.size(); }
    /// The position of `a` in the sorted list, or nullopt when it is not a signer.
    std::optional<size_t> index_of(const Address& a) const noexcept;
    /// True when `a` is a signer.
    bool contains(const Address& a) const noexcept { return index_of(a).has_value(); }
    /// EIP-225: `a` is in turn for block `number` when its index == number % N.
    bool in_turn(uint64_t number, const Address& a) const noexcept;
    /// The in-turn signer of block `number`. The set must not be empty.
    const Address& in_turn_signer(uint64_t number) const noexcept { return signers_[number % signers_.size()]; }
    /// kDiffInTurn or kDiffNoTurn for `a` sealing block `number`.
    uint64_t difficulty(uint64_t number, const Address& a) const noexcept {
        return in_turn(number, a) ? kDiffInTurn : kDiffNoTurn;
    }
    /// EIP-225: a signer may seal at most one of any floor(N/2) + 1 consecutive blocks.
    size_t recent_limit() const noexcept { return signers_.size() / 2 + 1; }

  private:
    std::vector<Address> signers_;
};

/// EIP-225 checkpoint: block numbers divisible by the epoch (only genesis when the epoch is 0).
inline bool is_checkpoint(uint64_t number, const CliqueConfig& clique) noexcept {
    return clique.epoch == 0 ? number == 0 : number % clique.epoch == 0;
}

/// Verifies `header` against its `parent` and the Clique rules. `recent_sealers` are the sealers of the
/// ancestors, most recent (the parent's sealer) first; at least recent_limit() - 1 of them are looked at
/// (fewer only near genesis, whose sealer is none). Returns the sealer on success, else the first rule
/// broken, in this order: linkage, header fields, extra data, difficulty value, timestamp, seal, signer,
/// recents, turn. Does not check the timestamp against a clock (a node's concern).
Result<Address, ConsensusError> verify_header(const Header& header, const Header& parent, const ChainConfig& config,
                                              const SignerSet& signers, std::span<const Address> recent_sealers);

/// Whether `signer` may seal the block after `recent_sealers` (most recent first) under the recents rule.
bool may_seal(const SignerSet& signers, const Address& signer, std::span<const Address> recent_sealers) noexcept;

/// The random delay an out-of-turn sealer waits before broadcasting block `number` in wall-clock mode: a
/// value in [0, (N/2 + 1) * 500) milliseconds, a pure function of (seed, number, N). In-turn sealers do not
/// wait (the caller decides). Deterministic so simulations are reproducible.
uint64_t wiggle_delay_ms(uint64_t seed, uint64_t number, size_t signer_count) noexcept;

}  // namespace swarm::chain::clique
