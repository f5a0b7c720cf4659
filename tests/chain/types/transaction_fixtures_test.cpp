// ethereum/tests TransactionTests with the Cancun expectations: a valid transaction decodes, passes the
// stateless checks, recovers the expected sender and hashes to the expected hash; an invalid one is rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "chain/types/transaction.hpp"

namespace {

namespace fs = std::filesystem;
using namespace swarm;
using namespace swarm::chain;

const fs::path kDir = fs::path(SWARM_FIXTURES_DIR) / "ethereum-tests" / "TransactionTests";

std::vector<fs::path> fixture_files() {
    std::vector<fs::path> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(kDir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
        if (it->is_regular_file() && it->path().extension() == ".json") files.push_back(it->path());
    std::sort(files.begin(), files.end());
    return files;
}

/// The expectation for Cancun. Files filled before Cancun existed (all of them malformed-RLP cases) carry only
/// older forks; their verdict does not depend on the fork, so the newest one stands in.
const nlohmann::json* expectation(const nlohmann::json& result) {
    for (const char* fork : {"Cancun", "Shanghai", "Paris", "London", "Berlin", "Istanbul"}) {
        if (auto it = result.find(fork); it != result.end()) return &*it;
    }
    return nullptr;
}

/// Decodes, checks and recovers; returns the sender or a description of the first failure.
Result<Address> process(bytes_view encoded) {
    auto tx = decode_transaction(encoded);
    if (!tx) return fail_msg(std::string(to_string(tx.error())));
    if (auto c = check_transaction(*tx, 1); !c) return fail_msg(std::string(to_string(c.error())));
    auto sender = recover_sender(*tx);
    if (!sender) return fail_msg(std::string(to_string(sender.error())));
    return *sender;
}

TEST(TransactionFixturesTest, CancunExpectationsHold) {
    const auto files = fixture_files();
    ASSERT_GE(files.size(), 200u) << "TransactionTests not found under " << kDir;
    size_t valid = 0, invalid = 0;
    for (const auto& file : files) {
        std::ifstream in(file);
        std::stringstream ss;
        ss << in.rdbuf();
        const auto doc = nlohmann::json::parse(ss.str());
        for (const auto& [name, t] : doc.items()) {
            SCOPED_TRACE(file.filename().string() + " " + name);
            const nlohmann::json* expect = expectation(t.at("result"));
            ASSERT_NE(expect, nullptr);
            const auto raw = from_hex(t.at("txbytes").get<std::string>());
            if (expect->contains("exception")) {
                ++invalid;
                if (!raw) continue;  // not even hex: nothing to decode
                const auto r = process(*raw);
                EXPECT_FALSE(r.has_value())
                    << "accepted a transaction expected to fail with " << expect->at("exception").get<std::string>();
                continue;
            }
            ++valid;
            ASSERT_TRUE(raw.has_value());
            const auto r = process(*raw);
            ASSERT_TRUE(r.has_value()) << r.error().message;
            EXPECT_EQ(r->hex(), expect->at("sender").get<std::string>());
            const auto tx = decode_transaction(*raw);
            EXPECT_EQ(transaction_hash(*tx).hex(), expect->at("hash").get<std::string>());
            EXPECT_EQ(encode_transaction(*tx), *raw) << "re-encoding is not canonical";
            if (expect->contains("intrinsicGas")) {
                EXPECT_EQ(to_hex_quantity(uint256{intrinsic_gas(*tx)}),
                          to_hex_quantity(*parse_uint256(expect->at("intrinsicGas").get<std::string>())));
            }
        }
    }
    EXPECT_GE(valid, 40u);
    EXPECT_GE(invalid, 150u);
}

}  // namespace
