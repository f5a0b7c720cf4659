#pragma once
/// The ethereum/tests GeneralStateTests runner: loads fixture files (JSON: env, pre, transaction with
/// data/gas/value index arrays, post[fork][i] with the expected state root and logs hash or an expected
/// exception), applies each case's transaction with chain/execution, and compares.
///
/// Loading throws nothing out of this library: malformed fixtures are reported as errors. Functions are
/// thread-safe (run_paths itself may use several threads).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "chain/execution/transition.hpp"
#include "chain/state/state.hpp"
#include "chain/types/transaction.hpp"
#include "vm/base/result.hpp"

namespace swarm::chain::statetest {

/// The `transaction` object: scalar fields plus the data/gas/value arrays a case indexes into.
struct TxTemplate {
    TxType type = TxType::kLegacy;
    uint64_t nonce = 0;
    uint256 max_fee_per_gas;           ///< gasPrice for legacy and type-1 transactions
    uint256 max_priority_fee_per_gas;  ///< gasPrice for legacy and type-1 transactions
    std::optional<Address> to;
    Address sender;
    std::vector<bytes> data;
    /// accessLists[i] belongs to data[i]; nullopt where the fixture has null or no list.
    std::vector<std::optional<AccessList>> access_lists;
    /// nullopt where the fixture's value does not fit its type (such a case expects an exception).
    std::vector<std::optional<uint64_t>> gas_limit;
    std::vector<std::optional<uint256>> value;
    uint256 max_fee_per_blob_gas;
    std::vector<Hash> blob_versioned_hashes;
};

/// One post-state entry of the selected fork.
struct PostCase {
    size_t data_index = 0;
    size_t gas_index = 0;
    size_t value_index = 0;
    Hash state_root;
    Hash logs_hash;
    /// Alternatives from `expectException` ("A|B"), without the "TransactionException." prefix; empty
    /// when the transaction must be valid.
    std::vector<std::string> expected_exceptions;
};

/// One named test of a fixture file.
struct StateTest {
    std::string name;
    BlockEnv env;
    State pre;
    TxTemplate tx;
    std::vector<PostCase> cases;
};

/// Loads every test of one fixture file, keeping the post entries of `fork` (tests without that fork get
/// no cases). Fails with a message on unreadable files or malformed JSON/fields.
Result<std::vector<StateTest>> load_file(const std::filesystem::path& file, std::string_view fork);

/// What a case did.
struct CaseOutcome {
    bool passed = false;
    /// Human-readable difference ("state root expected 0x.. actual 0x.."); empty when passed.
    std::string detail;
    Hash state_root;
    Hash logs_hash;
    /// The validation error's fixture name when the transaction was rejected.
    std::string exception;
    /// What the fixture expected.
    Hash expected_state_root;
    Hash expected_logs_hash;
    std::string expected_exception;  ///< "A|B" alternatives, empty when the transaction must be valid
};

/// Runs one case on a copy of the test's pre-state.
CaseOutcome run_case(const StateTest& test, const PostCase& post);

/// The result of one case, located.
struct CaseReport {
    std::string file;  ///< path as reported (relative to RunOptions::relative_to when that is set)
    std::string test;
    size_t data_index = 0;
    size_t gas_index = 0;
    size_t value_index = 0;
    CaseOutcome outcome;

    /// A stable identifier: "<file>:<test>:d<d>g<g>v<v>" (used by the known-failures list).
    std::string id() const;
};

struct RunOptions {
    std::string fork = "Cancun";
    /// Only tests whose file path or name contains this substring (empty: all).
    std::string filter;
    /// Report file paths relative to this folder (empty: as found).
    std::filesystem::path relative_to;
    /// Files run in parallel on this many threads (results are still reported in file order).
    unsigned jobs = 1;
    /// Called for every case in order, passed or failed, on the calling thread (may be empty).
    std::function<void(const CaseReport&)> on_case;
};

struct RunSummary {
    size_t passed = 0;
    size_t failed = 0;
    std::vector<CaseReport> failures;
    /// Files that could not be loaded, with the reason (each also counts as one failed case).
    std::vector<std::string> load_errors;
};

/// Every *.json file under each path (a file, or a folder searched recursively), sorted.
std::vector<std::filesystem::path> collect_files(const std::vector<std::filesystem::path>& paths);

/// Runs every case of every file under `paths`, reporting in sorted file order.
RunSummary run_paths(const std::vector<std::filesystem::path>& paths, const RunOptions& options);

}  // namespace swarm::chain::statetest
