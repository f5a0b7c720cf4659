#pragma once
// Starts the real swarm-sim binary for integration tests and always stops it: the destructor kills and reaps a
// process that is still running.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace swarm::sim::testing_support {

class SimProcess {
  public:
    /// Spawns `binary args...` with stdout on a pipe and stderr into `stderr_path`. Returns nullopt if spawning fails.
    static std::optional<SimProcess> start(const std::string& binary, const std::vector<std::string>& args,
                                           const std::string& stderr_path) {
        int out[2];
        if (::pipe2(out, O_CLOEXEC) != 0) return std::nullopt;
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_adddup2(&fa, out[1], 1);
        posix_spawn_file_actions_addopen(&fa, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        std::vector<std::string> all{binary};
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        pid_t pid = -1;
        const int rc = posix_spawn(&pid, binary.c_str(), &fa, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&fa);
        ::close(out[1]);
        if (rc != 0) {
            ::close(out[0]);
            return std::nullopt;
        }
        return SimProcess(pid, out[0], stderr_path);
    }

    SimProcess(SimProcess&& o) noexcept
        : pid_(o.pid_), out_fd_(o.out_fd_), stderr_path_(o.stderr_path_), buf_(std::move(o.buf_)) {
        o.pid_ = -1;
        o.out_fd_ = -1;
    }
    SimProcess(const SimProcess&) = delete;
    SimProcess& operator=(const SimProcess&) = delete;
    SimProcess& operator=(SimProcess&&) = delete;

    ~SimProcess() {
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            int status = 0;
            ::waitpid(pid_, &status, 0);
        }
        if (out_fd_ >= 0) ::close(out_fd_);
    }

    /// The next stdout line (without the newline), or nullopt on timeout / end of output.
    std::optional<std::string> read_line(int timeout_ms) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
        for (;;) {
            if (auto nl = buf_.find('\n'); nl != std::string::npos) {
                std::string line = buf_.substr(0, nl);
                buf_.erase(0, nl + 1);
                return line;
            }
            const auto left =
                std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
            if (left.count() <= 0) return std::nullopt;
            pollfd p{out_fd_, POLLIN, 0};
            if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return std::nullopt;
            char tmp[4096];
            const ssize_t n = ::read(out_fd_, tmp, sizeof tmp);
            if (n <= 0) return std::nullopt;
            buf_.append(tmp, static_cast<size_t>(n));
        }
    }

    /// The port from the first line "listening HOST:PORT"; 0 when the line is missing or malformed.
    uint16_t read_port(int timeout_ms = 10000) {
        auto line = read_line(timeout_ms);
        if (!line || line->rfind("listening ", 0) != 0) return 0;
        const auto colon = line->rfind(':');
        return static_cast<uint16_t>(std::stoi(line->substr(colon + 1)));
    }

    void signal(int sig) {
        if (pid_ > 0) ::kill(pid_, sig);
    }

    /// The exit code once the process exits (-1 for death by a signal), or nullopt if it runs past the timeout.
    std::optional<int> wait(int timeout_ms) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
        while (pid_ > 0) {
            int status = 0;
            const pid_t r = ::waitpid(pid_, &status, WNOHANG);
            if (r == pid_) {
                pid_ = -1;
                return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
            }
            if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        return std::nullopt;
    }

    /// What the process wrote to stderr so far.
    std::string stderr_text() const {
        std::ifstream in(stderr_path_);
        std::ostringstream s;
        s << in.rdbuf();
        return s.str();
    }

  private:
    SimProcess(pid_t pid, int out_fd, std::string stderr_path)
        : pid_(pid), out_fd_(out_fd), stderr_path_(std::move(stderr_path)) {}

    pid_t pid_;
    int out_fd_;
    std::string stderr_path_;
    std::string buf_;
};

}  // namespace swarm::sim::testing_support
