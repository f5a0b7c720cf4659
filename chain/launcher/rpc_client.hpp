#pragma once
/// A minimal JSON-RPC 2.0 client over HTTP for the launcher's progress line and checks (eth_blockNumber,
/// eth_call, eth_getLogs, ...). Blocking, loopback. Not thread-safe; one client per thread.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace httplib {
class Client;
}

namespace swarm::chain::launcher {

class RpcClient {
  public:
    /// A client for http://host:port/. Nothing is connected until the first call.
    RpcClient(std::string host, uint16_t port, int timeout_ms = 3000);
    ~RpcClient();
    RpcClient(RpcClient&&) noexcept;
    RpcClient& operator=(RpcClient&&) noexcept;

    /// Calls `method` with `params` (an array); returns the "result" member. Fails with the transport error, the
    /// HTTP status, or the JSON-RPC error's code and message.
    Result<nlohmann::json> call(const std::string& method, const nlohmann::json& params = nlohmann::json::array());

    /// eth_blockNumber as an integer.
    Result<uint64_t> block_number();
    /// eth_call of `data` to `to` at "latest"; the returned bytes.
    Result<bytes> eth_call(const Address& to, const bytes& data);

  private:
    std::unique_ptr<httplib::Client> http_;
    uint64_t next_id_ = 1;
};

/// Parses a JSON-RPC quantity ("0x1a") into a uint256; fails for anything else.
Result<uint256> parse_quantity(const nlohmann::json& v);

}  // namespace swarm::chain::launcher
