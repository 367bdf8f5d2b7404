#include "core/timing/realtime.h"

#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

namespace evoloco {

namespace {

std::string why(int err) {
  std::string text = std::strerror(err);
  if (err == EPERM) text += " (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO)";
  if (err == ENOMEM) text += " (RLIMIT_MEMLOCK too small; root or CAP_IPC_LOCK lifts it)";
  return text;
}

// The calling thread first (0), then the others of /proc/self/task.
std::vector<pid_t> threads_of_process(bool all) {
  std::vector<pid_t> tids{0};
  if (!all) return tids;
  const pid_t self = static_cast<pid_t>(gettid());
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const pid_t tid = static_cast<pid_t>(std::atoi(entry.path().filename().c_str()));
    if (tid > 0 && tid != self) tids.push_back(tid);
  }
  return tids;
}

// Applies set(tid) to every thread; the calling thread's result decides `applied` (another
// thread may have ended meanwhile). Returns errno of the calling thread, 0 on success.
template <typename Set>
int apply_to(const std::vector<pid_t>& tids, RealtimeSetting& s, Set set) {
  int err = 0;
  for (const pid_t tid : tids) {
    if (set(tid) == 0) {
      ++s.threads;
    } else if (tid == 0) {
      err = errno;
    }
  }
  return err;
}

std::string threads_text(const RealtimeSetting& s) {
  return s.threads > 1 ? " (" + std::to_string(s.threads) + " threads)" : "";
}

}  // namespace

std::string RealtimeReport::summary() const {
  return fifo.text + "; " + memory.text + "; " + affinity.text;
}

bool RealtimeReport::all_applied() const {
  return (!fifo.requested || fifo.applied) && (!memory.requested || memory.applied) &&
         (!affinity.requested || affinity.applied);
}

RealtimeReport apply_realtime(const RealtimeRequest& request) {
  RealtimeReport r;
  const std::vector<pid_t> tids = threads_of_process(request.all_threads);
  r.fifo.requested = request.fifo_priority > 0;
  if (!r.fifo.requested) {
    r.fifo.text = "SCHED_OTHER (SCHED_FIFO not requested)";
  } else {
    const std::string name = "SCHED_FIFO " + std::to_string(request.fifo_priority);
    sched_param sp{};
    sp.sched_priority = request.fifo_priority;
    const int err =
        apply_to(tids, r.fifo, [&](pid_t tid) { return sched_setscheduler(tid, SCHED_FIFO, &sp); });
    if (err == 0) {
      r.fifo.applied = true;
      r.fifo.text = name + " applied" + threads_text(r.fifo);
    } else {
      r.fifo.text = name + " not applied: " + why(err);
    }
  }
  r.memory.requested = request.lock_memory;
  if (!r.memory.requested) {
    r.memory.text = "memory not locked (mlockall not requested)";
  } else if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.memory.applied = true;
    r.memory.text = "mlockall applied";
  } else {
    r.memory.text = "mlockall not applied: " + why(errno);
  }
  r.affinity.requested = request.cpu >= 0;
  if (!r.affinity.requested) {
    r.affinity.text = "any CPU (affinity not requested)";
  } else {
    const std::string name = "CPU " + std::to_string(request.cpu);
    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    cpu_set_t set;
    CPU_ZERO(&set);
    if (request.cpu >= CPU_SETSIZE) {
      r.affinity.text = name + " not applied: beyond CPU_SETSIZE";
    } else {
      CPU_SET(request.cpu, &set);
      const int err = apply_to(
          tids, r.affinity, [&](pid_t tid) { return sched_setaffinity(tid, sizeof(set), &set); });
      if (err == 0) {
        r.affinity.applied = true;
        r.affinity.text = name + " applied" + threads_text(r.affinity);
      } else {
        r.affinity.text = name + " not applied: " + std::strerror(err) +
                          (err == EINVAL ? " (this machine has " + std::to_string(cpus) +
                                               " online CPUs: 0.." + std::to_string(cpus - 1) + ")"
                                         : std::string());
      }
    }
  }
  return r;
}

}  // namespace evoloco
