#pragma once
// Real-time settings of a process: SCHED_FIFO priority, mlockall, CPU affinity. Each is
// applied when asked and permitted; what happened is reported in words, so a run on a machine
// that refuses them (no root, no CAP_SYS_NICE, a container) still says what it measured under.
//
//   const RealtimeReport r = apply_realtime({.fifo_priority = 80, .lock_memory = true, .cpu = 1});
//   std::fprintf(stderr, "real-time: %s\n", r.summary().c_str());
#include <string>

namespace evoloco {

struct RealtimeRequest {
  int fifo_priority = 0;     ///< 1..99: SCHED_FIFO at this priority; 0: keep SCHED_OTHER
  bool lock_memory = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE): no page faults in the loop
  int cpu = -1;              ///< >= 0: pin to this CPU; -1: any CPU
};

struct RealtimeSetting {
  bool requested = false;
  bool applied = false;
  std::string text;  ///< "SCHED_FIFO 80 applied", "mlockall not applied: Operation not permitted"
};

struct RealtimeReport {
  RealtimeSetting fifo, memory, affinity;
  /// One line: the three texts joined with "; ".
  std::string summary() const;
  /// True when everything requested was applied.
  bool all_applied() const;
};

/// Applies the request to the calling process (all threads created afterwards inherit it).
RealtimeReport apply_realtime(const RealtimeRequest& request);

}  // namespace evoloco
