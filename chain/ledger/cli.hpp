#pragma once
/// The `ledger` command line (chain/ledger/README.md): flags, commands, output formats and exit codes.
/// main.cpp only calls run_ledger. Exceptions (CLI11, JSON) are caught inside.

#include <iosfwd>

namespace swarm::chain::ledger {

/// Exit codes (README "Exit codes").
inline constexpr int kExitOk = 0;
/// verify/replay found a divergence; diff found chains that part.
inline constexpr int kExitAuditFailed = 1;
/// Bad flags or arguments.
inline constexpr int kExitUsage = 2;
/// The block, transaction or receipt asked for does not exist.
inline constexpr int kExitNotFound = 3;
/// The source cannot be read (no datadir, RPC unreachable, genesis missing or not matching, ...).
inline constexpr int kExitSource = 4;

/// Runs the ledger with these arguments, printing results on `out` and messages and progress on `err`.
/// Returns the exit code.
int run_ledger(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace swarm::chain::ledger
