#include "contracts/token/token.hpp"

#include "vm/native/event.hpp"

namespace swarm::contracts::token {

using vm::native::CallContext;
using vm::native::CallFailure;
using vm::native::Event;
using vm::native::Outcome;

namespace {

const Event<Address, Address, uint256> kTransfer{
    "event Transfer(address indexed from, address indexed to, uint256 value)"};
const Event<Address, Address, uint256> kApproval{
    "event Approval(address indexed owner, address indexed spender, uint256 value)"};

// OpenZeppelin Contracts 4.9 ERC20 revert reasons, word for word: callers match on them.
constexpr std::string_view kTransferFromZero = "ERC20: transfer from the zero address";
constexpr std::string_view kTransferToZero = "ERC20: transfer to the zero address";
constexpr std::string_view kExceedsBalance = "ERC20: transfer amount exceeds balance";
constexpr std::string_view kApproveFromZero = "ERC20: approve from the zero address";
constexpr std::string_view kApproveToZero = "ERC20: approve to the zero address";
constexpr std::string_view kInsufficientAllowance = "ERC20: insufficient allowance";
constexpr std::string_view kMintToZero = "ERC20: mint to the zero address";
constexpr std::string_view kBurnFromZero = "ERC20: burn from the zero address";
constexpr std::string_view kBurnExceedsBalance = "ERC20: burn amount exceeds balance";
constexpr std::string_view kNotMinter = "Token: caller is not the minter";

/// Panic(0x11): solc 0.8's checked arithmetic overflow.
constexpr uint64_t kPanicOverflow = 0x11;

class Token final : public vm::native::NativeContract {
  public:
    Token() : NativeContract(std::string(kKind)) {
        method("function name() view returns (string)", &Token::name);
        method("function symbol() view returns (string)", &Token::symbol);
        method("function decimals() view returns (uint8)", &Token::decimals);
        method("function totalSupply() view returns (uint256)", &Token::total_supply);
        method("function balanceOf(address account) view returns (uint256)", &Token::balance_of);
        method("function allowance(address owner, address spender) view returns (uint256)", &Token::allowance);
        method("function transfer(address to, uint256 amount) returns (bool)", &Token::transfer);
        method("function approve(address spender, uint256 amount) returns (bool)", &Token::approve);
        method("function transferFrom(address from, address to, uint256 amount) returns (bool)", &Token::transfer_from);
        method("function minter() view returns (address)", &Token::minter);
        method("function mint(address to, uint256 amount)", &Token::mint);
        method("function burn(address from, uint256 amount)", &Token::burn);
        event(kTransfer);
        event(kApproval);
    }

  private:
    std::string name(CallContext& ctx) const { return TokenStorage(ctx).name.get(); }
    std::string symbol(CallContext& ctx) const { return TokenStorage(ctx).symbol.get(); }
    uint8_t decimals(CallContext& ctx) const { return TokenStorage(ctx).decimals.get(); }
    uint256 total_supply(CallContext& ctx) const { return TokenStorage(ctx).total_supply.get(); }
    uint256 balance_of(CallContext& ctx, const Address& account) const {
        return TokenStorage(ctx).balances[account].get();
    }
    uint256 allowance(CallContext& ctx, const Address& owner, const Address& spender) const {
        return TokenStorage(ctx).allowances[owner][spender].get();
    }
    Address minter(CallContext& ctx) const { return TokenStorage(ctx).minter.get(); }

    Outcome<bool> transfer(CallContext& ctx, const Address& to, const uint256& amount) const {
        if (auto r = move(ctx, ctx.sender(), to, amount); !r) return ctx.halt();
        return true;
    }

    Outcome<bool> approve(CallContext& ctx, const Address& spender, const uint256& amount) const {
        if (auto r = set_allowance(ctx, ctx.sender(), spender, amount); !r) return ctx.halt();
        return true;
    }

    Outcome<bool> transfer_from(CallContext& ctx, const Address& from, const Address& to, const uint256& amount) const {
        // OpenZeppelin 4.9 _spendAllowance: an infinite allowance is never decreased; otherwise the
        // decrease goes through _approve and so emits Approval.
        TokenStorage s(ctx);
        const uint256 current = s.allowances[from][ctx.sender()].get();
        if (current != uint256::max()) {
            if (current < amount) return ctx.revert(kInsufficientAllowance);
            if (auto r = set_allowance(ctx, from, ctx.sender(), current - amount); !r) return ctx.halt();
        }
        if (auto r = move(ctx, from, to, amount); !r) return ctx.halt();
        return true;
    }

    Outcome<void> mint(CallContext& ctx, const Address& to, const uint256& amount) const {
        TokenStorage s(ctx);
        if (!only_minter(ctx, s)) return ctx.revert(kNotMinter);
        if (to.is_zero()) return ctx.revert(kMintToZero);
        const uint256 supply = s.total_supply.get();
        bool overflow = false;
        const uint256 new_supply = add_with_carry(supply, amount, overflow);
        if (overflow) return ctx.panic(kPanicOverflow);
        s.total_supply.set(new_supply);
        // Cannot overflow: a balance never exceeds the total supply.
        auto balance = s.balances[to];
        balance.set(balance.get() + amount);
        ctx.emit(kTransfer, Address{}, to, amount);
        return {};
    }

