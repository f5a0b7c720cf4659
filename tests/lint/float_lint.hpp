#pragma once
// A scanner for floating point in on-chain code (DESIGN.md: "no floating point in anything that runs on chain";
// BRIEF rule 7). It tokenises C++ well enough for the purpose: comments, string and character literals
// (including raw strings) are skipped; it reports the floating-point type names, floating-point literals,
// floating-point headers and std:: maths functions that are left.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::test::lint {

/// One use of floating point: the 1-based line and what was found there.
struct Finding {
    size_t line = 0;
    std::string what;
};

/// All floating-point uses in the C++ source `text`, in order.
std::vector<Finding> find_floating_point(std::string_view text);

/// True for a path the scan skips because only tests build it: a component named test, tests or testing,
/// or a file named *_test.*, *_tests.* or test_*.
bool is_test_only(const std::filesystem::path& relative);

/// A finding with the file it is in.
struct FileFinding {
    std::string file;
    Finding finding;
};

/// Scans every C++ source (.hpp .cpp .h .cc .cxx .hh .ipp .inl .tpp) under root/dir for each dir, skipping
/// test-only paths. `scanned` receives the relative paths of the files read.
std::vector<FileFinding> scan_tree(const std::filesystem::path& root, const std::vector<std::string>& dirs,
                                   std::vector<std::string>* scanned);

}  // namespace swarm::test::lint
