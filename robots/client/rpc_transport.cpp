#include "robots/client/rpc_transport.hpp"

#include <httplib.h>

#include <charconv>

namespace swarm::robots {

Result<HttpEndpoint> parse_http_url(std::string_view url) {
    std::string_view rest = url;
    if (rest.starts_with("http://")) {
        rest.remove_prefix(7);
    } else if (rest.find("://") != std::string_view::npos) {
        return fail_msg("rpc url '" + std::string(url) + "': only http:// is supported");
    }
    HttpEndpoint ep;
    const size_t slash = rest.find('/');
    if (slash != std::string_view::npos) {
        ep.path = std::string(rest.substr(slash));
        rest = rest.substr(0, slash);
    }
    const size_t colon = rest.rfind(':');
    if (colon == std::string_view::npos || colon == 0 || colon + 1 == rest.size()) {
        return fail_msg("rpc url '" + std::string(url) + "': expected http://HOST:PORT");
    }
    ep.host = std::string(rest.substr(0, colon));
    const std::string_view port = rest.substr(colon + 1);
    unsigned value = 0;
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
    if (ec != std::errc{} || end != port.data() + port.size() || value == 0 || value > 65535) {
        return fail_msg("rpc url '" + std::string(url) + "': bad port '" + std::string(port) + "'");
    }
    ep.port = static_cast<uint16_t>(value);
    return ep;
}

struct HttpRpcTransport::Impl {
    HttpEndpoint endpoint;
    httplib::Client client;
    Impl(HttpEndpoint ep, int timeout_ms) : endpoint(std::move(ep)), client(endpoint.host, endpoint.port) {
        const time_t sec = timeout_ms / 1000;
        const time_t usec = static_cast<time_t>(timeout_ms % 1000) * 1000;
        client.set_connection_timeout(sec, usec);
        client.set_read_timeout(sec, usec);
        client.set_write_timeout(sec, usec);
        client.set_keep_alive(true);
        // Small request/response pairs on a kept-alive connection: without TCP_NODELAY Nagle's algorithm and
        // delayed ACKs hold each call for ~40 ms.
        client.set_tcp_nodelay(true);
    }
};

HttpRpcTransport::HttpRpcTransport(HttpEndpoint endpoint, int timeout_ms)
    : impl_(std::make_unique<Impl>(std::move(endpoint), timeout_ms)) {}

HttpRpcTransport::~HttpRpcTransport() = default;

Result<std::string> HttpRpcTransport::post(std::string_view body) {
    const std::string where = "http://" + impl_->endpoint.host + ":" + std::to_string(impl_->endpoint.port);
    try {
        auto res = impl_->client.Post(impl_->endpoint.path, std::string(body), "application/json");
        if (!res) return fail_msg(where + ": " + httplib::to_string(res.error()));
        if (res->status != 200) return fail_msg(where + ": HTTP status " + std::to_string(res->status));
        return std::move(res->body);
    } catch (const std::exception& e) {
        return fail_msg(where + ": " + e.what());
    }
}

}  // namespace swarm::robots
