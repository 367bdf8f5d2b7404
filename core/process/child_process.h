#pragma once
/// @file
/// Starting and stopping child processes, written once for the timing and fault benchmarks
/// (tools/timing, tools/faults), the launcher (tools/launch/supervisor.cpp) and the tests
/// (tests/support/subprocess.h).
///
/// spawn_process() is fork + exec rather than posix_spawn because only the child can ask for
/// PR_SET_PDEATHSIG. A failed exec is reported to the parent through a close-on-exec pipe, so
/// the caller gets the errno of the exec, not a child that exits 127.
///
///   ChildProcess sim({"build/bin/evoloco-simulator"}, {.log_file = "sim.log"});
///   ...
///   const int status = sim.stop();  // SIGTERM, then SIGKILL after the grace period
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace evoloco {

/// A program that could not be started (fork, or exec of argv[0]); the text names the program.
class SpawnError : public std::runtime_error {
 public:
  SpawnError(const std::string& message, int error) : std::runtime_error(message), error_(error) {}
  int error() const { return error_; }  ///< errno

 private:
  int error_;
};

/// How a child starts.
struct SpawnOptions {
  /// stdout and stderr go to this file (created or truncated) when set ...
  std::filesystem::path log_file;
  /// ... else to this descriptor (e.g. a pipe's write end) when >= 0, else they are inherited.
  int output_fd = -1;
  bool stdin_from_null = false;  ///< stdin from /dev/null instead of the parent's
  /// The child leads its own process group (so a terminal's Ctrl-C reaches only the parent);
  /// signal() and the destructor then reach the whole group.
  bool own_process_group = false;
  /// Signal the child gets when the thread that started it dies (PR_SET_PDEATHSIG), even of
  /// SIGKILL; 0: none. A child whose parent died before the request took effect exits at once.
  int death_signal = 0;
  /// Default dispositions for SIGINT, SIGTERM and SIGUSR1, SIGPIPE ignored (a write to a
  /// closed pipe fails instead of killing the child) and no blocked signals.
  bool reset_signals = false;
};

/// The options of a benchmark's helper process: stdout and stderr to log_file, stdin from
/// /dev/null, SIGTERM when the benchmark dies (so no run leaves processes behind).
SpawnOptions logged_child(const std::filesystem::path& log_file);

/// Starts argv[0] (a path) with argv. Throws SpawnError when it cannot be started.
pid_t spawn_process(const std::vector<std::string>& argv, const SpawnOptions& options);

/// A waitpid status as one number: the exit status, or 128 + the signal that killed it.
int exit_status(int wait_status);

/// A child process that is killed (SIGKILL) and reaped when the object dies, so no run and no
/// failing test leaves processes behind.
class ChildProcess {
 public:
  /// Throws SpawnError when the program cannot be started.
  explicit ChildProcess(std::vector<std::string> argv, const SpawnOptions& options = {});
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  /// The program's file name (argv[0] without its directory).
  const std::string& name() const { return name_; }
  /// The exit status (128 + signal when killed) once it has exited; nullopt while running.
  std::optional<int> poll();
  bool running() { return !poll(); }
  /// Sends sig (to its group with own_process_group) while it runs.
  void signal(int sig);
  /// Waits up to timeout for the exit; the exit status, nullopt on timeout.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  /// SIGTERM, wait up to grace, then SIGKILL; the exit status (-1 if it still did not exit).
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));

 private:
  pid_t pid_ = -1;
  std::string name_;
  bool group_ = false;
  std::optional<int> status_;
};

}  // namespace evoloco
