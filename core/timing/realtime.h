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
  /// Also every other thread the process already has. On Linux scheduling and affinity are per
  /// thread, and libraries start threads of their own: LCM's udpm provider reads the socket on
  /// a receive thread made at the first subscribe, so a process that subscribed before this call
  /// would otherwise take every message through a SCHED_OTHER thread on any CPU.
  bool all_threads = true;
};

struct RealtimeSetting {
  bool requested = false;
  bool applied = false;
  std::string text;  ///< "SCHED_FIFO 80 applied", "mlockall not applied: Operation not permitted"
  int threads = 0;   ///< threads it was applied to (SCHED_FIFO and affinity)
};

struct RealtimeReport {
  RealtimeSetting fifo, memory, affinity;
  /// One line: the three texts joined with "; ".
  std::string summary() const;
  /// True when everything requested was applied.
  bool all_applied() const;
};

/// Applies the request to the calling thread and (all_threads) to every other thread of the
/// process; threads created afterwards inherit it.
RealtimeReport apply_realtime(const RealtimeRequest& request);

}  // namespace evoloco
