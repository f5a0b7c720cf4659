// The state-test runner itself: malformed fixture files are load errors (never crashes), and the verdict
// logic (expected exception, state root, logs hash) reports what differed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "chain/state/state_root.hpp"
#include "chain/statetest/statetest.hpp"
#include "chain/types/log.hpp"

namespace {

namespace fs = std::filesystem;
namespace st = swarm::chain::statetest;

fs::path write_file(const std::string& name, const std::string& text) {
    const fs::path p = fs::path(::testing::TempDir()) / name;
    std::ofstream(p) << text;
    return p;
}

/// A one-case fixture: a value transfer from a funded sender; `post` is spliced in verbatim.
std::string fixture(const std::string& post, const std::string& value = "0x01") {
    return R"({"t": {
      "env": {"currentCoinbase": "0x2adc25665018aa1fe0e6bc666dac8fc2697ff9ba", "currentDifficulty": "0x00",
              "currentGasLimit": "0x05f5e100", "currentNumber": "0x01", "currentTimestamp": "0x03e8",
              "currentBaseFee": "0x0a", "currentRandom": "0x00"},
      "pre": {"0xa94f5374fce5edbc8e2a8697c15331677e6ebf0b":
                {"balance": "0x0de0b6b3a7640000", "code": "0x", "nonce": "0x00", "storage": {}}},
      "transaction": {"data": ["0x"], "gasLimit": ["0x5208"], "gasPrice": "0x0a", "nonce": "0x00",
                      "sender": "0xa94f5374fce5edbc8e2a8697c15331677e6ebf0b",
                      "secretKey": "0x45a915e4d060149eb4365960e6a7a45f334393093061116b197e3240065ff2d8",
                      "to": "0x1000000000000000000000000000000000000000", "value": [")" +
           value + R"("]},
      "post": {"Cancun": [)" +
           post + R"(]}}})";
}

std::string pre_root() {
    swarm::chain::State s;
    s.put_account(*swarm::Address::from_hex("0xa94f5374fce5edbc8e2a8697c15331677e6ebf0b"), 0,
                  *swarm::parse_uint256("0x0de0b6b3a7640000"), {}, {});
    return swarm::chain::state_root(s).hex();
}

const std::string kEmptyLogs = swarm::chain::logs_hash({}).hex();

TEST(StateTestRunnerTest, MalformedFilesAreLoadErrors) {
    const std::string bad[] = {
        "",
        "{",
        "[1, 2]",
        R"({"t": {}})",
        R"({"t": {"post": {"Cancun": [{"indexes": {"data": 0, "gas": 0, "value": 0}}]}}})",
        fixture(R"({"hash": "0xzz", "logs": "0x00", "indexes": {"data": 0, "gas": 0, "value": 0}})"),
        fixture(R"({"hash": "0x00", "logs": "0x00", "indexes": {"data": "x", "gas": 0, "value": 0}})"),
    };
    int i = 0;
    for (const auto& text : bad) {
        const auto file = write_file("bad" + std::to_string(i++) + ".json", text);
        EXPECT_FALSE(st::load_file(file, "Cancun").has_value()) << text;
        const auto summary = st::run_paths({file}, {});
        EXPECT_EQ(summary.failed, 1u) << text;
        EXPECT_EQ(summary.load_errors.size(), 1u) << text;
    }
    EXPECT_FALSE(st::load_file(fs::path(::testing::TempDir()) / "does-not-exist.json", "Cancun").has_value());
}

TEST(StateTestRunnerTest, IndexesOutOfRangeFailTheCase) {
    const auto file = write_file(
        "range.json", fixture(R"({"hash": "0x00", "logs": "0x00", "indexes": {"data": 5, "gas": 0, "value": 0}})"));
    const auto summary = st::run_paths({file}, {});
    ASSERT_EQ(summary.failures.size(), 1u);
    EXPECT_EQ(summary.failures[0].outcome.detail, "case indexes out of range");
}

TEST(StateTestRunnerTest, ExpectedExceptionMustMatch) {
    const std::string idx = R"("indexes": {"data": 0, "gas": 0, "value": 0})";
    // 1 ETH balance cannot pay for value 2 ETH.
    const std::string big = "0x1bc16d674ec80000";
    const auto ok = write_file("exc_ok.json",
                               fixture(R"({"hash": ")" + pre_root() + R"(", "logs": ")" + kEmptyLogs + R"(", )" + idx +
                                           R"(, "expectException": "TransactionException.INTRINSIC_GAS_TOO_LOW|)"
                                           R"(TransactionException.INSUFFICIENT_ACCOUNT_FUNDS"})",
                                       big));
    EXPECT_EQ(st::run_paths({ok}, {}).passed, 1u);

    const auto wrong = write_file(
        "exc_wrong.json", fixture(R"({"hash": ")" + pre_root() + R"(", "logs": ")" + kEmptyLogs + R"(", )" + idx +
                                      R"(, "expectException": "TransactionException.INTRINSIC_GAS_TOO_LOW"})",
                                  big));
    const auto s = st::run_paths({wrong}, {});
    ASSERT_EQ(s.failures.size(), 1u);
    EXPECT_EQ(s.failures[0].outcome.detail, "expected exception INTRINSIC_GAS_TOO_LOW, got INSUFFICIENT_ACCOUNT_FUNDS");

    const auto valid =
        write_file("exc_valid.json", fixture(R"({"hash": "0x00", "logs": "0x00", )" + idx +
                                             R"(, "expectException": "TransactionException.INTRINSIC_GAS_TOO_LOW"})"));
    const auto v = st::run_paths({valid}, {});
    ASSERT_EQ(v.failures.size(), 1u);
    EXPECT_NE(v.failures[0].outcome.detail.find("but the transaction was valid"), std::string::npos);
}

