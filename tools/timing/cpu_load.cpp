#include "tools/timing/cpu_load.h"

#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace evoloco {

namespace {

[[noreturn]] void burn() {
  constexpr size_t kBytes = 4 << 20;
  std::vector<uint64_t> buffer(kBytes / sizeof(uint64_t), 1);
  uint64_t x = 88172645463325252ull;
  volatile uint64_t sink = 0;
  for (;;) {
    for (size_t i = 0; i < buffer.size(); i += 8) {  // one write per cache line
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      buffer[i] += x;
    }
    sink = sink + buffer[x % buffer.size()];
  }
}

}  // namespace

CpuLoad::CpuLoad(int workers) {
  const pid_t parent = getpid();
  for (int i = 0; i < workers; ++i) {
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("CpuLoad: fork: ") + std::strerror(errno));
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(0);
      // A fork of a SCHED_FIFO parent would inherit it: the load must be ordinary work.
      sched_param sp{};
      sched_setscheduler(0, SCHED_OTHER, &sp);
      burn();
    }
    pids_.push_back(pid);
  }
}

CpuLoad::~CpuLoad() {
  for (const pid_t pid : pids_) kill(pid, SIGKILL);
  for (const pid_t pid : pids_) waitpid(pid, nullptr, 0);
}

}  // namespace evoloco
