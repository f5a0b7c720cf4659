#include "chain/rpc/server.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include "tests/chain/rpc/rpc_fixture.hpp"

namespace swarm::chain::rpc::testing {
namespace {

// The one test that opens a socket: an ephemeral loopback port, stopped before the test ends.
TEST_F(RpcChainTest, ServesJsonRpcOverLoopbackHttp) {
    RpcServerOptions options;
    options.max_body_bytes = 4096;
    options.cors_origin = "*";
    RpcServer server(*dispatcher, options);
    ASSERT_TRUE(server.start().has_value());
    ASSERT_NE(server.port(), 0);
    EXPECT_FALSE(server.start().has_value()) << "already running";

    httplib::Client client("127.0.0.1", server.port());
    client.set_connection_timeout(5);
    client.set_read_timeout(5);
    auto res = client.Post("/", R"({"jsonrpc":"2.0","id":1,"method":"eth_blockNumber"})", "application/json");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200);
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
    EXPECT_EQ(res->get_header_value("Access-Control-Allow-Origin"), "*");
    EXPECT_EQ(json::parse(res->body)["result"], "0x3");

    res = client.Post("/", R"([{"jsonrpc":"2.0","id":1,"method":"eth_chainId"},{"jsonrpc":"2.0","id":2,"method":"x"}])",
                      "application/json");
    ASSERT_TRUE(res);
    const json batch = json::parse(res->body);
    ASSERT_EQ(batch.size(), 2u);
    EXPECT_EQ(batch[1]["error"]["code"], -32601);

    res = client.Post("/", R"({"jsonrpc":"2.0","id":1,"method":"eth_chainId"})", "text/plain");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 415);

    res = client.Post("/", std::string(8192, ' '), "application/json");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 413);

    server.stop();
    EXPECT_EQ(server.port(), 0);
    server.stop();  // idempotent
}

TEST_F(RpcChainTest, ABusyPortIsNotSharedWithASecondServer) {
    RpcServer first(*dispatcher, RpcServerOptions{});
    ASSERT_TRUE(first.start().has_value());
    RpcServerOptions same;
    same.port = first.port();
    RpcServer second(*dispatcher, same);
    EXPECT_FALSE(second.start().has_value()) << "port " << same.port << " was bound twice";
    first.stop();
}

}  // namespace
}  // namespace swarm::chain::rpc::testing
