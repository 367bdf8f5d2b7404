// The project's monotonic clock.
#include "core/timing/monotonic_clock.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace evoloco {
namespace {

TEST(MonotonicClock, NeverGoesBackAndCountsSleeps) {
  int64_t last = monotonic_ns();
  for (int i = 0; i < 10000; ++i) {
    const int64_t now = monotonic_ns();
    ASSERT_GE(now, last);
    last = now;
  }
  const int64_t t0 = monotonic_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GE(monotonic_ns() - t0, 20'000'000);  // a sleep lasts at least as long as asked
}

TEST(MonotonicClock, MicrosecondsAreTheSameClock) {
  const int64_t ns0 = monotonic_ns();
  const int64_t us = monotonic_us();
  const int64_t ns1 = monotonic_ns();
  EXPECT_GE(us, ns0 / 1000);
  EXPECT_LE(us, ns1 / 1000);
}

TEST(MonotonicClock, IsSteadyClock) {
  // std::chrono::steady_clock is CLOCK_MONOTONIC on Linux: the two agree on the epoch.
  const int64_t a = monotonic_ns();
  const int64_t s = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::steady_clock::now().time_since_epoch())
                        .count();
  const int64_t b = monotonic_ns();
  EXPECT_GE(s, a);
  EXPECT_LE(s, b);
}

}  // namespace
}  // namespace evoloco
