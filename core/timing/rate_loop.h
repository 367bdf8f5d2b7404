#pragma once
// A fixed-rate loop on CLOCK_MONOTONIC with absolute deadlines (clock_nanosleep TIMER_ABSTIME):
// no drift, and missed periods are skipped (counted as overruns) instead of being run in a
// burst, as a hardware control loop must.
//
//   RateLoop loop(0.001);
//   while (running) { work(); loop.wait(); }
#include <cstdint>
#include <ctime>

#include "core/timing/monotonic_clock.h"  // monotonic_ns, the loop's clock

namespace evoloco {

class RateLoop {
 public:
  explicit RateLoop(double period_s);
  /// Sleeps until the next deadline. Returns the periods skipped because the work overran
  /// (0 when on time).
  int64_t wait();
  /// Restarts the schedule from now.
  void reset();
  int64_t period_ns() const { return period_ns_; }
  int64_t overruns() const { return overruns_; }
  int64_t deadline_ns() const { return next_ns_; }
  /// Wake-up lateness of the last wait (ns, >= 0).
  int64_t last_lateness_ns() const { return lateness_ns_; }

 private:
  int64_t period_ns_;
  int64_t next_ns_;
  int64_t overruns_ = 0;
  int64_t lateness_ns_ = 0;
};

}  // namespace evoloco
