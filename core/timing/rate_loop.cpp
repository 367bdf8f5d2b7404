#include "core/timing/rate_loop.h"

#include <cerrno>

namespace evoloco {

RateLoop::RateLoop(double period_s)
    : period_ns_(static_cast<int64_t>(period_s * 1e9 + 0.5)), next_ns_(monotonic_ns()) {}

void RateLoop::reset() {
  next_ns_ = monotonic_ns();
}

int64_t RateLoop::wait() {
  next_ns_ += period_ns_;
  int64_t now = monotonic_ns();
  int64_t skipped = 0;
  if (now > next_ns_) {  // overran: skip the periods already missed
    skipped = (now - next_ns_) / period_ns_ + 1;
    next_ns_ += skipped * period_ns_;
    overruns_ += skipped;
  }
  timespec ts{static_cast<time_t>(next_ns_ / 1'000'000'000),
              static_cast<long>(next_ns_ % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  now = monotonic_ns();
  lateness_ns_ = now > next_ns_ ? now - next_ns_ : 0;
  return skipped;
}

}  // namespace evoloco
