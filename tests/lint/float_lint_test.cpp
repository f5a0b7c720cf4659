// No floating point where a node executes on chain (DESIGN.md, layers: vm/ is "pure: no floating point in
// anything that runs on chain"; contracts/ runs inside it). The scan covers vm/ and contracts/ outside
// test-only code; robots/ and simulator/ are off chain and not scanned.

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "tests/lint/float_lint.hpp"

using swarm::test::lint::find_floating_point;
using swarm::test::lint::is_test_only;
using swarm::test::lint::scan_tree;

namespace {

std::vector<std::string> whats(std::string_view text) {
    std::vector<std::string> out;
    for (const auto& f : find_floating_point(text)) out.push_back(f.what);
    return out;
}

}  // namespace

TEST(FloatLintTest, FindsTypesLiteralsHeadersAndStdMaths) {
    using V = std::vector<std::string>;
    EXPECT_EQ(whats("double x;"), V{"double"});
    EXPECT_EQ(whats("long double y;"), V{"double"});
    EXPECT_EQ(whats("float z;"), V{"float"});
    EXPECT_EQ(whats("auto a = 1.5;"), V{"literal 1.5"});
    EXPECT_EQ(whats("auto a = 1.;"), V{"literal 1."});
    EXPECT_EQ(whats("auto a = .5f;"), V{"literal .5f"});
    EXPECT_EQ(whats("auto a = 1e9;"), V{"literal 1e9"});
    EXPECT_EQ(whats("auto a = 2E-3L;"), V{"literal 2E-3L"});
    EXPECT_EQ(whats("auto a = 0x1p-3;"), V{"literal 0x1p-3"});
    EXPECT_EQ(whats("auto a = 0x1.8p1;"), V{"literal 0x1.8p1"});
    EXPECT_EQ(whats("auto a = 1'000.25;"), V{"literal 1'000.25"});
    EXPECT_EQ(whats("#include <cmath>\n"), V{"#include <cmath>"});
    EXPECT_EQ(whats("  #  include <math.h>\n"), V{"#include <math.h>"});
    EXPECT_EQ(whats("#include <cfloat>\n"), V{"#include <cfloat>"});
    EXPECT_EQ(whats("auto r = std::sqrt(9);"), V{"std::sqrt"});
    EXPECT_EQ(whats("auto r = std :: pow(2, 3);"), V{"std::pow"});
    EXPECT_EQ(whats("std::chrono::duration<double> d;"), V{"double"});
    EXPECT_EQ(whats("__float128 q;"), V{"__float128"});
    EXPECT_EQ(whats("auto v = std::stod(s);"), V{"stod"});
}

TEST(FloatLintTest, IgnoresCommentsStringsAndIntegers) {
    EXPECT_TRUE(whats("// a double in a comment 1.5\nint x;").empty());
    EXPECT_TRUE(whats("/* float\n double 2.5 */ int y;").empty());
    EXPECT_TRUE(whats("const char* s = \"double 1.5 \\\" float\";").empty());
    EXPECT_TRUE(whats("auto s = R\"x(float \"1.5\" double)x\";").empty());
    EXPECT_TRUE(whats("auto s = u8R\"(3.25)\";").empty());
    EXPECT_TRUE(whats("char c = '.'; char d = '1';").empty());
    EXPECT_TRUE(whats("auto a = 1'000'000; auto b = 0x1e5; auto c = 0b1010; auto d = 10ull;").empty());
    EXPECT_TRUE(whats("auto t = std::get<0>(p).first + v[1].size();").empty());
    EXPECT_TRUE(whats("int double_count = 0; bool is_float_ok; void sqrt(Fixed48);").empty());
    EXPECT_TRUE(whats("auto e = swarm::vm::exp(x); auto r = vm::sqrt(y);").empty());
    EXPECT_TRUE(whats("#include \"vm/fixed/exp.hpp\"\n#include <cstdint>\n").empty());
    EXPECT_TRUE(whats("auto d = 10_sec;").empty());
}

TEST(FloatLintTest, ReportsLineNumbers) {
    const auto f = find_floating_point("int a;\n/* two\nlines */\nconst char* s = R\"(x\ny)\";\ndouble z;\n");
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].line, 6u);
    EXPECT_EQ(f[0].what, "double");
}

TEST(FloatLintTest, TestOnlyPathsAreSkipped) {
    EXPECT_TRUE(is_test_only("vm/evm/tests/helpers.hpp"));
    EXPECT_TRUE(is_test_only("contracts/token/token_test.cpp"));
    EXPECT_TRUE(is_test_only("vm/abi/test_vectors.hpp"));
    EXPECT_FALSE(is_test_only("vm/fixed/exp.hpp"));
    EXPECT_FALSE(is_test_only("contracts/task_tree/contest.cpp"));
}

TEST(FloatLintTest, OnChainCodeHasNoFloatingPoint) {
    std::vector<std::string> scanned;
    const auto findings = scan_tree(SWARM_SOURCE_DIR, {"vm", "contracts"}, &scanned);
    // The scan must have read the tree (a wrong root would pass vacuously).
    ASSERT_GE(scanned.size(), 5u);
    EXPECT_NE(std::find(scanned.begin(), scanned.end(), "vm/base/uint256.hpp"), scanned.end());
    EXPECT_NE(std::find(scanned.begin(), scanned.end(), "vm/fixed/exp.hpp"), scanned.end());
    std::ostringstream report;
    for (const auto& f : findings) report << f.file << ":" << f.finding.line << ": " << f.finding.what << "\n";
    EXPECT_TRUE(findings.empty()) << "floating point in on-chain code (" << findings.size() << " uses):\n"
                                  << report.str();
}
