#include "tools/launch/supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/process/child_process.h"
#include "core/timing/monotonic_clock.h"

namespace evoloco {

namespace {

constexpr const char* kProgram = "evoloco-launch";
constexpr int64_t kRestartDelayNs = 500'000'000;

std::string describe(int wstatus) {
  if (WIFEXITED(wstatus)) return "exit " + std::to_string(WEXITSTATUS(wstatus));
  if (WIFSIGNALED(wstatus)) {
    return "signal " + std::to_string(WTERMSIG(wstatus)) + " (" + strsignal(WTERMSIG(wstatus)) +
           ")";
  }
  return "status " + std::to_string(wstatus);
}

bool clean(int wstatus, bool stopping) {
  if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) return true;
  // Asked to stop: dying of our SIGTERM (or a JVM's 128 + 15) is clean too.
  return stopping && ((WIFSIGNALED(wstatus) && WTERMSIG(wstatus) == SIGTERM) ||
                      (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 128 + SIGTERM));
}

}  // namespace

const char* to_string(ProcessSpec::OnExit on_exit) {
  switch (on_exit) {
    case ProcessSpec::OnExit::kStop:
      return "stop";
    case ProcessSpec::OnExit::kRestart:
      return "restart";
    case ProcessSpec::OnExit::kIgnore:
      return "ignore";
  }
  return "?";
}

Supervisor::Supervisor(const SupervisorOptions& options) : options_(options) {}

Supervisor::~Supervisor() {
  for (Child& c : children_) {
    if (c.pid > 0) {
      kill(-c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
    }
    if (c.fd >= 0) close(c.fd);
  }
}

void Supervisor::add(ProcessSpec spec) {
  name_width_ = std::max(name_width_, spec.name.size());
  Child c;
  c.spec = std::move(spec);
  children_.push_back(std::move(c));
}

bool Supervisor::spawn(Child& c) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    std::fprintf(stderr, "%s: %s: pipe: %s\n", kProgram, c.spec.name.c_str(), std::strerror(errno));
    return false;
  }
  // Own group: Ctrl-C reaches only the launcher. A launcher that dies (even by SIGKILL) takes
  // its children with it: SIGTERM, so they still stop cleanly (the logger closes its log).
  // Output goes to the launcher's pipe: once the launcher is gone a write must fail (EPIPE),
  // not kill the process before it has stopped cleanly (reset_signals ignores SIGPIPE).
  SpawnOptions spawn;
  spawn.output_fd = fds[1];
  spawn.stdin_from_null = true;
  spawn.own_process_group = true;
  spawn.death_signal = SIGTERM;
  spawn.reset_signals = true;
  pid_t pid = -1;
  try {
    pid = spawn_process(c.spec.argv, spawn);
  } catch (const SpawnError& e) {
    close(fds[0]);
    close(fds[1]);
    std::fprintf(stderr, "%s: %s: %s\n", kProgram, c.spec.name.c_str(), e.what());
    return false;
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  if (c.fd >= 0) close(c.fd);
  c.fd = fds[0];
  c.pid = pid;
  c.started = true;
  c.restart_at_ns = -1;
  std::string line;
  for (const auto& a : c.spec.argv) line += (line.empty() ? "" : " ") + a;
  std::fprintf(stderr, "%s: started %s (pid %d): %s\n", kProgram, c.spec.name.c_str(), pid,
               line.c_str());
  return true;
}

void Supervisor::emit(const Child& c, const std::string& line) {
  std::fprintf(options_.out, "%-*s | %s\n", static_cast<int>(name_width_), c.spec.name.c_str(),
               line.c_str());
}

