#include "core/timing/realtime.h"

#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace evoloco {

namespace {

std::string why(int err) {
  std::string text = std::strerror(err);
  if (err == EPERM) text += " (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO)";
  if (err == ENOMEM) text += " (RLIMIT_MEMLOCK too small; root or CAP_IPC_LOCK lifts it)";
  return text;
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
  r.fifo.requested = request.fifo_priority > 0;
  if (!r.fifo.requested) {
    r.fifo.text = "SCHED_OTHER (SCHED_FIFO not requested)";
  } else {
    const std::string name = "SCHED_FIFO " + std::to_string(request.fifo_priority);
    sched_param sp{};
    sp.sched_priority = request.fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      r.fifo.applied = true;
      r.fifo.text = name + " applied";
    } else {
      r.fifo.text = name + " not applied: " + why(errno);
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
      if (sched_setaffinity(0, sizeof(set), &set) == 0) {
        r.affinity.applied = true;
        r.affinity.text = name + " applied";
      } else {
        const int err = errno;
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
