#pragma once
/// Test helpers for multi-process tests: a temporary directory and a child process that is always stopped.
///
/// Process: stdout on a pipe (read line by line), stderr appended to a log file. The destructor sends SIGTERM,
/// then SIGKILL after a timeout; the child also gets SIGKILL when the test process dies (PR_SET_PDEATHSIG), so
/// a crashed or aborted test leaves nothing running.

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
#include <thread>
#include <vector>

namespace swarm::test {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A temporary directory removed with everything in it (kept when SWARM_KEEP_TEST_DIRS is set).
class TempDir {
  public:
    TempDir() {
        std::string tmpl = (fs::temp_directory_path() / "swarm-it-XXXXXX").string();
        if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
        path_ = tmpl;
    }
    ~TempDir() {
        if (std::getenv("SWARM_KEEP_TEST_DIRS")) return;
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const fs::path& path() const { return path_; }

  private:
    fs::path path_;
};

/// A child process (see the file comment).
class Process {
  public:
    Process(const std::vector<std::string>& args, const fs::path& stderr_file) : stderr_file_(stderr_file) {
        int fds[2];
        if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
        const pid_t parent = getpid();
        pid_ = fork();
        if (pid_ < 0) throw std::runtime_error("fork failed");
        if (pid_ == 0) {
            prctl(PR_SET_PDEATHSIG, SIGKILL);
            if (getppid() != parent) _exit(127);
            dup2(fds[1], STDOUT_FILENO);
            int err = open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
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
    ~Process() {
        if (pid_ > 0 && !exit_code_) terminate(std::chrono::seconds(5));
        if (out_ >= 0) close(out_);
    }
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    /// Reads stdout until a line starting with `prefix` appears (returns the rest) or the deadline passes.
    std::optional<std::string> wait_line(const std::string& prefix, Clock::time_point deadline) {
        for (;;) {
            size_t nl;
            while ((nl = buffer_.find('\n')) != std::string::npos) {
                std::string line = buffer_.substr(0, nl);
                buffer_.erase(0, nl + 1);
                if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
            }
            auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
            if (left <= 0) return std::nullopt;
            pollfd p{out_, POLLIN, 0};
            if (poll(&p, 1, static_cast<int>(left)) <= 0) continue;
            char chunk[512];
            ssize_t n = read(out_, chunk, sizeof chunk);
            if (n <= 0) return std::nullopt;
            buffer_.append(chunk, static_cast<size_t>(n));
        }
    }

    /// SIGTERM, wait up to `timeout`, then SIGKILL. Returns the exit code (-signal when killed by a signal).
    int terminate(std::chrono::milliseconds timeout) {
        if (exit_code_) return *exit_code_;
        ::kill(pid_, SIGTERM);
        auto deadline = Clock::now() + timeout;
        int status = 0;
        while (Clock::now() < deadline) {
            if (waitpid(pid_, &status, WNOHANG) == pid_) return record(status);
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        ::kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        record(status);
        return -SIGKILL;
    }

    /// Sends SIGTERM without waiting (terminate() reaps).
    void request_stop() {
        if (!exit_code_) ::kill(pid_, SIGTERM);
    }

    /// SIGKILL now (no clean shutdown) and reap. Returns -SIGKILL.
    int kill_hard() {
        if (exit_code_) return *exit_code_;
        ::kill(pid_, SIGKILL);
        int status = 0;
        waitpid(pid_, &status, 0);
        return record(status);
    }

    /// True while the child has not exited.
    bool running() {
        if (exit_code_) return false;
        int status = 0;
        if (waitpid(pid_, &status, WNOHANG) == pid_) {
            record(status);
            return false;
        }
        return true;
    }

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

/// Polls `pred` every `step` until it holds (true) or the deadline passes (false).
template <class F>
bool eventually(F&& pred, Clock::time_point deadline, std::chrono::milliseconds step = std::chrono::milliseconds(100)) {
    for (;;) {
        if (pred()) return true;
        if (Clock::now() >= deadline) return false;
        std::this_thread::sleep_for(step);
    }
}

inline Clock::time_point after(std::chrono::milliseconds d) {
    return Clock::now() + d;
}

}  // namespace swarm::test
