// evoloco-viewer next to a lockstep stack (simulator + controller over udpm, in a private
// network namespace), read by a Beast WebSocket client: the frames are the robot's own states
// (checked against the states this test receives from the bus), at the display rate, with the
// states in between dropped and counted.
#include <gtest/gtest.h>
#include <evoloco/robot_state_t.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <regex>

#include "core/archive/archive_file.h"
#include "core/transport/lcm_bus.h"
#include "tests/support/archive_fixture.h"
#include "tests/support/beast_client.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::read_text;
using testing::Subprocess;

const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0";

TEST(ViewerLive, FramesAreTheRobotsStatesAtTheDisplayRate) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  testing::ScratchDir dir("viewer-live");
  const fs::path archive = dir.path() / "archive.lcmbin";
  save_archive(archive, testing::random_trot_archive());

  // What the robot publishes, as this test sees it: seq -> base x, y, z.
  LcmBus bus({kUrl, ""});
  std::mutex mutex;
  std::map<int64_t, std::array<double, 3>> states;
  auto sub = bus.subscribe<robot_state_t>("ROBOT_STATE", [&](const robot_state_t& s, int64_t) {
    const std::lock_guard lock(mutex);
    states[s.seq] = {s.base_pos_world[0], s.base_pos_world[1], s.base_pos_world[2]};
  });
  sub.set_queue_capacity(100000);

  Subprocess viewer({testing::bin_path("evoloco-viewer").string(), "--viewer.port", "0",
                     "--viewer.rate_hz", "20", "--lcm.url", kUrl, "--archive", archive.string()},
                    dir.path() / "viewer.txt");
  int port = 0;
  ASSERT_TRUE(testing::eventually(
      [&] {
        std::smatch m;
        const auto text = read_text(dir.path() / "viewer.txt");
        if (!std::regex_search(text, m, std::regex(R"(serving http://127\.0\.0\.1:([0-9]+)/)")))
          return false;
        port = std::stoi(m[1]);
        return true;
      },
      10s))
      << read_text(dir.path() / "viewer.txt");
  Subprocess simulator({testing::bin_path("evoloco-simulator").string(), "--config",
                        testing::source_path("config/simulator.ini").string(), "--sim.mode",
                        "lockstep", "--lcm.url", kUrl},
                       dir.path() / "simulator.txt");
  Subprocess controller(
      {testing::bin_path("evoloco-controller").string(), "--config",
       testing::source_path("config/controller.ini").string(), "--control.mode", "lockstep",
       "--lcm.url", kUrl, "--archive", archive.string(), "--control.stand_up_s", "0.5",
       "--control.auto_stand", "true", "--control.state_timeout_ms", "1000"},
      dir.path() / "controller.txt");

  testing::WsClient ws(static_cast<uint16_t>(port));
  const auto hello = ws.read(10s);
  ASSERT_TRUE(hello);
  const auto h = nlohmann::json::parse(*hello);
  ASSERT_EQ(h.at("type"), "hello");
  EXPECT_EQ(h.at("config").at("robot").at("links").size(), 17u);
  int filled = 0;
  for (const auto& c : load_archive(archive).cells) filled += c.filled ? 1 : 0;
  EXPECT_EQ(h.at("config").at("archive").at("filled"), filled);

  std::vector<nlohmann::json> frames;
  bool stood = false;
  const auto end = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < end && (frames.size() < 40 || !stood)) {
    bus.handle_timeout_ms(0);
    const auto m = ws.read(2s);
    while (bus.handle_timeout_ms(0) > 0) {
    }
    if (!m) continue;
    const auto j = nlohmann::json::parse(*m);
    if (j.at("type") != "frame") continue;
    frames.push_back(j);
    const auto& f = j.at("frame");
    if (f.contains("status") && f.at("status").at("mode_name") == "stand") stood = true;
  }
  ASSERT_GE(frames.size(), 40u) << read_text(dir.path() / "viewer.txt");
  EXPECT_TRUE(stood) << "no frame showed the controller standing";
  // Let the last states reach this test's subscription too.
  for (int i = 0; i < 50; ++i) bus.handle_timeout_ms(10);

  int matched = 0;
  int64_t last_seq = -1;
  double last_t = -1;
  for (const auto& j : frames) {
    const auto& f = j.at("frame");
    const int64_t seq = f.at("seq");
    // Never back in time; equal when the lockstep robot re-sent an unanswered state (same seq).
    EXPECT_GE(seq, last_seq);
    EXPECT_GE(f.at("t").get<double>(), last_t);
    last_seq = seq;
    last_t = f.at("t");
    EXPECT_EQ(f.at("j").size(), 12u);
    const std::lock_guard lock(mutex);
    if (const auto it = states.find(seq); it != states.end()) {
      ++matched;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(f.at("base").at("p").at(k).get<double>(), it->second[k], 1e-4) << seq;
      }
    }
  }
  // Multicast reaches both; a few may be missing from the test's queue, not most.
  EXPECT_GE(matched, static_cast<int>(frames.size()) * 9 / 10);
  const auto& stats = frames.back().at("stats");
  EXPECT_GT(stats.at("dropped").get<int64_t>(), 0) << "a lockstep stack runs far above 20 Hz";
  EXPECT_EQ(stats.at("frames").get<int64_t>() + stats.at("dropped").get<int64_t>(),
            stats.at("states").get<int64_t>());
  std::printf(
      "viewer: %lld states, %lld frames, %lld dropped, %lld lost on the bus\n",
      static_cast<long long>(stats.at("states")), static_cast<long long>(stats.at("frames")),
      static_cast<long long>(stats.at("dropped")), static_cast<long long>(stats.at("lost")));

  const auto reply = testing::http_request(static_cast<uint16_t>(port), "/stats.json");
  EXPECT_EQ(reply.status, 200);
  EXPECT_GE(nlohmann::json::parse(reply.body).at("server").at("clients").get<int>(), 1);
  EXPECT_EQ(testing::http_request(static_cast<uint16_t>(port), "/", boost::beast::http::verb::post)
                .status,
            405);

  EXPECT_EQ(viewer.stop(), 0) << read_text(dir.path() / "viewer.txt");
  controller.stop();
  simulator.stop();
}

}  // namespace
}  // namespace evoloco
