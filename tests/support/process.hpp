#pragma once
/// Helpers for tests and benchmarks that run real binaries: a temporary directory and a child process that is
/// always stopped.
///
/// Process: stdout on a pipe (read line by line, e.g. the `rpc 127.0.0.1:PORT` and `p2p 127.0.0.1:PORT` lines a
/// swarm-node prints once it listens), stderr written to a file. The destructor sends SIGTERM, then SIGKILL after
/// a timeout; the child also gets SIGKILL when the parent dies (PR_SET_PDEATHSIG), so a crashed or aborted test
/// leaves nothing running. Not thread-safe: one Process is used from one thread.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace swarm::test {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A fresh directory under the system temporary directory, named `<prefix>-XXXXXX`, removed with everything in
/// it by the destructor, unless SWARM_KEEP_TEST_DIRS (or SWARM_KEEP_TEST_DIR) is set in the environment, to read
/// the logs after a failure. Throws std::runtime_error when it cannot be created.
class TempDir {
  public:
    explicit TempDir(std::string_view prefix = "swarm-it") {
        std::string tmpl = (fs::temp_directory_path() / (std::string(prefix) + "-XXXXXX")).string();
        if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
        path_ = tmpl;
    }
    ~TempDir() {
        if (std::getenv("SWARM_KEEP_TEST_DIRS") || std::getenv("SWARM_KEEP_TEST_DIR")) return;
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    /// The directory (valid for the object's lifetime).
    const fs::path& path() const { return path_; }

  private:
    fs::path path_;
};

/// How a Process opens its stderr file: truncated (a fresh log) or appended to (a restarted node keeps one log).
enum class StderrMode { kTruncate, kAppend };

/// A child process (see the file comment).
class Process {
  public:
    /// Starts args[0] (a path, not searched in PATH) with `args`. Throws std::runtime_error when pipe or fork
    /// fails; an exec failure shows as exit code 127.
    Process(const std::vector<std::string>& args, const fs::path& stderr_file,
            StderrMode mode = StderrMode::kTruncate)
        : stderr_file_(stderr_file) {
        int fds[2];
        if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
        const pid_t parent = getpid();
        pid_ = fork();
        if (pid_ < 0) throw std::runtime_error("fork failed");
        if (pid_ == 0) {
            prctl(PR_SET_PDEATHSIG, SIGKILL);
            // The parent may have died before prctl: then nobody would stop this child.
            if (getppid() != parent) _exit(127);
            dup2(fds[1], STDOUT_FILENO);
            const int flags = O_WRONLY | O_CREAT | (mode == StderrMode::kAppend ? O_APPEND : O_TRUNC);
            const int err = open(stderr_file.c_str(), flags, 0644);
            if (err >= 0) dup2(err, STDERR_FILENO);
            close(fds[0]);
            close(fds[1]);
            std::vector<char*> argv;
            for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
            argv.push_back(nullptr);
            execv(argv[0], argv.data());
            _exit(127);
        }
        close(fds[1]);
        out_ = fds[0];
    }
    /// Stops the child if it still runs: SIGTERM, SIGKILL after 10 s.
    ~Process() {
        if (pid_ > 0 && !exit_code_) terminate(std::chrono::seconds(10));
        if (out_ >= 0) close(out_);
    }
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    /// The child's process id (for /proc readings; it may have exited).
    pid_t pid() const { return pid_; }

    /// Reads stdout until a line starting with `prefix` appears and returns the rest of that line; nullopt at the
    /// deadline or at the end of the output. An empty prefix returns every line in turn.
    std::optional<std::string> wait_line(const std::string& prefix, Clock::time_point deadline) {
        for (;;) {
            size_t nl;
            while ((nl = buffer_.find('\n')) != std::string::npos) {
                std::string line = buffer_.substr(0, nl);
                buffer_.erase(0, nl + 1);
                if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
            }
            const auto left =
                std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
            if (left <= 0) return std::nullopt;
            pollfd p{out_, POLLIN, 0};
            if (poll(&p, 1, static_cast<int>(left)) <= 0) continue;
            char chunk[512];
            const ssize_t n = read(out_, chunk, sizeof chunk);
            if (n <= 0) return std::nullopt;
            buffer_.append(chunk, static_cast<size_t>(n));
        }
    }

    /// Waits for the child to exit by itself until `deadline`; returns its exit code (-signal when killed by a
    /// signal), or nullopt while it still runs. Sends no signal.
    std::optional<int> wait_exit(Clock::time_point deadline) {
        if (exit_code_) return exit_code_;
        int status = 0;
        for (;;) {
            if (waitpid(pid_, &status, WNOHANG) == pid_) return record(status);
            if (Clock::now() >= deadline) return std::nullopt;
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    }

    /// SIGTERM, wait up to `timeout`, then SIGKILL. Returns the exit code (-signal when killed by a signal, and
    /// -SIGKILL when it had to be killed); the recorded code when it already exited.
    int terminate(std::chrono::milliseconds timeout) {
        if (exit_code_) return *exit_code_;
        ::kill(pid_, SIGTERM);
        if (auto code = wait_exit(Clock::now() + timeout)) return *code;
        ::kill(pid_, SIGKILL);
        int status = 0;
        waitpid(pid_, &status, 0);
        record(status);
        return -SIGKILL;
    }

    /// Sends SIGTERM without waiting (terminate() or wait_exit() reaps).
    void request_stop() {
        if (!exit_code_) ::kill(pid_, SIGTERM);
    }

    /// SIGKILL now (no clean shutdown) and reap. Returns -SIGKILL (or the code it had already exited with).
    int kill_hard() {
        if (exit_code_) return *exit_code_;
        ::kill(pid_, SIGKILL);
        int status = 0;
        waitpid(pid_, &status, 0);
        return record(status);
    }

    /// True while the child has not exited.
    bool running() { return !wait_exit(Clock::now() - std::chrono::seconds(1)).has_value(); }

    /// Everything in the stderr file so far.
    std::string stderr_text() const {
        std::ifstream in(stderr_file_);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }

  private:
    int record(int status) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        return *exit_code_;
    }

    pid_t pid_ = -1;
    int out_ = -1;
    std::string buffer_;
    fs::path stderr_file_;
    std::optional<int> exit_code_;
};

/// Polls `pred` every `step` until it holds (true) or the deadline passes (false); `pred` runs at least once.
template <class F>
bool eventually(F&& pred, Clock::time_point deadline, std::chrono::milliseconds step = std::chrono::milliseconds(100)) {
    for (;;) {
        if (pred()) return true;
        if (Clock::now() >= deadline) return false;
        std::this_thread::sleep_for(step);
    }
}

/// The time point `d` from now.
inline Clock::time_point after(std::chrono::milliseconds d) {
    return Clock::now() + d;
}

}  // namespace swarm::test
