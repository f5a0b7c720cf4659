// The node's parsing helpers: peer lists, key files, log levels. No ports, no sleeping.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "chain/node/node.hpp"
#include "vm/base/bytes.hpp"

namespace swarm::chain::node {
namespace {

namespace fs = std::filesystem;

fs::path write_temp(const std::string& name, const std::string& text) {
    fs::path p = fs::temp_directory_path() / ("swarm-node-test-" + std::to_string(::getpid()) + "-" + name);
    std::ofstream(p) << text;
    return p;
}

TEST(ParsePeersTest, ParsesAListAndSkipsEmptyEntries) {
    auto peers = parse_peers("127.0.0.1:30303, 10.0.0.2:1,");
    ASSERT_TRUE(peers);
    ASSERT_EQ(peers->size(), 2u);
    EXPECT_EQ((*peers)[0].host, "127.0.0.1");
    EXPECT_EQ((*peers)[0].port, 30303);
    EXPECT_EQ((*peers)[1].host, "10.0.0.2");
    EXPECT_EQ((*peers)[1].port, 1);
    EXPECT_TRUE(parse_peers("")->empty());
}

TEST(ParsePeersTest, RejectsBadEntries) {
    EXPECT_FALSE(parse_peers("localhost"));
    EXPECT_FALSE(parse_peers("127.0.0.1:"));
    EXPECT_FALSE(parse_peers("127.0.0.1:0"));
    EXPECT_FALSE(parse_peers("127.0.0.1:65536"));
    EXPECT_FALSE(parse_peers("127.0.0.1:12x"));
}

TEST(LoadKeyFileTest, ReadsJsonAndBareHex) {
    const std::string hex = to_hex(bytes(32, 0x11));
    const Address expected = PrivateKey::from_bytes(bytes(32, 0x11))->address();
    fs::path json = write_temp("json", "{\"privateKey\": \"0x" + hex + "\"}\n");
    fs::path bare = write_temp("bare", "  " + hex + "\n");
    auto a = load_key_file(json.string());
    auto b = load_key_file(bare.string());
    fs::remove(json);
    fs::remove(bare);
    ASSERT_TRUE(a) << a.error().message;
    ASSERT_TRUE(b) << b.error().message;
    EXPECT_EQ(a->address(), expected);
    EXPECT_EQ(b->address(), expected);
}

TEST(LoadKeyFileTest, RejectsBadFiles) {
    EXPECT_FALSE(load_key_file("/nonexistent/swarm-key"));
    fs::path short_key = write_temp("short", "0x1234\n");
    fs::path zero_key = write_temp("zero", to_hex(bytes(32, 0)));
    fs::path bad_json = write_temp("badjson", "{\"key\": 1}");
    fs::path not_hex = write_temp("nothex", std::string(64, 'z'));
    EXPECT_FALSE(load_key_file(short_key.string()));
    EXPECT_FALSE(load_key_file(zero_key.string()));
    EXPECT_FALSE(load_key_file(bad_json.string()));
    EXPECT_FALSE(load_key_file(not_hex.string()));
    for (const auto& p : {short_key, zero_key, bad_json, not_hex}) fs::remove(p);
}

TEST(ParseLogLevelTest, KnowsTheFourLevels) {
    EXPECT_EQ(parse_log_level("debug"), LogLevel::kDebug);
    EXPECT_EQ(parse_log_level("info"), LogLevel::kInfo);
    EXPECT_EQ(parse_log_level("warn"), LogLevel::kWarn);
    EXPECT_EQ(parse_log_level("error"), LogLevel::kError);
    EXPECT_FALSE(parse_log_level("verbose"));
}

}  // namespace
}  // namespace swarm::chain::node
