#include "chain/launcher/rpc_client.hpp"

#include <httplib.h>

namespace swarm::chain::launcher {

using nlohmann::json;

RpcClient::RpcClient(std::string host, uint16_t port, int timeout_ms)
    : http_(std::make_unique<httplib::Client>(host, port)) {
    http_->set_connection_timeout(0, timeout_ms * 1000);
    http_->set_read_timeout(timeout_ms / 1000, (timeout_ms % 1000) * 1000);
    http_->set_write_timeout(timeout_ms / 1000, (timeout_ms % 1000) * 1000);
    http_->set_keep_alive(true);
    // Without TCP_NODELAY, Nagle plus the server's delayed ACK stalls every request by ~40 ms.
    http_->set_tcp_nodelay(true);
}

RpcClient::~RpcClient() = default;
RpcClient::RpcClient(RpcClient&&) noexcept = default;
RpcClient& RpcClient::operator=(RpcClient&&) noexcept = default;

Result<json> RpcClient::call(const std::string& method, const json& params) {
    const json request = {{"jsonrpc", "2.0"}, {"id", next_id_++}, {"method", method}, {"params", params}};
    auto res = http_->Post("/", request.dump(), "application/json");
    if (!res) return fail_msg(method + ": " + httplib::to_string(res.error()));
    if (res->status != 200) return fail_msg(method + ": HTTP " + std::to_string(res->status));
    try {
        const json reply = json::parse(res->body);
        if (reply.contains("error")) {
            const json& e = reply["error"];
            return fail_msg(method + ": error " + e.value("code", json(0)).dump() + ": " +
                            e.value("message", std::string("?")));
        }
        if (!reply.contains("result")) return fail_msg(method + ": reply without result");
        return reply["result"];
    } catch (const std::exception& e) {
        return fail_msg(method + ": bad reply: " + e.what());
    }
}

Result<uint256> parse_quantity(const json& v) {
    if (!v.is_string()) return fail_msg("expected a hex quantity, got " + v.dump());
    auto q = parse_uint256(v.get<std::string>());
    if (!q) return fail_msg("bad quantity " + v.dump());
    return *q;
}

Result<uint64_t> RpcClient::block_number() {
    auto r = call("eth_blockNumber");
    if (!r) return fail(r.error());
    auto q = parse_quantity(*r);
    if (!q) return fail(q.error());
    return q->low64();
}

Result<bytes> RpcClient::eth_call(const Address& to, const bytes& data) {
    auto r = call("eth_call", json::array({json{{"to", to.hex()}, {"data", to_hex_0x(data)}}, "latest"}));
    if (!r) return fail(r.error());
    if (!r->is_string()) return fail_msg("eth_call: result is not a hex string");
    auto b = from_hex(r->get<std::string>());
    if (!b) return fail_msg("eth_call: bad hex result");
    return *b;
}

}  // namespace swarm::chain::launcher
