#pragma once
/// Where native contracts live. A native contract account has real code in state — the marker
/// 0xEF 0x00 followed by the ASCII kind name (e.g. "\xEF\x00swarm:token") — so EXTCODESIZE, EXTCODEHASH and
/// the state root cover which native code sits where, and Solidity callers see a contract. No transaction
/// can deploy such code: EIP-3541 rejects new code starting with 0xEF. (EIP-3540's EOF containers also start
/// with 0xEF 0x00 but continue with version 0x01; kind names are printable ASCII from 0x21, so the two
/// cannot be confused.)
///
/// A host's call() dispatches on the callee's code:
///
///   const bytes_view code = state.code(msg.code_address);
///   if (const NativeContract* n = registry.find_by_code(code))
///       result = native::execute_native(*n, *this, msg);
///   else
///       result = vm::execute(*this, msg, code);

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/native/contract.hpp"

namespace swarm::vm::native {

/// The two bytes every native marker starts with.
inline constexpr uint8_t kNativeMarker0 = 0xEF;
inline constexpr uint8_t kNativeMarker1 = 0x00;
/// Longest kind name accepted.
inline constexpr size_t kMaxKindLength = 64;

/// True when `kind` can name a native contract: 1..64 printable ASCII characters without spaces.
bool valid_kind(std::string_view kind) noexcept;

/// The account code for a native contract of `kind` (0xEF 0x00 ‖ kind). `kind` must be valid_kind().
bytes native_code(std::string_view kind);

/// The kind named by `code` when it is a native marker (a view into `code`), nullopt otherwise.
std::optional<std::string_view> native_kind(bytes_view code) noexcept;

enum class [[nodiscard]] RegistryError : uint8_t{
    null_contract,       ///< add() was given nothing
    invalid_kind,        ///< the kind is not valid_kind()
    duplicate_kind,      ///< a contract of that kind is already registered
    invalid_definition,  ///< the contract's definition_error() is not empty
};

const char* to_string(RegistryError e) noexcept;

/// Kind name -> implementation. Filled once at start-up, then read-only: add() must not run concurrently
/// with anything else; find() and find_by_code() may run on any number of threads at once.
class NativeRegistry {
  public:
    NativeRegistry() = default;
    NativeRegistry(const NativeRegistry&) = delete;
    NativeRegistry& operator=(const NativeRegistry&) = delete;

    /// Takes ownership of `contract`. Returns the registered contract (owned by the registry for its
    /// lifetime), or why it was refused (the contract is then destroyed).
    Result<const NativeContract*, RegistryError> add(std::unique_ptr<NativeContract> contract);

    /// The contract of `kind`, or nullptr.
    const NativeContract* find(std::string_view kind) const noexcept;
    /// The contract whose marker `code` is, or nullptr when `code` is not a native marker or names a kind
    /// that is not registered.
    const NativeContract* find_by_code(bytes_view code) const noexcept;
    /// Registered kinds, sorted.
    std::vector<std::string> kinds() const;

  private:
    std::map<std::string, std::unique_ptr<NativeContract>, std::less<>> contracts_;
};

/// The process-wide registry that contracts/ registers into at start-up through explicit calls
/// (e.g. contracts::token::register_token(default_registry())); constructed on first use, so there is no
/// static-initialisation order to get wrong. Same thread-safety as NativeRegistry.
NativeRegistry& default_registry() noexcept;

}  // namespace swarm::vm::native
