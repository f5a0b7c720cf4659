#include "chain/rpc/server.hpp"

#include <httplib.h>

#include <chrono>
#include <exception>
#include <thread>

namespace swarm::chain::rpc {

namespace {

void add_cors(httplib::Response& res, const std::string& origin) {
    if (origin.empty()) return;
    res.set_header("Access-Control-Allow-Origin", origin);
    res.set_header("Access-Control-Allow-Methods", "POST, OPTIONS");
    res.set_header("Access-Control-Allow-Headers", "Content-Type");
}

}  // namespace

RpcServer::RpcServer(const Dispatcher& dispatcher, RpcServerOptions options)
    : dispatcher_(dispatcher), options_(std::move(options)) {}

RpcServer::~RpcServer() {
    stop();
}

Result<void> RpcServer::start() {
    if (server_) return fail_msg("rpc server already running");
    try {
        auto server = std::make_unique<httplib::Server>();
        server->set_payload_max_length(options_.max_body_bytes);
        // Headers and body go out in separate writes: without TCP_NODELAY, Nagle plus the client's delayed
        // ACK stall every keep-alive answer by ~40 ms.
        server->set_tcp_nodelay(true);
        // A controller polls its node several times a second over one kept-alive connection; cpp-httplib's default
        // closes it after 5 requests, and the reconnects cost more than the requests.
        server->set_keep_alive_max_count(1000000);
        // cpp-httplib's default sets SO_REUSEPORT, which lets a second process bind a port a running node
        // serves on (and steal half its connections). SO_REUSEADDR alone still allows a quick restart.
        server->set_socket_options([](socket_t sock) {
            int yes = 1;
            setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof yes);
        });
        const std::string cors = options_.cors_origin;
        server->Post("/", [this, cors](const httplib::Request& req, httplib::Response& res) {
            add_cors(res, cors);
            // JSON-RPC over HTTP: the body must be declared as JSON (geth answers 415 otherwise).
            const std::string type = req.get_header_value("Content-Type");
            if (type.rfind("application/json", 0) != 0) {
                res.status = 415;
                res.set_content("invalid content type, only application/json is supported", "text/plain");
                return;
            }
            std::string body = dispatcher_.handle(req.body);
            res.status = 200;
            res.set_content(body, "application/json");
        });
        if (!cors.empty()) {
            server->Options("/", [cors](const httplib::Request&, httplib::Response& res) {
                add_cors(res, cors);
                res.status = 204;
            });
        }
        server->set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
            res.status = 500;
            res.set_content(R"({"jsonrpc":"2.0","id":null,"error":{"code":-32603,"message":"internal error"}})",
                            "application/json");
        });
        int port = options_.port;
        if (options_.port == 0) {
            port = server->bind_to_any_port(options_.host.c_str());
            if (port <= 0) return fail_msg("rpc: cannot bind " + options_.host + ":0");
        } else if (!server->bind_to_port(options_.host.c_str(), options_.port)) {
            return fail_msg("rpc: cannot bind " + options_.host + ":" + std::to_string(options_.port));
        }
        port_ = static_cast<uint16_t>(port);
        server_ = std::move(server);
        httplib::Server* raw = server_.get();
        thread_ = std::thread([raw] { raw->listen_after_bind(); });
        // httplib's stop() is a no-op until the accept loop runs, so a stop() right after start() would leave
        // the thread listening forever: return only once it runs.
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (!raw->is_running() && std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return {};
    } catch (const std::exception& e) {
        return fail_msg(std::string("rpc: ") + e.what());
    }
}

void RpcServer::stop() noexcept {
    if (!server_) return;
    server_->stop();
    if (thread_.joinable()) thread_.join();
    server_.reset();
    port_ = 0;
}

}  // namespace swarm::chain::rpc
