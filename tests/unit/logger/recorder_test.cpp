#include "logger/recorder.h"

#include <gtest/gtest.h>

#include "logger/log_reader.h"
#include "logger/run_info.h"
#include "tests/support/subprocess.h"
#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

RecorderOptions options(const fs::path& dir, size_t slots = 64) {
  RecorderOptions o{ChannelFilter(), slots, 2048, 20, {}};
  o.writer.dir = dir;
  o.writer.name = "rec";
  return o;
}

run_info_t info() {
  const char* argv[] = {"recorder_test"};
  return make_run_info("evoloco-logger", 1, argv);
}

std::vector<std::string> channels_in(const fs::path& file) {
  LogReader r(file);
  std::vector<std::string> out;
  while (auto ev = r.next()) out.push_back(ev->channel);
  EXPECT_FALSE(r.error());
  return out;
}

TEST(Recorder, RecordsEveryMessageOfAnLcmBusInOrder) {
  testing::ScratchDir dir("recorder");
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  Recorder rec(options(dir.path(), 1024), info());  // holds the whole burst
  rec.start(lcm);
  for (int64_t k = 0; k < 300; ++k) {
    const auto bytes = testing::encode(testing::make_robot_state(k, 1));
    lcm.publish("ROBOT_STATE", bytes.data(), static_cast<unsigned>(bytes.size()));
    if (k % 100 == 0) {
      const auto s = testing::encode(testing::make_sample_messages(1).controller_status);
      lcm.publish("CONTROLLER_STATUS", s.data(), static_cast<unsigned>(s.size()));
    }
  }
  ASSERT_TRUE(testing::eventually([&] { return rec.written() == 303; }, 5000ms))
      << rec.written() << " written, " << rec.dropped() << " dropped";
  rec.stop();
  const auto& st = rec.stats().channels().at("ROBOT_STATE");
  EXPECT_EQ(st.messages, 300);
  EXPECT_EQ(st.seq_gaps, 0);
  EXPECT_EQ(st.dropped, 0);
  EXPECT_EQ(rec.stats().channels().at("CONTROLLER_STATUS").messages, 3);
  ASSERT_EQ(rec.files().size(), 1u);
  LogReader r(rec.files().front());
  auto first = r.next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->channel, kRunInfoChannel);
  int64_t expected_seq = 0;
  while (auto ev = r.next()) {
    if (ev->channel != "ROBOT_STATE") continue;
    robot_state_t s;
    ASSERT_GT(s.decode(ev->data.data(), 0, static_cast<int>(ev->data.size())), 0);
    EXPECT_EQ(s.seq, expected_seq++);
  }
  EXPECT_EQ(expected_seq, 300);
}

TEST(Recorder, FullBufferDropsAndCountsInsteadOfWaiting) {
  testing::ScratchDir dir("recorder");
  Recorder rec(options(dir.path(), 4), info());
  // No writer running: the ring takes 4, the other 6 are dropped at once.
  for (int64_t k = 0; k < 10; ++k) {
    rec.ingest("ROBOT_STATE", testing::encode(testing::make_robot_state(k, 1)), k);
  }
  EXPECT_EQ(rec.dropped(), 6);
  EXPECT_EQ(rec.stats().channels().at("ROBOT_STATE").dropped, 6);
  EXPECT_EQ(rec.stats().channels().at("ROBOT_STATE").messages, 10);
  EXPECT_EQ(rec.stats().channels().at("ROBOT_STATE").seq_gaps, 0);  // the bus lost nothing
  rec.stop();
  EXPECT_EQ(channels_in(rec.files().front()).size(), 5u);  // run info + 4
}

TEST(Recorder, FilterSkipsChannelsAndStatsCountGapsOnTheBus) {
  testing::ScratchDir dir("recorder");
  auto o = options(dir.path());
  o.filter = ChannelFilter("ROBOT_.*", "ROBOT_COMMAND");
  Recorder rec(o, info());
  rec.start_writer();
  const auto s = testing::make_sample_messages(2);
  for (const int64_t k : {0, 1, 2, 6, 7}) {  // 3 lost on the bus
    rec.ingest("ROBOT_STATE", testing::encode(testing::make_robot_state(k, 1)), k);
    rec.ingest("ROBOT_COMMAND", testing::encode(s.joint_command), k);
    rec.ingest("POLICY_SELECT", testing::encode(s.policy_select), k);
  }
  rec.stop();
  EXPECT_EQ(rec.stats().channels().size(), 1u);
  EXPECT_EQ(rec.stats().channels().at("ROBOT_STATE").seq_gaps, 3);
  EXPECT_EQ(rec.ignored_messages(), 10);
  const auto ch = channels_in(rec.files().front());
  EXPECT_EQ(std::count(ch.begin(), ch.end(), "ROBOT_STATE"), 5);
  EXPECT_EQ(ch.size(), 6u);
}

TEST(Recorder, ANewArchiveIdIsRecordedInTheRunInfo) {
  testing::ScratchDir dir("recorder");
  Recorder rec(options(dir.path()), info());
  const auto s = testing::make_sample_messages(3);
  rec.ingest("EVOLOCO_ARCHIVE", testing::encode(s.archive), 1);
  rec.ingest("EVOLOCO_ARCHIVE", testing::encode(s.archive), 2);  // same id: nothing new
  rec.stop();
  LogReader r(rec.files().front());
  std::vector<run_info_t> infos;
  while (auto ev = r.next()) {
    if (ev->channel != kRunInfoChannel) continue;
    run_info_t i;
    ASSERT_GT(i.decode(ev->data.data(), 0, static_cast<int>(ev->data.size())), 0);
    infos.push_back(i);
  }
  ASSERT_EQ(infos.size(), 2u);
  EXPECT_EQ(entry(infos[0], "archive_id"), "");
  EXPECT_EQ(entry(infos[1], "archive_id"), s.archive.archive_id);
}

}  // namespace
}  // namespace evoloco

namespace evoloco {
namespace {

TEST(Recorder, RunInfoOfOtherProcessesIsMergedIntoTheLoggersOwn) {
  testing::ScratchDir dir("recorder");
  auto o = options(dir.path());
  o.writer.rotate_bytes = 4000;
  Recorder rec(o, info());
  run_info_t sim{};
  sim.process = "evoloco-simulator";
  sim.version = "0.1.0 (git x)";
  set_entry(sim, "config:config/simulator.ini", "[sim]\nmode = lockstep\n");
  rec.ingest("EVOLOCO_RUN_INFO", testing::encode(sim), 1);
  for (int64_t k = 0; k < 10; ++k) {  // enough for a second file
    rec.ingest("ROBOT_STATE", testing::encode(testing::make_robot_state(k, 1)), k);
  }
  rec.stop();
  ASSERT_GE(rec.files().size(), 2u);
  LogReader r(rec.files().back());
  auto first = r.next();
  ASSERT_TRUE(first);
  run_info_t i;
  ASSERT_GT(i.decode(first->data.data(), 0, static_cast<int>(first->data.size())), 0);
  EXPECT_EQ(i.process, "evoloco-logger");
  EXPECT_EQ(entry(i, "evoloco-simulator/version"), "0.1.0 (git x)");
  EXPECT_EQ(entry(i, "evoloco-simulator/config:config/simulator.ini"), "[sim]\nmode = lockstep\n");
}

}  // namespace
}  // namespace evoloco
