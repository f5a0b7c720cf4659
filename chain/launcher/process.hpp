#pragma once
/// Child processes of the launcher: each runs in its own process group with stdin from /dev/null and stdout and
/// stderr appended to a log file, and dies with the launcher (PR_SET_PDEATHSIG), so no process outlives a run even
/// when the launcher is killed. Stopping sends SIGTERM to the group, waits a grace period, then SIGKILLs it.
///
/// Not thread-safe: one thread owns the Process objects (the launcher's supervision loop).

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "vm/base/result.hpp"

namespace swarm::chain::launcher {

/// How a child ended.
struct ExitStatus {
    /// The exit code when it exited, else -1.
    int code = -1;
    /// The signal that killed it, else 0.
    int signal = 0;
    /// "exit status 1", "killed by signal 9 (Killed)".
    std::string describe() const;
};

/// One child process (see the file comment). Movable, not copyable; the destructor stops it.
class Process {
  public:
    /// Starts `argv` (argv[0] a path to an executable) with its output appended to `log_path` (created, truncated).
    /// `name` names the process in messages ("node 2"). Fails naming the problem (log not writable, fork failed);
    /// an exec failure shows as the child exiting with status 127 and "exec failed" in its log.
    static Result<Process> start(std::string name, const std::vector<std::string>& argv, const std::string& log_path);

    Process(Process&& other) noexcept;
    Process& operator=(Process&& other) noexcept;
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;
    ~Process();

    const std::string& name() const noexcept { return name_; }
    const std::string& log_path() const noexcept { return log_path_; }
    pid_t pid() const noexcept { return pid_; }

    /// Non-blocking: the exit status once the child has ended (reaped), nullopt while it runs.
    std::optional<ExitStatus> poll();

    /// SIGTERM to the process group, then SIGKILL after `grace`; returns the exit status. Idempotent (returns the
    /// recorded status once ended).
    ExitStatus stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));

    /// Sends `sig` to the process group (no-op once ended).
    void signal(int sig) noexcept;

  private:
    Process(std::string name, std::string log_path, pid_t pid) noexcept
        : name_(std::move(name)), log_path_(std::move(log_path)), pid_(pid) {}

    std::string name_;
    std::string log_path_;
    pid_t pid_ = -1;
    std::optional<ExitStatus> exit_;
};

/// Stops every process of `processes` at once: SIGTERM to all, one shared grace period, then SIGKILL to the rest.
void stop_all(std::vector<Process*> processes, std::chrono::milliseconds grace = std::chrono::milliseconds(5000));

/// Lines of a log file from byte `offset` on; advances `offset` past the last complete line. Missing file: none.
std::vector<std::string> read_new_lines(const std::string& path, size_t& offset);

/// The last `n` lines of a file (for error messages); empty when unreadable.
std::vector<std::string> tail_lines(const std::string& path, size_t n);

/// The directory of the running executable (/proc/self/exe), empty when unknown.
std::string executable_dir();

/// Set by the launcher's SIGINT/SIGTERM handler; the supervision loops stop when it is true.
bool stop_requested() noexcept;
/// Installs the SIGINT/SIGTERM handler behind stop_requested() and ignores SIGPIPE.
void install_stop_handler();
/// Sets the flag behind stop_requested() (also what the handler does).
void request_stop() noexcept;

}  // namespace swarm::chain::launcher
