// ethereum/tests GeneralStateTests (Cancun) through the swarm-statetest runner library.
//  - VMTests: every case passes.
//  - All of GeneralStateTests: the failing cases are exactly those in known_failures.txt (a listed case that
//    passes, a listed case that no longer exists, or an unlisted failure fails the test), and at least 98% pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "chain/statetest/statetest.hpp"

namespace {

namespace fs = std::filesystem;
namespace st = swarm::chain::statetest;

const fs::path kStateTests = fs::path(SWARM_FIXTURES_DIR) / "ethereum-tests" / "GeneralStateTests";
const fs::path kKnownFailures = fs::path(SWARM_SOURCE_DIR) / "tests" / "conformance" / "known_failures.txt";

unsigned jobs() {
    return std::clamp(std::thread::hardware_concurrency(), 1u, 4u);
}

/// id -> reason. A line is "<id>\t<reason>" or "<id> # <reason>"; '#' lines and blank lines are comments.
/// nullopt when the file cannot be read (an empty list is a list).
std::optional<std::map<std::string, std::string>> load_known_failures() {
    std::map<std::string, std::string> known;
    std::ifstream in(kKnownFailures);
    if (!in.good()) return std::nullopt;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        size_t sep = line.find('\t');
        size_t reason_at = sep + 1;
        if (sep == std::string::npos) {
            sep = line.find(" # ");
            reason_at = sep + 3;
        }
        if (sep == std::string::npos) {
            known[line] = "";
            continue;
        }
        known[line.substr(0, sep)] = line.substr(reason_at);
    }
    return known;
}

TEST(ConformanceTest, VmTestsAllPass) {
    st::RunOptions options;
    options.relative_to = kStateTests;
    options.jobs = jobs();
    const st::RunSummary s = st::run_paths({kStateTests / "VMTests"}, options);
    for (const auto& f : s.failures) ADD_FAILURE() << f.id() << ": " << f.outcome.detail;
    for (const auto& e : s.load_errors) ADD_FAILURE() << e;
    EXPECT_EQ(s.failed, 0u);
    EXPECT_GE(s.passed, 651u);
}

TEST(ConformanceTest, GeneralStateTestsFailOnlyWhereKnown) {
    const auto loaded = load_known_failures();
    ASSERT_TRUE(loaded.has_value()) << "cannot read " << kKnownFailures;
    const auto& known = *loaded;
    for (const auto& [id, reason] : known) EXPECT_FALSE(reason.empty()) << "no reason given for " << id;

    std::set<std::string> seen;
    std::set<std::string> failing;
    st::RunOptions options;
    options.relative_to = kStateTests;
    options.jobs = jobs();
    options.on_case = [&](const st::CaseReport& r) {
        seen.insert(r.id());
        if (!r.outcome.passed) {
            failing.insert(r.id());
            if (!known.contains(r.id())) ADD_FAILURE() << "unexpected failure " << r.id() << ": " << r.outcome.detail;
        }
    };
    const st::RunSummary s = st::run_paths({kStateTests}, options);
    for (const auto& e : s.load_errors) ADD_FAILURE() << "cannot load: " << e;
    for (const auto& [id, reason] : known) {
        if (!seen.contains(id))
            ADD_FAILURE() << "listed in known_failures.txt but not found: " << id;
        else if (!failing.contains(id))
            ADD_FAILURE() << "listed in known_failures.txt but passes now (remove it): " << id;
    }
    const size_t total = s.passed + s.failed;
    EXPECT_GE(total, 20000u);
    EXPECT_GE(s.passed * 100, total * 98) << s.passed << " of " << total << " pass";
    std::cout << s.passed << " passed, " << s.failed << " failed (" << known.size() << " known)\n";
}

}  // namespace