    Outcome<void> burn(CallContext& ctx, const Address& from, const uint256& amount) const {
        TokenStorage s(ctx);
        if (!only_minter(ctx, s)) return ctx.revert(kNotMinter);
        if (from.is_zero()) return ctx.revert(kBurnFromZero);
        auto balance = s.balances[from];
        const uint256 b = balance.get();
        if (b < amount) return ctx.revert(kBurnExceedsBalance);
        balance.set(b - amount);
        s.total_supply.set(s.total_supply.get() - amount);
        ctx.emit(kTransfer, from, Address{}, amount);
        return {};
    }

    static bool only_minter(CallContext& ctx, TokenStorage& s) {
        const Address m = s.minter.get();
        return !m.is_zero() && m == ctx.sender();
    }

    /// OpenZeppelin 4.9 _transfer. Reads the recipient's balance after writing the sender's, so a transfer
    /// to oneself leaves the balance unchanged, as in Solidity.
    static Outcome<void> move(CallContext& ctx, const Address& from, const Address& to, const uint256& amount) {
        if (from.is_zero()) return ctx.revert(kTransferFromZero);
        if (to.is_zero()) return ctx.revert(kTransferToZero);
        TokenStorage s(ctx);
        auto from_balance = s.balances[from];
        const uint256 fb = from_balance.get();
        if (fb < amount) return ctx.revert(kExceedsBalance);
        from_balance.set(fb - amount);
        auto to_balance = s.balances[to];
        to_balance.set(to_balance.get() + amount);
        ctx.emit(kTransfer, from, to, amount);
        return {};
    }

    /// OpenZeppelin 4.9 _approve.
    static Outcome<void> set_allowance(CallContext& ctx, const Address& owner, const Address& spender,
                                       const uint256& amount) {
        if (owner.is_zero()) return ctx.revert(kApproveFromZero);
        if (spender.is_zero()) return ctx.revert(kApproveToZero);
        TokenStorage(ctx).allowances[owner][spender].set(amount);
        ctx.emit(kApproval, owner, spender, amount);
        return {};
    }
};

}  // namespace

bytes code() {
    return vm::native::native_code(kKind);
}

const char* to_string(TokenError e) noexcept {
    switch (e) {
        case TokenError::supply_overflow:
            return "initial balances overflow the total supply";
        case TokenError::zero_holder:
            return "initial balance for the zero address";
    }
    return "unknown token error";
}

Result<std::map<uint256, uint256>, TokenError> genesis_storage(const TokenGenesis& genesis) {
    vm::native::MapStorage storage;
    TokenStorage s(storage);
    s.name.set(genesis.name);
    s.symbol.set(genesis.symbol);
    s.decimals.set(genesis.decimals);
    s.minter.set(genesis.minter);
    uint256 supply;
    for (const auto& [holder, amount] : genesis.holders) {
        if (holder.is_zero()) return fail(TokenError::zero_holder);
        bool overflow = false;
        supply = add_with_carry(supply, amount, overflow);
        if (overflow) return fail(TokenError::supply_overflow);
        auto b = s.balances[holder];
        b.set(b.get() + amount);
    }
    s.total_supply.set(supply);
    return storage.slots();
}

std::unique_ptr<vm::native::NativeContract> make_token() {
    return std::make_unique<Token>();
}

Result<const vm::native::NativeContract*, vm::native::RegistryError> register_token(
    vm::native::NativeRegistry& registry) {
    return registry.add(make_token());
}

namespace {

/// ERC-20 calls that return bool: anything but `true` is a failure (as SafeERC20 treats it).
Result<void, CallFailure> expect_true(Result<bool, CallFailure> r) {
    if (!r) return fail(std::move(r.error()));
    if (!*r) return fail(CallFailure{vm::StatusCode::revert, {}, true});
    return {};
}

}  // namespace

Result<void, CallFailure> mint(CallContext& ctx, const Address& token, const Address& to, const uint256& amount) {
    return ctx.call_method(token, "mint(address,uint256)", to, amount);
}

Result<void, CallFailure> burn(CallContext& ctx, const Address& token, const Address& from, const uint256& amount) {
    return ctx.call_method(token, "burn(address,uint256)", from, amount);
}

Result<void, CallFailure> transfer(CallContext& ctx, const Address& token, const Address& to, const uint256& amount) {
    return expect_true(ctx.call_method<bool>(token, "transfer(address,uint256)", to, amount));
}

Result<void, CallFailure> transfer_from(CallContext& ctx, const Address& token, const Address& from, const Address& to,
                                        const uint256& amount) {
    return expect_true(ctx.call_method<bool>(token, "transferFrom(address,address,uint256)", from, to, amount));
}

Result<uint256, CallFailure> balance_of(CallContext& ctx, const Address& token, const Address& account) {
    const bytes input = vm::native::abi_encode_call("balanceOf(address)", account);
    vm::native::CallResult r = ctx.static_call(token, input);
    if (!r.ok()) return fail(CallFailure{r.status, std::move(r.output), false});
    std::tuple<uint256> v;
    if (!vm::native::abi_decode(r.output, v))
        return fail(CallFailure{vm::StatusCode::revert, std::move(r.output), true});
    return std::get<0>(v);
}

}  // namespace swarm::contracts::token
