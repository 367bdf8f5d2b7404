#include "core/timing/tick_histogram.h"

#include <gtest/gtest.h>

namespace evoloco {
namespace {

TEST(TickHistogram, PercentilesAreNearestRankAtMicrosecondResolution) {
  TickHistogram h(1000);
  for (int us = 1; us <= 100; ++us) h.add_ns(us * 1000 - 500);  // 0.5, 1.5, ... 99.5 us
  EXPECT_EQ(h.count(), 100);
  EXPECT_DOUBLE_EQ(h.percentile_us(0.50), 50);  // the 50th sample, 49.5 us, in bin [49, 50)
  EXPECT_DOUBLE_EQ(h.percentile_us(0.99), 99);
  EXPECT_DOUBLE_EQ(h.percentile_us(1.0), 99.5);  // never above the exact max
  EXPECT_DOUBLE_EQ(h.max_us(), 99.5);
  EXPECT_DOUBLE_EQ(h.min_us(), 0.5);
  EXPECT_DOUBLE_EQ(h.mean_us(), 50);
}

TEST(TickHistogram, OneSlowTickShowsInTheMaxAndAboveP99) {
  TickHistogram h(20'000);
  for (int i = 0; i < 999; ++i) h.add_ns(1'000'000);  // 1 ms
  h.add_ns(7'300'000);
  EXPECT_DOUBLE_EQ(h.percentile_us(0.99), 1001);
  EXPECT_DOUBLE_EQ(h.percentile_us(0.999), 1001);
  EXPECT_DOUBLE_EQ(h.percentile_us(1.0), 7300);
  EXPECT_EQ(h.count_above_us(2000), 1);
  EXPECT_EQ(h.count_above_us(1000), 1000);
}

TEST(TickHistogram, SamplesBeyondTheRangeAreClampedButTheMaxIsExact) {
  TickHistogram h(10);
  h.add_ns(5'000);
  h.add_ns(250'000);  // 250 us, beyond 10 us
  h.add_ns(-3);       // a clock step backwards counts as 0
  EXPECT_EQ(h.clamped(), 1);
  EXPECT_EQ(h.count(), 3);
  EXPECT_DOUBLE_EQ(h.max_us(), 250);
  EXPECT_DOUBLE_EQ(h.min_us(), 0);
  EXPECT_DOUBLE_EQ(h.percentile_us(1.0), 10);  // the upper edge of the last bin
  h.clear();
  EXPECT_EQ(h.count(), 0);
  EXPECT_DOUBLE_EQ(h.percentile_us(0.5), 0);
  EXPECT_DOUBLE_EQ(h.mean_us(), 0);
}

TEST(TickHistogram, RejectsAnEmptyRange) {
  EXPECT_THROW(TickHistogram(0), std::invalid_argument);
}

}  // namespace
}  // namespace evoloco
