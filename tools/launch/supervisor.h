#pragma once
// Starts a set of processes, prefixes every line they print with their name, and stops them:
// all of them on request (SIGINT/SIGTERM to the launcher) or when one exits, or restarts the one
// that exited, as its spec says. Each child runs in its own process group (so a terminal's
// Ctrl-C reaches only the launcher, which then stops the children in order: SIGTERM to each
// group, SIGKILL after the grace period), and gets SIGTERM when the launcher dies, even of
// SIGKILL (PR_SET_PDEATHSIG), so no child outlives it.
//
//   Supervisor sup({.grace_s = 2});
//   sup.add({.name = "simulator", .argv = {"build/bin/evoloco-simulator"}});
//   const int status = sup.run(stop_flag);  // kLaunch* below
#include <sys/types.h>

#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

namespace evoloco {

struct ProcessSpec {
  enum class OnExit { kStop, kRestart, kIgnore };
  std::string name;               // prefix of its output lines
  std::vector<std::string> argv;  // argv[0]: program path
  OnExit on_exit = OnExit::kStop;
  int max_restarts = 3;      // kRestart: restarts before it counts as failed
  double start_delay_s = 0;  // s after the launcher starts
};

const char* to_string(ProcessSpec::OnExit on_exit);

/// Exit statuses of the launcher.
inline constexpr int kLaunchOk = 0;      // stopped on request or by a clean exit
inline constexpr int kLaunchFailed = 1;  // a process failed (exit != 0 or killed, restarts spent)
inline constexpr int kLaunchUsage = 2;   // bad configuration
inline constexpr int kLaunchUnkillable = 3;  // a process ignored SIGTERM and was killed
inline constexpr int kLaunchNoStart = 4;     // a program could not be started

struct SupervisorOptions {
  double grace_s = 2;     // s between SIGTERM and SIGKILL
  double duration_s = 0;  // s, then stop all (exit ok); 0: until a signal or an exit
  std::FILE* out = stdout;
};

class Supervisor {
 public:
  explicit Supervisor(const SupervisorOptions& options);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  void add(ProcessSpec spec);
  /// Runs until stop becomes non-zero, the duration ends or an exit ends the run; then stops every
  /// child and returns a kLaunch* status. A summary (one line per process) goes to stderr.
  int run(const volatile std::sig_atomic_t& stop);

 private:
  struct Child {
    ProcessSpec spec;
    pid_t pid = -1;
    int fd = -1;           // read end of its stdout+stderr pipe
    std::string partial;   // output not yet ended by a newline
    bool started = false;  // started at least once
    int restarts = 0;
    int64_t restart_at_ns = -1;
    std::string last_exit;  // "exit 0", "signal 9", ...
    bool failed = false;
    bool killed = false;  // needed SIGKILL after the grace period
  };
  bool spawn(Child& c);
  void read_output(Child& c, bool flush);
  void emit(const Child& c, const std::string& line);
  /// Reaps exited children; returns true when the run must end (sets status_).
  bool reap(bool stopping);
  void stop_all();
  void summary() const;

  const SupervisorOptions options_;
  std::vector<Child> children_;
  size_t name_width_ = 0;
  int64_t start_ns_ = 0;
};

}  // namespace evoloco
