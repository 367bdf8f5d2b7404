// The viewer in a real browser (headless Chromium, software WebGL):
//  - the replay page of a short lockstep run (simulator + controller + logger), written by
//    `evoloco-log view`, reports on <body> what it loaded, checked against the log itself;
//  - the live page of evoloco-viewer next to a running lockstep stack shows frames arriving.
// A screenshot of each goes to $EVOLOCO_FIGURES_DIR (build/figures under ctest).
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <set>
#include <thread>

#include "core/archive/archive_file.h"
#include "core/transport/lcm_bus.h"
#include "logger/log_reader.h"
#include "tests/integration/viewer/browser.h"
#include "tests/support/archive_fixture.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::read_text;
using testing::Subprocess;

const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0";

// The number of links in the robot's URDF, read here with urdfdom, not through the viewer.
int urdf_link_count() {
  const auto model =
      urdf::parseURDFFile(testing::source_path("config/robots/anymal.urdf").string());
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  return static_cast<int>(links.size());
}

int filled_cells(const fs::path& archive) {
  int n = 0;
  for (const auto& c : load_archive(archive).cells) n += c.filled ? 1 : 0;
  return n;
}

std::vector<std::string> controller_args(const fs::path& archive) {
  return {testing::bin_path("evoloco-controller").string(), "--config",
          testing::source_path("config/controller.ini").string(), "--control.mode", "lockstep",
          "--lcm.url", kUrl, "--archive", archive.string(), "--control.stand_up_s", "0.5",
          "--control.auto_stand", "true",
          // This 2-core machine is shared: a starved simulator must not look like a dead one.
          "--control.state_timeout_ms", "1000"};
}

void walk(LcmBus& bus, int cell) {
  policy_select_t m{};
  m.command = policy_select_t::COMMAND_WALK;
  m.cell = cell;
  for (int i = 0; i < 3; ++i) bus.publish("POLICY_SELECT", m);
}

class ViewerBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!testing::chromium()) {
      GTEST_SKIP() << "chromium is not installed (scripts/setup installs Debian's chromium): "
                      "the browser tests are skipped";
    }
    ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
    save_archive(archive, testing::random_trot_archive());
  }
  testing::ScratchDir dir{"viewer-browser"};
  fs::path archive = dir.path() / "archive.lcmbin";
};

