#pragma once
/// The chain's native contracts: which kinds exist, how their genesis "params" become storage, and the
/// genesis state with them installed.
///
/// Kinds (fixed cross-team names): "swarm:token" (contracts/token) and "swarm:task_tree"
/// (contracts/task_tree, when that library is built). A genesis "native" entry
///     { "kind": "swarm:token", "address": "0x...5001", "params": { ... } }
/// becomes an account at `address` with code vm::native::native_code(kind), nonce 1 (as a created contract,
/// EIP-161) and the storage the contract's genesis_storage() computes from the params, so the genesis state
/// root (and so the genesis hash) covers the native contracts: every node, the ledger replay and the robots
/// that open the same genesis file see the same chain.
///
/// Token params (all optional): "name" (string, default "Swarm Token"), "symbol" (default "SWARM"),
/// "decimals" (0..255, default 18), "minter" (address, default zero = no minting), "balances"
/// ({ "0xaddr": amount, ... }; amounts as genesis integers, the sum below 2^256).
/// Task-tree params: the fields of contracts::task_tree::TaskTreeParams (chain/natives/README.md).
///
/// Thread safety: register_natives() mutates the registry it is given (see NativeRegistry); the other
/// functions are pure or only read the registry.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "chain/block/genesis.hpp"
#include "chain/state/state.hpp"
#include "vm/base/result.hpp"
#include "vm/native/registry.hpp"

namespace swarm::chain::natives {

/// The token's kind and its conventional genesis address (0x...5001).
inline constexpr std::string_view kTokenKind = "swarm:token";
/// The task tree's kind and its conventional genesis address (0x...5002); it is the token's minter.
inline constexpr std::string_view kTaskTreeKind = "swarm:task_tree";

/// 0x0000000000000000000000000000000000005001.
Address token_address() noexcept;
/// 0x0000000000000000000000000000000000005002.
Address task_tree_address() noexcept;

/// The kinds this build knows, sorted ("swarm:task_tree" only when contracts/task_tree is built).
std::vector<std::string> known_kinds();

/// True when this build knows `kind`.
bool is_known_kind(std::string_view kind) noexcept;

/// Registers every known kind into `registry`, skipping kinds it already holds (so a second call, or a
/// registry a test filled by hand, is fine). Fails when a contract definition is refused (a programming
/// error surfaced at start-up). Must not run concurrently with other uses of `registry`.
Result<void> register_natives(vm::native::NativeRegistry& registry);

/// vm::native::default_registry() with every known kind registered. The first call registers them (under
/// std::call_once, so concurrent first calls are safe); later calls only return the registry. Aborts never:
/// a refused definition is reported on the first call's result and again on every later call.
Result<const vm::native::NativeRegistry*> default_natives();

/// The genesis storage (non-zero slots) of one native entry, from its params. Fails with an Error naming the
/// field ("native[0].params.decimals: must be in 0..255 (got 300)"): unknown kind, unknown field, wrong
/// type, value out of range, or the contract's own genesis check (e.g. token balances overflowing).
/// `where` prefixes the messages (default "native[?]").
Result<std::map<uint256, uint256>> genesis_storage(const NativeSpec& spec, const std::string& where = "native[?]");

/// Installs every genesis.native entry into `state` (code, nonce 1, storage). Fails naming the entry for an
/// unknown kind, bad params, the zero address or a precompile address (0x01..0x0a), two entries at one
/// address, or an entry whose address is also an "alloc" account. On failure `state` may hold the entries
/// before the failing one.
Result<void> install_natives(const Genesis& genesis, State& state);

/// chain::genesis_state(genesis) plus install_natives(): the genesis state every component must use. Also
/// registers the native kinds in the default registry (default_natives()), so that a node that opens a
/// genesis can execute its natives. Fails as install_natives or default_natives.
Result<State> genesis_state_with_natives(const Genesis& genesis);

}  // namespace swarm::chain::natives