void Supervisor::read_output(Child& c, bool flush) {
  if (c.fd < 0) return;
  char buf[4096];
  while (true) {
    const ssize_t n = read(c.fd, buf, sizeof buf);
    if (n > 0) {
      c.partial.append(buf, static_cast<size_t>(n));
      size_t start = 0;
      for (size_t nl; (nl = c.partial.find('\n', start)) != std::string::npos; start = nl + 1) {
        emit(c, c.partial.substr(start, nl - start));
      }
      c.partial.erase(0, start);
      continue;
    }
    if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) {
      close(c.fd);  // end of file: every writer is gone
      c.fd = -1;
      flush = true;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  if (flush && !c.partial.empty()) {
    emit(c, c.partial);
    c.partial.clear();
  }
  std::fflush(options_.out);
}

bool Supervisor::reap(bool stopping) {
  bool end = false;
  for (Child& c : children_) {
    if (c.pid <= 0) continue;
    int wstatus = 0;
    if (waitpid(c.pid, &wstatus, WNOHANG) != c.pid) continue;
    read_output(c, true);
    c.pid = -1;
    c.last_exit = describe(wstatus);
    const bool ok = clean(wstatus, stopping);
    if (stopping) {
      if (!ok && !c.killed) c.failed = true;
      continue;
    }
    switch (c.spec.on_exit) {
      case ProcessSpec::OnExit::kStop:
        c.failed = !ok;
        std::fprintf(stderr, "%s: %s ended (%s): stopping the others\n", kProgram,
                     c.spec.name.c_str(), c.last_exit.c_str());
        end = true;
        break;
      case ProcessSpec::OnExit::kRestart:
        if (c.restarts < c.spec.max_restarts) {
          ++c.restarts;
          c.restart_at_ns = monotonic_ns() + kRestartDelayNs;
          std::fprintf(stderr, "%s: %s ended (%s): restart %d of %d\n", kProgram,
                       c.spec.name.c_str(), c.last_exit.c_str(), c.restarts, c.spec.max_restarts);
        } else {
          c.failed = true;
          std::fprintf(stderr, "%s: %s ended (%s) after %d restarts: stopping the others\n",
                       kProgram, c.spec.name.c_str(), c.last_exit.c_str(), c.restarts);
          end = true;
        }
        break;
      case ProcessSpec::OnExit::kIgnore:
        c.failed = !ok;
        std::fprintf(stderr, "%s: %s ended (%s)%s\n", kProgram, c.spec.name.c_str(),
                     c.last_exit.c_str(), ok ? "" : ": counted as a failure at the end");
        break;
    }
  }
  return end;
}

void Supervisor::stop_all() {
  for (Child& c : children_) {
    c.restart_at_ns = -1;
    if (c.pid > 0) kill(-c.pid, SIGTERM);
  }
  const int64_t deadline = monotonic_ns() + static_cast<int64_t>(options_.grace_s * 1e9);
  const auto running = [&] {
    return std::any_of(children_.begin(), children_.end(),
                       [](const Child& c) { return c.pid > 0; });
  };
  while (running() && monotonic_ns() < deadline) {
    for (Child& c : children_) read_output(c, false);
    reap(true);
    const timespec ts{0, 10'000'000};
    nanosleep(&ts, nullptr);
  }
  for (Child& c : children_) {
    if (c.pid <= 0) continue;
    std::fprintf(stderr, "%s: %s did not stop within %.1f s of SIGTERM: SIGKILL\n", kProgram,
                 c.spec.name.c_str(), options_.grace_s);
    c.killed = true;
    kill(-c.pid, SIGKILL);
    int wstatus = 0;
    waitpid(c.pid, &wstatus, 0);
    read_output(c, true);
    c.pid = -1;
    c.last_exit = describe(wstatus);
  }
  // Output of grandchildren still holding a pipe is not waited for.
  for (Child& c : children_) {
    if (c.fd >= 0) {
      read_output(c, true);
      if (c.fd >= 0) close(c.fd);
      c.fd = -1;
    }
  }
}

void Supervisor::summary() const {
  for (const Child& c : children_) {
    std::fprintf(stderr, "%s: %-*s %s%s, restarts %d%s\n", kProgram, static_cast<int>(name_width_),
                 c.spec.name.c_str(), c.started ? "" : "never started",
                 c.started ? c.last_exit.c_str() : "", c.restarts,
                 c.killed ? ", KILLED after the grace period" : (c.failed ? ", FAILED" : ""));
  }
}

int Supervisor::run(const volatile std::sig_atomic_t& stop) {
  start_ns_ = monotonic_ns();
  bool end = false;
  bool no_start = false;
  while (!stop && !end) {
    const int64_t now = monotonic_ns();
    if (options_.duration_s > 0 &&
        now - start_ns_ >= static_cast<int64_t>(options_.duration_s * 1e9)) {
      std::fprintf(stderr, "%s: duration of %.1f s reached: stopping\n", kProgram,
                   options_.duration_s);
      break;
    }
    // Start what is due (first start after its delay, or a restart).
    for (Child& c : children_) {
      if (c.pid > 0) continue;
      const bool first =
          !c.started && now - start_ns_ >= static_cast<int64_t>(c.spec.start_delay_s * 1e9);
      const bool again = c.restart_at_ns >= 0 && now >= c.restart_at_ns;
      if ((first || again) && !spawn(c)) {
        c.started = true;
        c.failed = true;
        c.last_exit = "not started";
        no_start = end = true;
      }
    }
    if (end) break;
    std::vector<pollfd> fds;
    for (const Child& c : children_) {
      if (c.fd >= 0) fds.push_back({c.fd, POLLIN, 0});
    }
    poll(fds.data(), fds.size(), 20);  // the timeout also paces reaping and restarts
    for (Child& c : children_) read_output(c, false);
    end = reap(false);
    const bool anything_left = std::any_of(children_.begin(), children_.end(), [](const Child& c) {
      return c.pid > 0 || c.restart_at_ns >= 0 || !c.started;
    });
    if (!anything_left) {
      std::fprintf(stderr, "%s: every process has ended\n", kProgram);
      end = true;
    }
  }
  if (stop) std::fprintf(stderr, "%s: stop requested: stopping every process\n", kProgram);
  stop_all();
  summary();
  if (no_start) return kLaunchNoStart;
  if (std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.killed; })) {
    return kLaunchUnkillable;
  }
  if (std::any_of(children_.begin(), children_.end(), [](const Child& c) { return c.failed; })) {
    return kLaunchFailed;
  }
  return kLaunchOk;
}

}  // namespace evoloco
