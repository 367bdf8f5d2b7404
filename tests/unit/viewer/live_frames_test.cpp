#include "viewer/live_frames.h"

#include <gtest/gtest.h>

#include <thread>

namespace evoloco {
namespace {

robot_state_t state(int64_t seq) {
  robot_state_t s{};
  s.utime = seq * 1000;
  s.seq = seq;
  s.num_joints = 1;
  s.joint_names = {"j"};
  s.q = s.qd = s.tau = {0.1};
  s.base_quat_world[0] = 1;
  return s;
}

nlohmann::json parse(const std::optional<std::string>& m) {
  EXPECT_TRUE(m.has_value());
  return m ? nlohmann::json::parse(*m) : nlohmann::json();
}

TEST(LiveFrames, SendsTheNewestStateAndCountsTheOnesInBetweenAsDropped) {
  LiveFrames live(nlohmann::json{{"links", nlohmann::json::array()}}, 30);
  EXPECT_FALSE(live.take_frame());
  for (int64_t i = 1; i <= 100; ++i) live.on_state(state(i));
  const auto m = parse(live.take_frame());
  EXPECT_EQ(m.at("type"), "frame");
  EXPECT_EQ(m.at("frame").at("seq"), 100);
  EXPECT_EQ(m.at("stats").at("states"), 100);
  EXPECT_EQ(m.at("stats").at("dropped"), 99);
  EXPECT_EQ(m.at("stats").at("frames"), 1);
  EXPECT_FALSE(live.take_frame()) << "nothing new";
  live.on_state(state(101));
  EXPECT_EQ(parse(live.take_frame()).at("stats").at("dropped"), 99);
  const auto c = live.counters();
  EXPECT_EQ(c.frames + c.dropped, c.states);
  EXPECT_EQ(c.lost, 0);
}

TEST(LiveFrames, CountsSeqGapsAsLostOnTheBus) {
  LiveFrames live(nlohmann::json::object(), 30);
  live.on_state(state(1));
  live.on_state(state(5));  // 2, 3, 4 never arrived
  live.on_state(state(2));  // a restarted robot: not a gap
  live.on_state(state(3));
  EXPECT_EQ(live.counters().lost, 3);
}

TEST(LiveFrames, FramesCarryTheNewestReferenceAndStatus) {
  LiveFrames live(nlohmann::json::object(), 30);
  controller_status_t s{};
  s.mode = controller_status_t::MODE_STAND;
  live.on_status(s);
  live.on_state(state(1));
  const auto f = parse(live.take_frame()).at("frame");
  EXPECT_EQ(f.at("status").at("mode_name"), "stand");
  EXPECT_FALSE(f.contains("ref"));
}

TEST(LiveFrames, AnArchiveIsSentOncePerId) {
  LiveFrames live(nlohmann::json::object(), 30);
  EXPECT_FALSE(live.take_archive());
  archive_t a{};
  a.archive_id = "one";
  a.num_cells = 1;
  a.cells.resize(1);
  a.cells[0].filled = true;
  live.on_archive(a);
  const auto m = parse(live.take_archive());
  EXPECT_EQ(m.at("archive").at("id"), "one");
  EXPECT_EQ(nlohmann::json::parse(live.hello()).at("config").at("archive").at("id"), "one");
  live.on_archive(a);
  EXPECT_FALSE(live.take_archive());
}

TEST(LiveFrames, BusThreadAndPageThreadTogether) {
  LiveFrames live(nlohmann::json::object(), 30);
  std::thread bus([&] {
    for (int64_t i = 1; i <= 20000; ++i) live.on_state(state(i));
  });
  int64_t frames = 0, last_seq = 0;
  while (true) {
    if (const auto m = live.take_frame()) {
      const auto seq = nlohmann::json::parse(*m).at("frame").at("seq").get<int64_t>();
      EXPECT_GT(seq, last_seq);  // never an older state after a newer one
      last_seq = seq;
      ++frames;
      if (seq == 20000) break;
    }
  }
  bus.join();
  const auto c = live.counters();
  EXPECT_EQ(c.states, 20000);
  EXPECT_EQ(c.frames, frames);
  EXPECT_EQ(c.frames + c.dropped, c.states);
}

}  // namespace
}  // namespace evoloco
