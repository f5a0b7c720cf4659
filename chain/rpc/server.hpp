#pragma once
/// JSON-RPC over HTTP: POST / with a JSON body, answered by a Dispatcher, served by cpp-httplib on its own
/// thread pool. Binds to loopback by default; port 0 picks an ephemeral port (read it with port()).
/// Thread safety: start() and stop() from one owning thread; port() from any thread after start().

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "chain/rpc/dispatcher.hpp"
#include "vm/base/result.hpp"

namespace httplib {
class Server;
}

namespace swarm::chain::rpc {

/// Server settings; every field has a usable default.
struct RpcServerOptions {
    /// Interface to bind. Default loopback only: the RPC has no authentication.
    std::string host = "127.0.0.1";
    /// TCP port; 0 picks an ephemeral one. Default 0.
    uint16_t port = 0;
    /// Larger request bodies get HTTP 413 without being read. Default 5 MiB (as geth).
    size_t max_body_bytes = 5 * 1024 * 1024;
    /// When non-empty, the Access-Control-Allow-Origin value sent with every answer (and OPTIONS preflight
    /// is answered). Default empty: no CORS headers.
    std::string cors_origin;
};

/// An HTTP front end for one Dispatcher.
class RpcServer {
  public:
    /// `dispatcher` must outlive the server.
    explicit RpcServer(const Dispatcher& dispatcher, RpcServerOptions options = {});
    /// Stops the server if it runs.
    ~RpcServer();
    RpcServer(const RpcServer&) = delete;
    RpcServer& operator=(const RpcServer&) = delete;

    /// Binds and starts serving on a background thread. Fails (with the reason) when the address cannot be
    /// bound or the server already runs.
    Result<void> start();
    /// The bound port (0 before start()).
    uint16_t port() const noexcept { return port_; }
    /// Stops accepting, finishes in-flight requests and joins the thread. Idempotent.
    void stop() noexcept;

  private:
    const Dispatcher& dispatcher_;
    RpcServerOptions options_;
    std::unique_ptr<httplib::Server> server_;
    std::thread thread_;
    uint16_t port_ = 0;
};

}  // namespace swarm::chain::rpc
