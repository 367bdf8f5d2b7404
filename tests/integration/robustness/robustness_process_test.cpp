// evoloco-robustness end to end on a small evolved archive: a CI-sized subset (6 cells, 2
// scenarios, both loops), checked against evoloco-track on the same cells.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using namespace std::chrono_literals;
using testing::Subprocess;

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream f(path);
  EXPECT_TRUE(f.good()) << path;
  return nlohmann::json::parse(f);
}

class RobustnessProcess : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<testing::ScratchDir>("robustness");
    // Seeded, budget by evaluations: the same archive on every run and thread count.
    Subprocess evolver({testing::bin_path("evoloco-evolver").string(), "--config",
                        testing::source_path("config/evolver/trot.ini").string(), "--seed", "1",
                        "--budget-evals", "40000", "--threads", "2", "--out",
                        (dir_->path() / "evolved").string(), "--no-lcm", "--quiet"},
                       dir_->path() / "evolver.log");
    ASSERT_EQ(evolver.wait_for(300s).value_or(-1), 0);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::string archive() { return (dir_->path() / "evolved" / "archive.lcmbin").string(); }
  static inline std::unique_ptr<testing::ScratchDir> dir_;
};

TEST_F(RobustnessProcess, SubsetWritesOneEntryPerScenarioAndLoopAndItsNominalIsEvolocoTrack) {
  const std::string cells = "0 30 60 90 120 150";
  const auto out = dir_->path() / "suite";
  Subprocess suite({testing::bin_path("evoloco-robustness").string(), "--config",
                    testing::source_path("config/track.ini").string(), "--archive", archive(),
                    "--out", out.string(), "--cells", cells, "--scenarios", "nominal payload_6kg",
                    "--loop", "both", "--threads", "2"},
                   dir_->path() / "suite.log");
  ASSERT_EQ(suite.wait_for(300s).value_or(-1), 0) << testing::read_text(dir_->path() / "suite.log");
  const std::string log = testing::read_text(dir_->path() / "suite.log");
  EXPECT_NE(log.find("| payload_6kg |"), std::string::npos) << log;

  const nlohmann::json doc = read_json(out / "robustness.json");
  ASSERT_EQ(doc["scenarios"].size(), 4u);
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& s : doc["scenarios"]) {
    seen.insert({s["name"].get<std::string>(), s["loop"].get<std::string>()});
    EXPECT_EQ(s["cells"], 6);
    EXPECT_GE(s["survived"].get<int>(), 0);
    EXPECT_LE(s["survived"].get<int>(), 6);
    EXPECT_EQ(s["survived"].get<int>() + static_cast<int>(s["fell"].size()), 6);
    EXPECT_GE(s["median_position_error_ratio"].get<double>(), 0.0);
    EXPECT_GE(s["median_heading_error_deg"].get<double>(), 0.0);
  }
  const std::set<std::pair<std::string, std::string>> expected{{"nominal", "open"},
                                                               {"nominal", "closed"},
                                                               {"payload_6kg", "open"},
                                                               {"payload_6kg", "closed"}};
  EXPECT_EQ(seen, expected);

  // The nominal open-loop row is what evoloco-track measures on the same cells.
  const auto track_out = dir_->path() / "track";
  Subprocess track({testing::bin_path("evoloco-track").string(), "--config",
                    testing::source_path("config/track.ini").string(), "--archive", archive(),
                    "--out", track_out.string(), "--cells", cells, "--threads", "2"},
                   dir_->path() / "track.log");
  ASSERT_EQ(track.wait_for(300s).value_or(-1), 0);
  const nlohmann::json t = read_json(track_out / "tracking.json");
  const nlohmann::json& nominal_open = doc["scenarios"][0];
  ASSERT_EQ(nominal_open["name"], "nominal");
  ASSERT_EQ(nominal_open["loop"], "open");
  EXPECT_EQ(nominal_open["survived"], t["tracked"]);
  EXPECT_NEAR(nominal_open["median_position_error_ratio"].get<double>(),
              t["median_position_error_ratio"].get<double>(), 1e-4);
  EXPECT_NEAR(nominal_open["median_heading_error_deg"].get<double>(),
              t["median_heading_error_deg"].get<double>(), 1e-3);
}

