#pragma once
/// A raw gossip peer for tests: a blocking loopback TCP client that speaks the frame format of
/// chain/p2p/messages.hpp byte for byte, so a test can send well-formed and malformed frames alike.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <random>
#include <stdexcept>

#include "chain/p2p/messages.hpp"
#include "tests/support/process.hpp"

namespace swarm::test {

class RawPeer {
  public:
    explicit RawPeer(uint16_t port) {
        fd_ = socket(AF_INET, SOCK_STREAM, 0);
        if (fd_ < 0) throw std::runtime_error("socket failed");
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(port);
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect failed");
        int one = 1;
        setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        sockaddr_in local{};
        socklen_t len = sizeof local;
        getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &len);
        local_port_ = ntohs(local.sin_port);
    }
    ~RawPeer() {
        if (fd_ >= 0) close(fd_);
    }
    RawPeer(const RawPeer&) = delete;
    RawPeer& operator=(const RawPeer&) = delete;

    /// Our side's port: the node logs the peer as 127.0.0.1:<local_port>.
    uint16_t local_port() const { return local_port_; }
    std::string remote_name() const { return "127.0.0.1:" + std::to_string(local_port_); }

    /// Writes raw bytes (false when the connection is gone).
    bool send_raw(bytes_view data) {
        size_t done = 0;
        while (done < data.size()) {
            ssize_t n = ::send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
            if (n <= 0) return false;
            done += static_cast<size_t>(n);
        }
        return true;
    }
    bool send(const chain::p2p::Message& m) { return send_raw(chain::p2p::encode_frame(m)); }

    /// The next message, nullopt on close, timeout or an undecodable frame.
    std::optional<chain::p2p::Message> receive(Clock::time_point deadline) {
        uint8_t header[4];
        if (!read_exact(header, 4, deadline)) return std::nullopt;
        auto len = chain::p2p::parse_frame_length(bytes_view(header, 4), chain::p2p::kDefaultMaxFrameBytes);
        if (!len) return std::nullopt;
        bytes body(*len, 0);
        if (!read_exact(body.data(), body.size(), deadline)) return std::nullopt;
        auto m = chain::p2p::decode_body(body);
        if (!m) return std::nullopt;
        return *m;
    }

    /// Receives until a message of type T arrives (skipping others); nullopt on close or deadline.
    template <class T>
    std::optional<T> receive_a(Clock::time_point deadline) {
        for (;;) {
            auto m = receive(deadline);
            if (!m) return std::nullopt;
            if (auto* t = std::get_if<T>(&*m)) return *t;
        }
    }

    /// True when the node closed the connection before the deadline (reading and discarding what it sends).
    bool closed_by_peer(Clock::time_point deadline) {
        uint8_t buf[4096];
        for (;;) {
            int left = static_cast<int>(
                std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count());
            if (left <= 0) return false;
            pollfd p{fd_, POLLIN, 0};
            if (poll(&p, 1, left) <= 0) continue;
            ssize_t n = recv(fd_, buf, sizeof buf, 0);
            if (n <= 0) return true;
        }
    }

    /// Answers the node's Hello with ours (its chain id and genesis unless overridden, a fresh node id).
    /// Returns the node's Hello, nullopt when it did not send one.
    std::optional<chain::p2p::Hello> handshake(Clock::time_point deadline, std::optional<Hash> genesis = std::nullopt) {
        auto theirs = receive_a<chain::p2p::Hello>(deadline);
        if (!theirs) return std::nullopt;
        chain::p2p::Hello ours = *theirs;
        ours.head_number = 0;
        ours.head_hash = theirs->genesis_hash;
        ours.total_difficulty = uint256{1};
        std::random_device rd;
        for (auto& b : ours.node_id.bytes) b = static_cast<uint8_t>(rd());
        ours.listen_port = 0;
        if (genesis) ours.genesis_hash = *genesis;
        if (!send(ours)) return std::nullopt;
        return theirs;
    }

  private:
    bool read_exact(uint8_t* out, size_t n, Clock::time_point deadline) {
        size_t done = 0;
        while (done < n) {
            int left = static_cast<int>(
                std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count());
            if (left <= 0) return false;
            pollfd p{fd_, POLLIN, 0};
            if (poll(&p, 1, left) <= 0) continue;
            ssize_t r = recv(fd_, out + done, n - done, 0);
            if (r <= 0) return false;
            done += static_cast<size_t>(r);
        }
        return true;
    }

    int fd_ = -1;
    uint16_t local_port_ = 0;
};

}  // namespace swarm::test