TEST(StateTestRunnerTest, OversizedValueIsAnInvalidTransaction) {
    const auto file = write_file(
        "bigint.json", fixture(R"({"hash": ")" + pre_root() + R"(", "logs": ")" + kEmptyLogs +
                                   R"(", "indexes": {"data": 0, "gas": 0, "value": 0},
                    "expectException": "TransactionException.RLP_INVALID_VALUE"})",
                               "0x:bigint 0x10000000000000000000000000000000000000000000000000000000000000001"));
    EXPECT_EQ(st::run_paths({file}, {}).passed, 1u);
}

TEST(StateTestRunnerTest, ReportsRootMismatchWithBothValues) {
    const auto file = write_file("root.json", fixture(R"({"hash": "0x01", "logs": ")" + kEmptyLogs +
                                                      R"(", "indexes": {"data": 0, "gas": 0, "value": 0}})"));
    st::RunOptions options;
    options.relative_to = ::testing::TempDir();
    const auto s = st::run_paths({file}, options);
    ASSERT_EQ(s.failures.size(), 1u);
    const auto& f = s.failures[0];
    EXPECT_EQ(f.id(), "root.json:t:d0g0v0");
    EXPECT_EQ(
        f.outcome.detail.rfind("state root expected 0x0000000000000000000000000000000000000000000000000000000000000001 "
                               "actual 0x",
                               0),
        0u)
        << f.outcome.detail;
}

TEST(StateTestRunnerTest, CollectsFoldersRecursivelyAndSorted) {
    const fs::path dir = fs::path(::testing::TempDir()) / "collect";
    fs::create_directories(dir / "b");
    std::ofstream(dir / "b" / "y.json") << "{}";
    std::ofstream(dir / "a.json") << "{}";
    std::ofstream(dir / "notes.txt") << "";
    const auto files = st::collect_files({dir});
    ASSERT_EQ(files.size(), 2u);
    EXPECT_EQ(files[0].filename(), "a.json");
    EXPECT_EQ(files[1].filename(), "y.json");
}

}  // namespace
