// RateLoop: absolute deadlines one period apart, missed periods skipped and counted. The tests
// assert what holds however late the machine wakes the thread (deadlines stay on the grid,
// wait() never returns before its deadline, a long overrun skips at least the periods it
// covered); the rates themselves are measured by the timing suite (docs/timing.md).
#include "core/timing/rate_loop.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace evoloco {
namespace {

TEST(RateLoop, PeriodIsRoundedToNanoseconds) {
  EXPECT_EQ(RateLoop(0.001).period_ns(), 1'000'000);
  EXPECT_EQ(RateLoop(1.0 / 3.0).period_ns(), 333'333'333);
  EXPECT_EQ(RateLoop(2.5e-9).period_ns(), 3);
}

TEST(RateLoop, WaitReturnsAtOrAfterTheNextDeadlineOnThePeriodGrid) {
  RateLoop loop(0.002);
  const int64_t start = loop.deadline_ns();
  int64_t skipped_total = 0;
  for (int i = 0; i < 20; ++i) {
    const int64_t before = loop.deadline_ns();
    const int64_t skipped = loop.wait();
    EXPECT_GE(skipped, 0);
    skipped_total += skipped;
    EXPECT_EQ(loop.deadline_ns() - before, (1 + skipped) * loop.period_ns());
    EXPECT_GE(monotonic_ns(), loop.deadline_ns());
    EXPECT_GE(loop.last_lateness_ns(), 0);
  }
  // No drift: 20 waits moved the deadline by exactly 20 periods plus the skipped ones.
  EXPECT_EQ(loop.deadline_ns() - start, (20 + skipped_total) * loop.period_ns());
  EXPECT_EQ(loop.overruns(), skipped_total);
}

TEST(RateLoop, AnOverrunSkipsTheMissedPeriodsInsteadOfRunningThemInABurst) {
  RateLoop loop(0.005);
  loop.wait();
  const int64_t overruns_before = loop.overruns();
  std::this_thread::sleep_for(std::chrono::milliseconds(18));  // 3.6 periods of "work"
  const int64_t skipped = loop.wait();
  EXPECT_GE(skipped, 3);
  EXPECT_EQ(loop.overruns() - overruns_before, skipped);
  // The next deadline is in the future of the overrun: the following wait sleeps again.
  const int64_t after = loop.wait();
  EXPECT_GE(after, 0);
  EXPECT_GE(monotonic_ns(), loop.deadline_ns());
}

TEST(RateLoop, ResetRestartsTheScheduleFromNow) {
  RateLoop loop(0.001);
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const int64_t before = monotonic_ns();
  loop.reset();
  EXPECT_GE(loop.deadline_ns(), before);
  EXPECT_LE(loop.deadline_ns(), monotonic_ns());
}

TEST(RateLoop, MonotonicClockNeverGoesBack) {
  int64_t last = monotonic_ns();
  for (int i = 0; i < 1000; ++i) {
    const int64_t now = monotonic_ns();
    EXPECT_GE(now, last);
    last = now;
  }
}

}  // namespace
}  // namespace evoloco