TEST_F(ViewerBrowser, ReplayOfALockstepRunReportsWhatTheLogHolds) {
  // A short lockstep run: stand up, then walk a cell, until the simulator's 3 s are over.
  const fs::path logs = dir.path() / "logs";
  Subprocess logger({testing::bin_path("evoloco-logger").string(), "--out", logs.string(),
                     "--log.name", "run", "--lcm.url", kUrl},
                    dir.path() / "logger.txt");
  ASSERT_TRUE(testing::eventually(
      [&] { return read_text(dir.path() / "logger.txt").find("recording") != std::string::npos; },
      10s))
      << read_text(dir.path() / "logger.txt");
  Subprocess controller(controller_args(archive), dir.path() / "controller.txt");
  Subprocess simulator({testing::bin_path("evoloco-simulator").string(), "--config",
                        testing::source_path("config/simulator.ini").string(), "--sim.mode",
                        "lockstep", "--sim.duration", "3.0", "--lcm.url", kUrl},
                       dir.path() / "simulator.txt");
  ASSERT_TRUE(testing::eventually(
      [&] {
        return read_text(dir.path() / "controller.txt").find("mode stand\n") != std::string::npos;
      },
      30s))
      << read_text(dir.path() / "controller.txt");
  LcmBus bus({kUrl, ""});
  walk(bus, 90);
  ASSERT_EQ(simulator.wait_for(60s).value_or(-1), 0) << read_text(dir.path() / "simulator.txt");
  std::this_thread::sleep_for(500ms);  // the logger flushes every 100 ms
  controller.stop();
  ASSERT_EQ(logger.stop(5s), 0) << read_text(dir.path() / "logger.txt");
  fs::path log;
  for (const auto& e : fs::directory_iterator(logs)) {
    if (e.path().extension() == ".lcmlog") log = e.path();
  }
  ASSERT_FALSE(log.empty());

  // What the log holds, read here: the robot states' times.
  std::vector<double> times;
  {
    LogReader reader(log);
    robot_state_t s;
    while (const auto e = reader.next()) {
      if (e->channel != "ROBOT_STATE") continue;
      ASSERT_EQ(s.decode(e->data.data(), 0, static_cast<int>(e->data.size())),
                static_cast<int>(e->data.size()));
      times.push_back(s.utime * 1e-6);
    }
    ASSERT_FALSE(reader.error()) << *reader.error();
  }
  ASSERT_GT(times.size(), 2000u);  // 3 s at 1 kHz, less what came before the logger
  // At 30 frames per second of log time: one frame per 1/30 s bin that holds a state, plus the
  // run's last state when it is not the first of its bin.
  const double rate = 30;
  std::set<long long> bins;
  for (const double t : times)
    bins.insert(static_cast<long long>(std::floor((t - times[0]) * rate + 1e-9)));
  size_t expected_frames = bins.size();
  const double last = times.back();
  if (times.size() > 1 && std::floor((last - times[0]) * rate + 1e-9) ==
                              std::floor((times[times.size() - 2] - times[0]) * rate + 1e-9)) {
    ++expected_frames;
  }

  const fs::path page = dir.path() / "replay.html";
  Subprocess view({testing::bin_path("evoloco-log").string(), "view", log.string(), "--out",
                   page.string(), "--archive", archive.string(), "--robot",
                   testing::source_path("config/robots/anymal.ini").string()},
                  dir.path() / "view.txt");
  ASSERT_EQ(view.wait_for(60s).value_or(-1), 0) << read_text(dir.path() / "view.txt");
  std::printf("%s", read_text(dir.path() / "view.txt").c_str());

  const auto run = testing::dump_dom("file://" + page.string(), 3000, dir.path());
  ASSERT_EQ(run.status, 0) << run.output.substr(0, 4000);
  const auto data = testing::body_data(run.output);
  ASSERT_FALSE(data.empty()) << run.output.substr(0, 4000);
  EXPECT_EQ(data.count("data-error"), 0u) << data.at("data-error");
  EXPECT_EQ(data.at("data-mode"), "replay");
  EXPECT_EQ(data.at("data-ready"), "1") << "nothing was drawn";
  EXPECT_EQ(std::stoi(data.at("data-links")), urdf_link_count());
  EXPECT_EQ(std::stoul(data.at("data-frames")), expected_frames);
  EXPECT_NEAR(std::stod(data.at("data-first-time")), times.front(), 1e-6);
  EXPECT_NEAR(std::stod(data.at("data-last-time")), last, 1e-6);
  EXPECT_NEAR(std::stod(data.at("data-last-time")) - std::stod(data.at("data-first-time")),
              (expected_frames - 1) / rate, 2 / rate);
  EXPECT_EQ(std::stoi(data.at("data-cells")), filled_cells(archive));

  const fs::path png = testing::figures_dir() / "viewer-replay.png";
  EXPECT_EQ(testing::screenshot_when("file://" + page.string() + "?t=2.2",
                                     "document.body.dataset.ready === '1'", png, 60s, dir.path()),
            "");
  EXPECT_TRUE(fs::exists(png) && fs::file_size(png) > 10000) << png;
  std::printf("replay screenshot: %s\n", png.c_str());
}

TEST_F(ViewerBrowser, LivePageShowsARunningLockstepStack) {
  Subprocess viewer({testing::bin_path("evoloco-viewer").string(), "--viewer.port", "0",
                     "--lcm.url", kUrl, "--archive", archive.string()},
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
  Subprocess controller(controller_args(archive), dir.path() / "controller.txt");
  ASSERT_TRUE(testing::eventually(
      [&] {
        return read_text(dir.path() / "controller.txt").find("mode stand\n") != std::string::npos;
      },
      30s))
      << read_text(dir.path() / "controller.txt");

  const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/";
  const auto run = testing::dump_dom(url, 4000, dir.path());
  ASSERT_EQ(run.status, 0) << run.output.substr(0, 4000);
  const auto data = testing::body_data(run.output);
  ASSERT_FALSE(data.empty()) << run.output.substr(0, 4000);
  EXPECT_EQ(data.count("data-error"), 0u) << data.at("data-error");
  EXPECT_EQ(data.at("data-mode"), "live");
  EXPECT_EQ(data.at("data-connected"), "1");
  EXPECT_EQ(std::stoi(data.at("data-links")), urdf_link_count());
  EXPECT_GT(std::stoi(data.at("data-frames")), 0) << "no frame arrived";
  EXPECT_GT(std::stod(data.at("data-last-time")), 0.0);
  EXPECT_EQ(std::stoi(data.at("data-cells")), filled_cells(archive));
  // The viewer received the robot's states and dropped the ones between frames.
  EXPECT_GT(std::stoll(data.at("data-bus-states")), std::stoll(data.at("data-frames")));

  const fs::path png = testing::figures_dir() / "viewer-live.png";
  EXPECT_EQ(
      testing::screenshot_when(
          url, "document.body.dataset.ready === '1' && Number(document.body.dataset.frames) > 20",
          png, 60s, dir.path()),
      "");
  EXPECT_TRUE(fs::exists(png) && fs::file_size(png) > 10000) << png;
  std::printf("live screenshot: %s\n", png.c_str());
  EXPECT_EQ(viewer.stop(), 0) << read_text(dir.path() / "viewer.txt");
  controller.stop();
  simulator.stop();
}

}  // namespace
}  // namespace evoloco
