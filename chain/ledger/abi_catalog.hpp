#pragma once
/// The contract interfaces the ledger knows, for decoding logs and calling views: the native token at
/// 0x…5001 (its ABI from the native contract definition, as vm/abi/json prints it), the task tree at 0x…5002
/// (TaskTree.abi.json, read at run time: from --abi files and default locations, else the fixed signatures of
/// the cross-team ABI), and any JSON ABI given on the command line, bound to an address or to every address.
///
/// Not thread-safe while loading; const methods may be shared afterwards.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "chain/types/log.hpp"
#include "vm/abi/signature.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"

namespace swarm::chain::ledger {

/// The fixed addresses of the swarm's native contracts.
Address token_address();
Address task_tree_address();

/// One known interface.
struct KnownContract {
    std::string name;
    vm::ContractAbi abi;
};

/// A log decoded by an ABI event.
struct DecodedLog {
    std::string contract;
    std::string event;
    /// (parameter name, value as text) in declaration order.
    std::vector<std::pair<std::string, std::string>> args;
};

/// A value as text: integers in decimal (signed for intN), addresses and bytes as 0x-hex, lists in [..].
std::string format_value(const vm::AbiType& type, const vm::AbiValue& value);
/// A value as JSON (integers as decimal strings, so 256-bit values survive).
nlohmann::json value_json(const vm::AbiType& type, const vm::AbiValue& value);

class AbiCatalog {
  public:
    /// The token's ABI and the task tree's fixed signatures (replaced by a TaskTree.abi.json when found).
    AbiCatalog();

    /// Binds a JSON ABI to `address` (nullopt: used for logs of any address no other ABI claims). Fails when
    /// the file cannot be read or parsed.
    Result<void> load_file(const std::string& path, std::optional<Address> address, const std::string& name);
    /// "FILE" or "0xADDRESS=FILE"; a file named TaskTree.abi.json binds to the task tree address.
    Result<void> load_argument(const std::string& argument);
    /// Loads TaskTree.abi.json from the default locations (see default_task_tree_abi_paths); returns the path
    /// used, nullopt when none exists (the fixed signatures stay).
    std::optional<std::string> load_default_task_tree_abi();

    /// The contract at `address`, or nullptr.
    const KnownContract* at(const Address& address) const;
    /// The event named `name` in any known ABI (the contract at `address` first), or nullptr.
    const vm::AbiEvent* find_event(const std::string& name, const std::optional<Address>& address) const;
    /// Decodes a log by the ABI of its address, else by any unbound ABI with that topic 0.
    std::optional<DecodedLog> decode(const Log& log) const;

  private:
    std::map<Address, KnownContract> bound_;
    std::vector<KnownContract> unbound_;
};

/// Where TaskTree.abi.json is looked for, in order: $SWARM_TASK_TREE_ABI, <dir of the ledger
/// binary>/../../contracts/task_tree/ and <dir>/../contracts/task_tree/ (build trees), then the source tree's
/// contracts/task_tree/.
std::vector<std::string> default_task_tree_abi_paths();

/// The task tree's interface from the fixed cross-team signatures (views, submitReport and events).
vm::ContractAbi task_tree_fallback_abi();

}  // namespace swarm::chain::ledger
