#pragma once
/// Views of the task tree and the token for `ledger`: the consensus set, the open proposals, balances ranked,
/// and one robot's reports and rewards. Each calls the contracts' view functions with eth_call semantics on
/// the head state (ChainSource::call) and decodes the answers by the catalog's ABI; rewards come from the
/// task tree's Reward logs. Results are JSON rows (objects with the same keys), which the CLI prints as a
/// table, one JSON document or JSON lines. Integers are decimal strings (256-bit values survive JSON).

#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "chain/ledger/abi_catalog.hpp"
#include "chain/ledger/source.hpp"
#include "vm/abi/abi_value.hpp"

namespace swarm::chain::ledger {

/// Calls `function_name` of the contract at `to` (its ABI from `catalog`) with `args` and decodes the
/// return values. Fails when the ABI has no such function, the contract has no code, the call reverts
/// (with the reason when it is Error(string)) or the output does not decode.
Result<std::vector<vm::AbiValue>> call_view(ChainSource& source, const AbiCatalog& catalog, const Address& to,
                                            const std::string& function_name, std::span<const vm::AbiValue> args = {});

/// consensusSet(): rows {landmark_id, x_um, y_um}.
Result<nlohmann::json> consensus_set_rows(ChainSource& source, const AbiCatalog& catalog);
/// proposals(): rows {report_id, x_um, y_um, deposit}.
Result<nlohmann::json> proposals_rows(ChainSource& source, const AbiCatalog& catalog);
/// Token balances of every address seen in the chain (the genesis signers, transaction senders and
/// recipients, Transfer and Reward log parties) and of `extra` (e.g. the genesis file's holders), highest
/// first: rows {rank, address, balance}; zero balances left out; at most `top` rows (0: all).
Result<nlohmann::json> balances_rows(ChainSource& source, const AbiCatalog& catalog, size_t top,
                                     const std::vector<Address>& extra = {});
/// reportsOf(robot) and getReport(id) for each: rows {report_id, x_um, y_um, task, deposit, reward, status,
/// block}.
Result<nlohmann::json> robot_reports_rows(ChainSource& source, const AbiCatalog& catalog, const Address& robot);
/// The Reward logs naming `robot`: rows {block, tx_index, report_id, amount}.
Result<nlohmann::json> robot_rewards_rows(ChainSource& source, const AbiCatalog& catalog, const Address& robot);

}  // namespace swarm::chain::ledger
