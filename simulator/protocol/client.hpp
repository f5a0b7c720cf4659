#pragma once
/// A small blocking client for the swarm-sim protocol over loopback TCP (POSIX sockets, TCP_NODELAY). Robot
/// controllers, node clock feeds and the launcher use it; see PROTOCOL.md for the message flow of each role.
///
/// Not thread-safe: one thread per Client (or external locking). Movable, not copyable; the destructor closes the
/// socket.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "simulator/protocol/auth.hpp"
#include "simulator/protocol/codec.hpp"
#include "simulator/protocol/messages.hpp"

namespace swarm::sim::protocol {

class Client;
struct Joined;

/// Why Client::join gave up: the last error and its text (the simulator's ErrorNotice or the socket error).
struct JoinError {
    ProtocolError code = ProtocolError::kConnectFailed;
    std::string text;
};

class Client {
  public:
    /// Connects to host:port (a numeric address or a name getaddrinfo resolves; loopback in practice). Fails with
    /// kConnectFailed when nobody listens. `timeout_ms` bounds the connect (< 0: no bound).
    static Result<Client, ProtocolError> connect(const std::string& host, uint16_t port, int timeout_ms = 5000);

    Client(Client&& other) noexcept;
    Client& operator=(Client&& other) noexcept;
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;
    ~Client();

    /// Waits for the simulator's Challenge, sends Hello{role, flags, id} with the proof of `credential` for the
    /// Challenge's nonce (auth.hpp) and waits for the Welcome; `timeout_ms` bounds each of the two waits. Fails with
    /// kBusy when the simulator answers ErrorNotice kBusy (no room now: try again on a new connection), kRejected
    /// (error_text() holds the simulator's reason) for any other ErrorNotice, kUnexpectedMessage on anything else
    /// (a simulator speaking another protocol version), or a socket/decoding error.
    Result<Welcome, ProtocolError> handshake(Role role, uint32_t id, uint8_t flags = 0,
                                             const Credential& credential = {}, int timeout_ms = 10000);

    /// Connects to host:port and handshakes, trying again every 100 ms while nobody listens yet (kConnectFailed) or
    /// the simulator is busy (kBusy), until `patience` has passed or `*stop` (when given) becomes true. Returns
    /// the connected client and its Welcome; fails at once on a refusal (kRejected: bad id, bad proof, ...) or a
    /// protocol error, else with the last error when time is up.
    static Result<Joined, JoinError> join(const std::string& host, uint16_t port, Role role, uint32_t id, uint8_t flags,
                                          const Credential& credential, std::chrono::milliseconds patience,
                                          const std::atomic<bool>* stop = nullptr);

    /// Sends one message (blocking until the kernel took all of it). Fails with kIoError or kConnectionClosed.
    Result<void, ProtocolError> send(const Message& m);
    /// Fast path for the per-tick answer.
    Result<void, ProtocolError> send(const Command& m);

    /// Receives the next message, waiting at most `timeout_ms` (< 0: forever; 0: only what has arrived; the bound
    /// applies to each wait for more bytes, so a message trickling in may take longer). Fails with kTimeout,
    /// kConnectionClosed (orderly close by the simulator), kIoError or a decoding error; after a decoding error the
    /// connection is unusable. An ErrorNotice is returned as a message like any other (its text is also kept in
    /// error_text()).
    Result<Message, ProtocolError> receive(int timeout_ms = -1);

    /// The last ErrorNotice text or socket error description; empty when none.
    const std::string& error_text() const noexcept { return error_text_; }

    /// The socket descriptor (for poll()); -1 when closed.
    int fd() const noexcept { return fd_; }

    /// Half-closes nothing: closes the socket now. Idempotent.
    void close() noexcept;

  private:
    explicit Client(int fd) noexcept : fd_(fd) {}
    Result<void, ProtocolError> send_bytes();

    int fd_ = -1;
    FrameReader reader_;
    bytes out_;
    std::string error_text_;
    int recv_timeout_ms_ = -1;  // the SO_RCVTIMEO currently set; -1: none (block)
};

/// A client that completed its handshake, and the simulator's Welcome.
struct Joined {
    Client client;
    Welcome welcome;
};

}  // namespace swarm::sim::protocol
