#pragma once
/// How the robot's chain client reaches its node: one JSON-RPC request body in, one response body out. The
/// HTTP implementation talks to swarm-node's `POST /`; tests use an in-memory fake, so no port is opened.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "vm/base/result.hpp"

namespace swarm::robots {

/// A request/response channel to a JSON-RPC endpoint.
class RpcTransport {
  public:
    virtual ~RpcTransport() = default;
    /// Sends one request body and returns the response body. Fails (Error with a message naming the endpoint
    /// and the cause) when the endpoint cannot be reached, times out or answers with a non-200 status; the
    /// caller treats that as "node unavailable" and retries later. Not required to be thread-safe.
    virtual Result<std::string> post(std::string_view body) = 0;
};

/// Where an HTTP endpoint is.
struct HttpEndpoint {
    std::string host;
    uint16_t port = 0;
    std::string path = "/";
};

/// Parses "http://HOST:PORT[/path]" (or "HOST:PORT"). Fails with a message naming the problem.
Result<HttpEndpoint> parse_http_url(std::string_view url);

/// JSON-RPC over HTTP/1.1 with cpp-httplib (keep-alive; a dropped connection is re-opened on the next call, so
/// a restarted node is picked up without anything else to do). Not thread-safe.
class HttpRpcTransport final : public RpcTransport {
  public:
    /// `timeout_ms` bounds connect, read and write of every call.
    HttpRpcTransport(HttpEndpoint endpoint, int timeout_ms = 2000);
    ~HttpRpcTransport() override;
    HttpRpcTransport(const HttpRpcTransport&) = delete;
    HttpRpcTransport& operator=(const HttpRpcTransport&) = delete;

    Result<std::string> post(std::string_view body) override;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::robots
