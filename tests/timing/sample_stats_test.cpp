#include "tools/timing/sample_stats.h"

#include <gtest/gtest.h>

namespace evoloco {
namespace {

TEST(SampleStats, NearestRankOfUnsortedSamples) {
  std::vector<double> v;
  for (int i = 200; i >= 1; --i) v.push_back(i);  // 1..200, reversed
  const SampleStats s = summarize(v);
  EXPECT_EQ(s.count, 200);
  EXPECT_DOUBLE_EQ(s.p50, 100);
  EXPECT_DOUBLE_EQ(s.p99, 198);
  EXPECT_DOUBLE_EQ(s.max, 200);
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.mean, 100.5);
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1);
  EXPECT_DOUBLE_EQ(percentile(v, 0.999), 200);
}

TEST(SampleStats, EmptyAndSingle) {
  EXPECT_EQ(summarize({}).count, 0);
  EXPECT_DOUBLE_EQ(summarize({}).p99, 0);
  const SampleStats one = summarize({42});
  EXPECT_DOUBLE_EQ(one.p50, 42);
  EXPECT_DOUBLE_EQ(one.p99, 42);
  EXPECT_DOUBLE_EQ(one.max, 42);
}

}  // namespace
}  // namespace evoloco
