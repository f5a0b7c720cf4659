#pragma once
/// Chain configuration and the genesis file: JSON -> ChainConfig, the genesis block and its state.
///
/// Genesis JSON shape (chain/block/README.md):
///     { "config": { "chainId": 1337, "clique": { "period": 2, "epoch": 30000 }, "baseFeePerGas": 0 },
///       "timestamp": 0, "gasLimit": 30000000,
///       "extraData": "0x..." | "signers": ["0x...", ...],
///       "alloc": { "0xaddr": { "balance": "0x..", "nonce": 0, "code": "0x..", "storage": { "0x..": "0x.." } } },
///       "native": [ { "kind": "swarm:token", "address": "0x...", "params": { ... } } ] }
/// Integers may be JSON numbers, decimal strings or 0x-hex strings. Parsing never throws and never aborts:
/// every malformed input gets an Error naming the field. Pure functions, thread-safe.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "chain/block/block.hpp"
#include "chain/state/state.hpp"
#include "vm/base/result.hpp"

namespace swarm::chain {

/// Clique parameters (EIP-225).
struct CliqueConfig {
    /// Minimum seconds between a block and its parent (timestamp >= parent + period). Default 2 s.
    uint64_t period = 2;
    /// Blocks between checkpoints, whose extra data repeats the signer list. Default 30000 (as geth).
    uint64_t epoch = 30000;
    friend bool operator==(const CliqueConfig&, const CliqueConfig&) = default;
};

/// Chain-wide constants every node must agree on.
struct ChainConfig {
    /// EIP-155 chain id. Default 1337.
    uint64_t chain_id = 1337;
    CliqueConfig clique;
    /// The constant base fee of every block (no EIP-1559 adjustment on a swarm chain). Default 0.
    uint256 base_fee_per_gas;
    friend bool operator==(const ChainConfig&, const ChainConfig&) = default;
};

/// One pre-funded account of the genesis state.
struct GenesisAccount {
    uint256 balance;
    uint64_t nonce = 0;
    bytes code;
    std::map<uint256, uint256> storage;
    friend bool operator==(const GenesisAccount&, const GenesisAccount&) = default;
};

/// A native contract to instantiate at genesis. Kept as parsed data: the contract registry interprets it.
struct NativeSpec {
    std::string kind;
    Address address;
    /// The "params" object re-serialized as compact JSON ("{}" when absent).
    std::string params_json;
    friend bool operator==(const NativeSpec&, const NativeSpec&) = default;
};

/// A parsed genesis file.
struct Genesis {
    ChainConfig config;
    uint64_t timestamp = 0;
    uint64_t gas_limit = 30'000'000;
    /// The initial signers, sorted ascending (Clique orders signers by address).
    std::vector<Address> signers;
    /// Ordered by address so the genesis state never depends on JSON key order.
    std::map<Address, GenesisAccount> alloc;
    std::vector<NativeSpec> native;
};

/// Parses a genesis file. Fails with an Error naming the offending field for malformed JSON, a missing or
/// mistyped field, a bad address/hex/integer, an extraData whose signer section is not a multiple of 20 bytes,
/// or no signers at all.
Result<Genesis> parse_genesis(std::string_view json) noexcept;

/// The Clique checkpoint extra data: 32 zero bytes of vanity || sorted signers || 65 zero bytes of seal.
bytes checkpoint_extra_data(const std::vector<Address>& sorted_signers);

/// The genesis state: every alloc account (native contracts are not instantiated here; the chain's genesis state is
/// chain::natives::genesis_state_with_natives(), which adds them).
State genesis_state(const Genesis& genesis);

/// The genesis header: number 0, difficulty 1, the checkpoint extra data, the state root of `state`, empty
/// transactions and receipts roots, the configured gas limit, timestamp and base fee.
Block genesis_block(const Genesis& genesis, const State& state);

}  // namespace swarm::chain
