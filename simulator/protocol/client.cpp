#include "simulator/protocol/client.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

namespace swarm::sim::protocol {

namespace {

// Connects one resolved address, with a bounded wait through a non-blocking connect.
int connect_one(const addrinfo* ai, int timeout_ms) {
    int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC, ai->ai_protocol);
    if (fd < 0) return -1;
    const int flags = ::fcntl(fd, F_GETFL, 0);
    ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
    int rc = ::connect(fd, ai->ai_addr, ai->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
        pollfd p{fd, POLLOUT, 0};
        rc = ::poll(&p, 1, timeout_ms);
        if (rc == 1) {
            int err = 0;
            socklen_t len = sizeof err;
            ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
            rc = err == 0 ? 0 : -1;
        } else {
            rc = -1;
        }
    }
    if (rc != 0) {
        ::close(fd);
        return -1;
    }
    ::fcntl(fd, F_SETFL, flags);
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    return fd;
}

}  // namespace

Result<Client, ProtocolError> Client::connect(const std::string& host, uint16_t port, int timeout_ms) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* res = nullptr;
    const std::string service = std::to_string(port);
    if (::getaddrinfo(host.c_str(), service.c_str(), &hints, &res) != 0) return fail(ProtocolError::kConnectFailed);
    int fd = -1;
    for (const addrinfo* ai = res; ai && fd < 0; ai = ai->ai_next) fd = connect_one(ai, timeout_ms);
    ::freeaddrinfo(res);
    if (fd < 0) return fail(ProtocolError::kConnectFailed);
    return Client(fd);
}

Client::Client(Client&& other) noexcept
    : fd_(other.fd_),
      reader_(std::move(other.reader_)),
      out_(std::move(other.out_)),
      error_text_(std::move(other.error_text_)),
      recv_timeout_ms_(other.recv_timeout_ms_) {
    other.fd_ = -1;
}

Client& Client::operator=(Client&& other) noexcept {
    if (this != &other) {
        close();
        fd_ = other.fd_;
        other.fd_ = -1;
        reader_ = std::move(other.reader_);
        out_ = std::move(other.out_);
        error_text_ = std::move(other.error_text_);
        recv_timeout_ms_ = other.recv_timeout_ms_;
    }
    return *this;
}

Client::~Client() {
    close();
}

void Client::close() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

Result<void, ProtocolError> Client::send_bytes() {
    if (fd_ < 0) return fail(ProtocolError::kConnectionClosed);
    size_t off = 0;
    while (off < out_.size()) {
        const ssize_t n = ::send(fd_, out_.data() + off, out_.size() - off, MSG_NOSIGNAL);
        if (n < 0) {
            if (errno == EINTR) continue;
            error_text_ = std::strerror(errno);
            return fail(errno == EPIPE || errno == ECONNRESET ? ProtocolError::kConnectionClosed
                                                              : ProtocolError::kIoError);
        }
        off += static_cast<size_t>(n);
    }
    out_.clear();
    return {};
}

Result<void, ProtocolError> Client::send(const Message& m) {
    out_.clear();
    append_frame(out_, m);
    return send_bytes();
}

Result<void, ProtocolError> Client::send(const Command& m) {
    out_.clear();
    append_frame(out_, m);
    return send_bytes();
}

Result<Message, ProtocolError> Client::receive(int timeout_ms) {
    uint8_t buf[16384];
    for (;;) {
        auto frame = reader_.next();
        if (!frame) return fail(frame.error());
        if (*frame) {
            auto m = decode(**frame);
            if (m && std::holds_alternative<ErrorNotice>(*m)) error_text_ = std::get<ErrorNotice>(*m).message;
            return m;
        }
        if (fd_ < 0) return fail(ProtocolError::kConnectionClosed);
        // One syscall per wait: the timeout lives in SO_RCVTIMEO (set only when it changes), so a lockstep robot pays
        // a single blocking recv() per frame instead of poll() + recv(). A timeout of 0 is a non-blocking read.
        int flags = 0;
        if (timeout_ms == 0) {
            flags = MSG_DONTWAIT;
        } else if (timeout_ms != recv_timeout_ms_) {
            timeval tv{};
            if (timeout_ms > 0) {
                tv.tv_sec = timeout_ms / 1000;
                tv.tv_usec = (timeout_ms % 1000) * 1000;
            }
            if (::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv) != 0) {
                error_text_ = std::strerror(errno);
                return fail(ProtocolError::kIoError);
            }
            recv_timeout_ms_ = timeout_ms < 0 ? -1 : timeout_ms;
        }
        const ssize_t n = ::recv(fd_, buf, sizeof buf, flags);
        if (n == 0) return fail(ProtocolError::kConnectionClosed);
        if (n < 0) {
            if (errno == EINTR) continue;
            if (errno == EAGAIN || errno == EWOULDBLOCK) return fail(ProtocolError::kTimeout);
            error_text_ = std::strerror(errno);
            return fail(errno == ECONNRESET ? ProtocolError::kConnectionClosed : ProtocolError::kIoError);
        }
        reader_.feed(buf, static_cast<size_t>(n));
    }
}

Result<Welcome, ProtocolError> Client::handshake(Role role, uint32_t id, uint8_t flags, const Credential& credential,
                                                 int timeout_ms) {
    auto first = receive(timeout_ms);
    if (!first) return fail(first.error());
    const auto* challenge = std::get_if<Challenge>(&*first);
    if (!challenge) {
        if (const auto* notice = std::get_if<ErrorNotice>(&*first))
            return fail(notice->code == ErrorCode::kBusy ? ProtocolError::kBusy : ProtocolError::kRejected);
        return fail(ProtocolError::kUnexpectedMessage);
    }
    if (challenge->version != kProtocolVersion) {
        error_text_ = "the simulator speaks protocol version " + std::to_string(challenge->version) + ", this client " +
                      std::to_string(kProtocolVersion);
        return fail(ProtocolError::kUnexpectedMessage);
    }
    Hello h;
    h.role = role;
    h.id = id;
    h.flags = flags;
    attach_proof(h, credential, challenge->nonce);
    if (auto s = send(Message{h}); !s) return fail(s.error());
    auto m = receive(timeout_ms);
    if (!m) return fail(m.error());
    if (auto* w = std::get_if<Welcome>(&*m)) return *w;
    if (const auto* notice = std::get_if<ErrorNotice>(&*m))
        return fail(notice->code == ErrorCode::kBusy ? ProtocolError::kBusy : ProtocolError::kRejected);
    return fail(ProtocolError::kUnexpectedMessage);
}

Result<Joined, JoinError> Client::join(const std::string& host, uint16_t port, Role role, uint32_t id, uint8_t flags,
                                       const Credential& credential, std::chrono::milliseconds patience,
                                       const std::atomic<bool>* stop) {
    using SteadyClock = std::chrono::steady_clock;
    const auto deadline = SteadyClock::now() + patience;
    JoinError last;
    for (;;) {
        auto c = connect(host, port, 2000);
        if (c) {
            auto w = c->handshake(role, id, flags, credential);
            if (w) return Joined{std::move(*c), std::move(*w)};
            last = {w.error(), c->error_text()};
            // An eviction while waiting (the simulator closes pending clients under a flood) looks like a close.
            const bool again = w.error() == ProtocolError::kBusy || w.error() == ProtocolError::kConnectionClosed;
            if (!again) return fail(std::move(last));
        } else {
            last = {c.error(), {}};
        }
        if (SteadyClock::now() >= deadline || (stop && stop->load())) return fail(std::move(last));
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
}

}  // namespace swarm::sim::protocol
