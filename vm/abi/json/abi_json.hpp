#pragma once
/// ContractAbi as solc's JSON ABI (docs, "JSON" in the ABI specification): an array of entries with
/// type / name / inputs / outputs / stateMutability / anonymous / indexed / components / internalType.
///
/// The writer produces exactly solc's compact form: entries sorted by (type, name) and keys in alphabetical
/// order, so a native contract's ABI is byte-identical to what solc would print for the same interface.
/// The reader accepts any solc or ethers JSON ABI (legacy "constant"/"payable" fields included) and returns
/// an error, never throws, on malformed input.

#include <string>
#include <string_view>

#include "vm/abi/signature.hpp"
#include "vm/base/result.hpp"

namespace swarm::vm {

/// The JSON ABI of `abi`, compact (no whitespace), as solc prints it. Never fails.
std::string to_json(const ContractAbi& abi);

/// Parses a JSON ABI. Returns an Error naming the offending entry on malformed JSON, an unknown entry type,
/// a bad or missing field, or a type string that parse_abi_type rejects.
Result<ContractAbi> parse_abi_json(std::string_view json);

}  // namespace swarm::vm
