#include "core/process/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

namespace evoloco {

namespace {

// Runs in the child between fork and exec: async-signal-safe calls only. Returns the errno of
// the step that failed (the exec's when it returns).
int exec_child(char* const* argv, const SpawnOptions& o, const char* log_file, pid_t parent) {
  if (o.own_process_group) setpgid(0, 0);
  if (o.death_signal != 0) {
    prctl(PR_SET_PDEATHSIG, o.death_signal);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
  }
  if (o.reset_signals) {
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    for (const int sig : {SIGINT, SIGTERM, SIGUSR1}) sigaction(sig, &dfl, nullptr);
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ign, nullptr);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
  }
  if (o.stdin_from_null) {
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
  }
  int out_fd = o.output_fd;
  if (log_file != nullptr) {
    out_fd = open(log_file, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out_fd < 0) return errno;
  }
  if (out_fd >= 0) {
    dup2(out_fd, STDOUT_FILENO);
    dup2(out_fd, STDERR_FILENO);
  }
  execv(argv[0], argv);
  return errno;
}

}  // namespace

pid_t spawn_process(const std::vector<std::string>& argv_in, const SpawnOptions& options) {
  if (argv_in.empty()) throw SpawnError("cannot start a process without a program", EINVAL);
  std::vector<std::string> argv_copy = argv_in;
  std::vector<char*> argv;
  for (auto& a : argv_copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_file = options.log_file.string();
  // A pipe that exec closes: the child writes its errno here when it cannot start.
  int err_fds[2];
  if (pipe2(err_fds, O_CLOEXEC) != 0) {
    const int e = errno;
    throw SpawnError("cannot start '" + argv_in[0] + "': pipe: " + std::strerror(e), e);
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    const int e =
        exec_child(argv.data(), options, log_file.empty() ? nullptr : log_file.c_str(), parent);
    [[maybe_unused]] const ssize_t n = write(err_fds[1], &e, sizeof e);
    _exit(127);
  }
  const int fork_errno = errno;
  close(err_fds[1]);
  int err = pid < 0 ? fork_errno : 0;
  if (pid > 0) {
    // Also set the group from this side: no race with a kill(-pid) right after the spawn.
    if (options.own_process_group) setpgid(pid, pid);
    int child_errno = 0;
    ssize_t n;
    while ((n = read(err_fds[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
    }
    if (n == static_cast<ssize_t>(sizeof child_errno)) {
      err = child_errno;
      waitpid(pid, nullptr, 0);
    }
  }
  close(err_fds[0]);
  if (err != 0) {
    throw SpawnError("cannot start '" + argv_in[0] + "': " + std::strerror(err), err);
  }
  return pid;
}

SpawnOptions logged_child(const std::filesystem::path& log_file) {
  SpawnOptions o;
  o.log_file = log_file;
  o.stdin_from_null = true;
  o.death_signal = SIGTERM;
  return o;
}

int exit_status(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return -1;
}

ChildProcess::ChildProcess(std::vector<std::string> argv, const SpawnOptions& options)
    : name_(argv.empty() ? "" : std::filesystem::path(argv[0]).filename().string()),
      group_(options.own_process_group) {
  pid_ = spawn_process(argv, options);
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !poll()) {
    ::kill(group_ ? -pid_ : pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

std::optional<int> ChildProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) == pid_) status_ = exit_status(st);
  return status_;
}

void ChildProcess::signal(int sig) {
  if (running()) ::kill(group_ ? -pid_ : pid_, sig);
}

std::optional<int> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!poll() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return poll();
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  if (poll()) return *status_;
  signal(SIGTERM);
  if (wait_for(grace)) return *status_;
  signal(SIGKILL);
  return wait_for(std::chrono::milliseconds(10000)).value_or(-1);
}

}  // namespace evoloco