TEST_F(RobustnessProcess, AnUnknownScenarioIsAnErrorNamingTheOption) {
  Subprocess suite({testing::bin_path("evoloco-robustness").string(), "--archive", archive(),
                    "--out", (dir_->path() / "bad").string(), "--scenarios", "nominal earthquake"},
                   dir_->path() / "bad.log");
  EXPECT_NE(suite.wait_for(60s).value_or(0), 0);
  const std::string log = testing::read_text(dir_->path() / "bad.log");
  EXPECT_NE(log.find("scenarios"), std::string::npos) << log;
  EXPECT_NE(log.find("earthquake"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir_->path() / "bad" / "robustness.json"));
}

TEST_F(RobustnessProcess, ClosedLoopEndsNearerItsPlanThanOpenLoopAfterAPush) {
  // 100 N sideways for 0.1 s at 5 s into the walk; the walk ends at 6.5 s (this small archive's
  // own plans fall at 6.7-8 s). The track scheme holds the robot on the plan: it must end
  // nearer it than open loop, whose joint springs keep the displacement a push leaves.
  const auto out = dir_->path() / "push";
  std::vector<std::string> args{testing::bin_path("evoloco-robustness").string(),
                                "--config",
                                testing::source_path("config/track.ini").string(),
                                "--archive",
                                archive(),
                                "--out",
                                out.string()};
  args.insert(args.end(), {"--cells", "0 60 120", "--scenarios", "push_100N_left", "--loop", "both",
                           "--walk_s", "6.5", "--reference.closed_loop_scheme", "track",
                           "--threads", "2", "--trace", "true"});
  Subprocess suite(args, dir_->path() / "push.log");
  ASSERT_EQ(suite.wait_for(300s).value_or(-1), 0) << testing::read_text(dir_->path() / "push.log");
  const nlohmann::json doc = read_json(out / "robustness.json");
  ASSERT_EQ(doc["scenarios"].size(), 2u);
  double open_ratio = -1, closed_ratio = -1;
  for (const auto& s : doc["scenarios"]) {
    if (s["loop"] == "open") open_ratio = s["median_position_error_ratio"].get<double>();
    if (s["loop"] == "closed") {
      closed_ratio = s["median_position_error_ratio"].get<double>();
      EXPECT_EQ(s["survived"], 3) << "closed loop fell after the push";
    }
  }
  ASSERT_GE(open_ratio, 0);
  ASSERT_GE(closed_ratio, 0);
  EXPECT_LT(closed_ratio, 0.5 * open_ratio) << "open " << open_ratio << ", closed " << closed_ratio;

  // --trace: one file per walk under trace/SCENARIO-LOOP; a closed-loop walk that stayed up
  // has a row every 10 ms to its end.
  for (const std::string loop : {"open", "closed"}) {
    for (const std::string cell : {"000", "060", "120"}) {
      const auto trace = out / "trace" / ("push_100N_left-" + loop) / ("cell_" + cell + ".csv");
      std::ifstream f(trace);
      ASSERT_TRUE(f.good()) << trace;
      std::string line;
      std::getline(f, line);
      EXPECT_EQ(line.rfind("t_s,ref_x,", 0), 0u) << trace;
      int rows = 0;
      double last_t = -1;
      while (std::getline(f, line)) {
        ++rows;
        last_t = std::stod(line.substr(0, line.find(',')));
      }
      if (loop == "closed") {
        EXPECT_GE(rows, 640) << trace;
        EXPECT_GT(last_t, 6.4) << trace;
      }
    }
  }
}

}  // namespace
}  // namespace evoloco
