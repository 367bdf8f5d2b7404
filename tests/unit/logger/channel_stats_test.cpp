#include "logger/channel_stats.h"

#include <gtest/gtest.h>

#include <limits>

#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

std::vector<uint8_t> state(int64_t seq) {
  return testing::encode(testing::make_robot_state(seq, 1));
}

TEST(ChannelStats, CountsMessagesBytesRateAndSeqGaps) {
  ChannelStatsTable t;
  int64_t bytes = 0;
  // seq 0..9, then 15..19 (5 lost), then 20: 16 messages, 5 gaps.
  std::vector<int64_t> seqs;
  for (int64_t s = 0; s < 10; ++s) seqs.push_back(s);
  for (int64_t s = 15; s <= 20; ++s) seqs.push_back(s);
  int64_t utime = 1'000'000;
  for (const int64_t s : seqs) {
    const auto b = state(s);
    bytes += static_cast<int64_t>(b.size());
    t.add("ROBOT_STATE", b, utime);
    utime += 2000;  // 500 Hz
  }
  const ChannelStats& s = t.channels().at("ROBOT_STATE");
  EXPECT_EQ(s.messages, 16);
  EXPECT_EQ(s.bytes, bytes);
  EXPECT_EQ(s.seq_gaps, 5);
  EXPECT_EQ(s.seq_resets, 0);
  EXPECT_EQ(s.type, "robot_state_t");
  EXPECT_DOUBLE_EQ(s.rate_hz(), 500.0);
  EXPECT_EQ(t.duration_us(), 15 * 2000);
  EXPECT_EQ(t.total_gaps(), 5);
}

TEST(ChannelStats, RepeatedOrBackwardSeqIsAResetNotAGap) {
  ChannelStatsTable t;
  for (const int64_t s : {5, 6, 6, 2, 3}) t.add("ROBOT_STATE", state(s), 0);
  const auto& s = t.channels().at("ROBOT_STATE");
  EXPECT_EQ(s.seq_gaps, 0);
  EXPECT_EQ(s.seq_resets, 2);
}

// A log's seq and receive times can be anything (a corrupt or crafted file; fuzz.log_reader
// found the overflow): the counts saturate instead of overflowing.
TEST(ChannelStats, ExtremeSeqsAndTimesSaturate) {
  ChannelStatsTable t;
  constexpr int64_t kMin = std::numeric_limits<int64_t>::min();
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  t.add("ROBOT_STATE", state(kMin), kMin);
  t.add("ROBOT_STATE", state(84), kMax);
  t.add("ROBOT_STATE", state(kMax), kMax);
  const auto& s = t.channels().at("ROBOT_STATE");
  EXPECT_EQ(s.seq_gaps, kMax);
  EXPECT_EQ(t.total_gaps(), kMax);
  EXPECT_EQ(t.duration_us(), kMax);
  EXPECT_GT(s.rate_hz(), 0.0);
}

TEST(ChannelStats, ForeignPayloadsHaveNoSeq) {
  ChannelStatsTable t;
  std::vector<uint8_t> foreign(40, 1);
  t.add("OTHER", foreign, 10);
  t.add("OTHER", foreign, 20);
  const auto& s = t.channels().at("OTHER");
  EXPECT_EQ(s.messages, 2);
  EXPECT_FALSE(s.has_seq);
  EXPECT_EQ(s.type, "");
}

}  // namespace
}  // namespace evoloco
