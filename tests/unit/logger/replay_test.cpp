#include "logger/replay.h"

#include <gtest/gtest.h>

#include "logger/log_writer.h"
#include "logger/run_info.h"
#include "tests/support/subprocess.h"
#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;

fs::path write_log(const fs::path& dir, int states) {
  LogWriterOptions o;
  o.dir = dir;
  const char* argv[] = {"replay_test"};
  LogWriter w(o, make_run_info("replay_test", 1, argv));
  const auto cmd = testing::encode(testing::make_sample_messages(1).joint_command);
  for (int k = 0; k < states; ++k) {
    w.write("ROBOT_STATE", testing::encode(testing::make_robot_state(k, 2)), 1000 * k);
    w.write("ROBOT_COMMAND", cmd, 1000 * k + 500);
  }
  return w.files().front();
}

struct Received {
  std::vector<int64_t> state_seqs;
  int commands = 0;
  int run_infos = 0;
};

TEST(Replay, PublishesEveryAcceptedEventOnTheBus) {
  testing::ScratchDir dir("replay");
  const fs::path log = write_log(dir.path(), 50);
  LcmBus bus({"memq://", ""});
  Received got;
  auto s1 = bus.subscribe<robot_state_t>(
      "ROBOT_STATE", [&](const robot_state_t& m, int64_t) { got.state_seqs.push_back(m.seq); });
  auto s2 = bus.subscribe<joint_command_t>(
      "ROBOT_COMMAND", [&](const joint_command_t&, int64_t) { ++got.commands; });
  auto s3 = bus.subscribe<run_info_t>("EVOLOCO_RUN_INFO",
                                      [&](const run_info_t&, int64_t) { ++got.run_infos; });
  for (auto* s : {&s1, &s2, &s3}) s->set_queue_capacity(1000);
  const ReplayResult r = replay_log(log, bus, {0.0, ChannelFilter(".*", "ROBOT_COMMAND")});
  EXPECT_EQ(r.published, 51);
  EXPECT_EQ(r.skipped, 50);
  EXPECT_FALSE(r.error);
  while (bus.handle_timeout_ms(0) > 0) {
  }
  ASSERT_EQ(got.state_seqs.size(), 50u);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(got.state_seqs[static_cast<size_t>(k)], k);
  EXPECT_EQ(got.commands, 0);
  EXPECT_EQ(got.run_infos, 1);
}

TEST(Replay, StopsAtACorruptEventAndSaysWhere) {
  testing::ScratchDir dir("replay");
  const fs::path log = write_log(dir.path(), 10);
  fs::resize_file(log, fs::file_size(log) - 3);
  LcmBus bus({"memq://", ""});
  const ReplayResult r = replay_log(log, bus, {0.0, ChannelFilter()});
  EXPECT_EQ(r.published, 20);  // run info + 10 states + 9 commands
  ASSERT_TRUE(r.error);
  EXPECT_NE(r.error->find("byte offset"), std::string::npos);
}

TEST(Replay, ChannelSuffixOfTheBusIsAppended) {
  testing::ScratchDir dir("replay");
  const fs::path log = write_log(dir.path(), 3);
  LcmBus bus({"memq://", "_b"});
  int n = 0;
  auto sub =
      bus.subscribe<robot_state_t>("ROBOT_STATE", [&](const robot_state_t&, int64_t) { ++n; });
  replay_log(log, bus, {0.0, ChannelFilter("ROBOT_STATE")});
  while (bus.handle_timeout_ms(0) > 0) {
  }
  EXPECT_EQ(n, 3);
}

}  // namespace
}  // namespace evoloco
