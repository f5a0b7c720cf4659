#include "chain/launcher/process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <deque>
#include <fstream>
#include <thread>

namespace swarm::chain::launcher {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) {
    g_stop.store(true);
}

ExitStatus decode_status(int status) {
    ExitStatus s;
    if (WIFEXITED(status)) s.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) s.signal = WTERMSIG(status);
    return s;
}

}  // namespace

std::string ExitStatus::describe() const {
    if (signal != 0) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
    return "exit status " + std::to_string(code);
}

Result<Process> Process::start(std::string name, const std::vector<std::string>& argv, const std::string& log_path) {
    if (argv.empty()) return fail_msg(name + ": empty command line");
    const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) return fail_msg(name + ": cannot write log " + log_path + ": " + std::strerror(errno));
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int err = errno;
        ::close(log_fd);
        return fail_msg(name + ": fork failed: " + std::strerror(err));
    }
    if (pid == 0) {
        // Child: only async-signal-safe calls until exec.
        ::setpgid(0, 0);
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (::getppid() != parent) ::_exit(126);  // the launcher died before prctl took effect
        ::signal(SIGPIPE, SIG_DFL);
        ::signal(SIGINT, SIG_DFL);
        ::signal(SIGTERM, SIG_DFL);
        sigset_t none;
        sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        const int null_fd = ::open("/dev/null", O_RDONLY);
        if (null_fd >= 0) ::dup2(null_fd, 0);
        ::dup2(log_fd, 1);
        ::dup2(log_fd, 2);
        ::execv(args[0], args.data());
        static const char kMsg[] = "exec failed\n";
        [[maybe_unused]] auto w = ::write(2, kMsg, sizeof kMsg - 1);
        ::_exit(127);
    }
    ::setpgid(pid, pid);  // also in the parent, so the group exists before stop() can run
    ::close(log_fd);
    return Process(std::move(name), log_path, pid);
}

Process::Process(Process&& other) noexcept
    : name_(std::move(other.name_)),
      log_path_(std::move(other.log_path_)),
      pid_(other.pid_),
      exit_(std::move(other.exit_)) {
    other.pid_ = -1;
}

Process& Process::operator=(Process&& other) noexcept {
    if (this != &other) {
        if (pid_ > 0 && !exit_) stop();
        name_ = std::move(other.name_);
        log_path_ = std::move(other.log_path_);
        pid_ = other.pid_;
        exit_ = std::move(other.exit_);
        other.pid_ = -1;
    }
    return *this;
}

Process::~Process() {
    if (pid_ > 0 && !exit_) stop();
}

std::optional<ExitStatus> Process::poll() {
    if (exit_ || pid_ <= 0) return exit_;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
        exit_ = decode_status(status);
        // Whatever the main process left in its group goes with it.
        ::kill(-pid_, SIGKILL);
    } else if (r < 0 && errno == ECHILD) {
        exit_ = ExitStatus{};
    }
    return exit_;
}

void Process::signal(int sig) noexcept {
    if (pid_ > 0 && !exit_) ::kill(-pid_, sig);
}

ExitStatus Process::stop(std::chrono::milliseconds grace) {
    std::vector<Process*> one{this};
    stop_all(one, grace);
    return exit_.value_or(ExitStatus{});
}

void stop_all(std::vector<Process*> processes, std::chrono::milliseconds grace) {
    for (Process* p : processes)
        if (!p->poll()) p->signal(SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + grace;
    while (std::chrono::steady_clock::now() < deadline) {
        bool running = false;
        for (Process* p : processes) running |= !p->poll().has_value();
        if (!running) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (Process* p : processes) {
        if (p->poll()) continue;
        p->signal(SIGKILL);
        while (!p->poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

std::vector<std::string> read_new_lines(const std::string& path, size_t& offset) {
    std::vector<std::string> lines;
    std::ifstream in(path, std::ios::binary);
    if (!in) return lines;
    in.seekg(static_cast<std::streamoff>(offset));
    std::string chunk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t start = 0;
    for (size_t nl = chunk.find('\n'); nl != std::string::npos; nl = chunk.find('\n', start)) {
        lines.push_back(chunk.substr(start, nl - start));
        start = nl + 1;
    }
    offset += start;
    return lines;
}

std::vector<std::string> tail_lines(const std::string& path, size_t n) {
    std::ifstream in(path);
    std::deque<std::string> last;
    std::string line;
    while (std::getline(in, line)) {
        last.push_back(line);
        if (last.size() > n) last.pop_front();
    }
    return {last.begin(), last.end()};
}

std::string executable_dir() {
    char buf[4096];
    const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return {};
    std::string path(buf, static_cast<size_t>(n));
    const auto slash = path.rfind('/');
    return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

bool stop_requested() noexcept {
    return g_stop.load();
}

void request_stop() noexcept {
    g_stop.store(true);
}

void install_stop_handler() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
    ::signal(SIGPIPE, SIG_IGN);
}

}  // namespace swarm::chain::launcher
