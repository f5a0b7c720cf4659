#pragma once
/// The swarm's token: a native ERC-20 with OpenZeppelin 4.9 semantics and revert reasons, so a wallet, an
/// ethers.js client or a Solidity contract cannot tell it from a solc-compiled OpenZeppelin ERC20
/// (tests/contracts/token/solidity/ReferenceToken.sol is that contract, slot for slot).
///
/// ABI: name(), symbol(), decimals(), totalSupply(), balanceOf(address), transfer(address,uint256),
/// approve(address,uint256), transferFrom(address,address,uint256), allowance(address,address), the
/// Transfer and Approval events; plus minter(), mint(address,uint256) and burn(address,uint256).
///
/// Minting and burning: the token records one `minter` address, fixed at genesis. Only the minter may call
/// mint(to, amount) (new supply, Transfer(0, to, amount)) and burn(from, amount) (removes supply from any
/// holder without an allowance, Transfer(from, 0, amount)); anyone else gets "Token: caller is not the
/// minter". The task-tree contract is the minter: it mints inflation rewards and burns penalties through
/// ordinary calls (mint()/burn() helpers below), so the token stays a plain ERC-20 to everyone else and every
/// supply change is a call with a log, visible to replay. A zero minter disables minting for good.
///
/// Storage (solc's layout of the reference contract):
///   slot 0  mapping(address => uint256) balances
///   slot 1  mapping(address => mapping(address => uint256)) allowances
///   slot 2  uint256 totalSupply
///   slot 3  string name
///   slot 4  string symbol
///   slot 5  uint8 decimals (byte 0) | address minter (bytes 1..20)

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/native/context.hpp"
#include "vm/native/contract.hpp"
#include "vm/native/registry.hpp"
#include "vm/native/storage.hpp"

namespace swarm::contracts::token {

/// The native kind name; the account code is vm::native::native_code(kKind).
inline constexpr std::string_view kKind = "swarm:token";

/// The account code of a token account.
bytes code();

/// The token's storage, bound to a backend (a CallContext in a call, MapStorage at genesis).
struct TokenStorage {
    explicit TokenStorage(vm::native::StorageBackend& s) noexcept
        : balances(s, 0),
          allowances(s, 1),
          total_supply(s, 2),
          name(s, 3),
          symbol(s, 4),
          decimals(s, 5, 0),
          minter(s, 5, 1) {}

    vm::native::Mapping<Address, uint256> balances;
    vm::native::Mapping<Address, vm::native::Mapping<Address, uint256>> allowances;
    vm::native::Value<uint256> total_supply;
    vm::native::StorageString name;
    vm::native::StorageString symbol;
    vm::native::Value<uint8_t> decimals;
    vm::native::Value<Address> minter;
};

/// What genesis sets.
struct TokenGenesis {
    std::string name = "Swarm Token";
    std::string symbol = "SWARM";
    uint8_t decimals = 18;
    Address minter;                                    ///< zero: nobody can mint or burn
    std::vector<std::pair<Address, uint256>> holders;  ///< initial balances; repeated holders add up
};

enum class [[nodiscard]] TokenError : uint8_t{
    supply_overflow,  ///< the initial balances sum to 2^256 or more
    zero_holder,      ///< an initial balance for the zero address (OpenZeppelin: mint to the zero address)
};

const char* to_string(TokenError e) noexcept;

/// The storage slots (non-zero only, in slot order) of a token account at genesis. The chain's genesis
/// writes them into the account together with code(). No Transfer events are implied.
Result<std::map<uint256, uint256>, TokenError> genesis_storage(const TokenGenesis& genesis);

/// A new token definition (stateless; one serves every token account).
std::unique_ptr<vm::native::NativeContract> make_token();

/// Registers the token in `registry` (call once at start-up, e.g. with vm::native::default_registry()).
Result<const vm::native::NativeContract*, vm::native::RegistryError> register_token(
    vm::native::NativeRegistry& registry);

// ---- for other native contracts (the task tree): ordinary calls to a token account ----------------------

/// Calls token.mint(to, amount) from ctx.self(), which must be the token's minter.
Result<void, vm::native::CallFailure> mint(vm::native::CallContext& ctx, const Address& token, const Address& to,
                                           const uint256& amount);
/// Calls token.burn(from, amount) from ctx.self(), which must be the token's minter.
Result<void, vm::native::CallFailure> burn(vm::native::CallContext& ctx, const Address& token, const Address& from,
                                           const uint256& amount);
/// Calls token.transfer(to, amount): pays from ctx.self()'s own balance.
Result<void, vm::native::CallFailure> transfer(vm::native::CallContext& ctx, const Address& token, const Address& to,
                                               const uint256& amount);
/// Calls token.transferFrom(from, to, amount) (needs an allowance from `from` to ctx.self()).
Result<void, vm::native::CallFailure> transfer_from(vm::native::CallContext& ctx, const Address& token,
                                                    const Address& from, const Address& to, const uint256& amount);
/// STATICCALLs token.balanceOf(account).
Result<uint256, vm::native::CallFailure> balance_of(vm::native::CallContext& ctx, const Address& token,
                                                    const Address& account);

}  // namespace swarm::contracts::token
