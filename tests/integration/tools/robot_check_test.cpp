// evoloco-robot-check against the real simulator (conformant) and against fake_robot, a robot
// process that breaks one clause of the contract at a time (each must fail its row).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using namespace std::chrono_literals;
using testing::bin_path;
using testing::ScratchDir;
using testing::source_path;
using testing::Subprocess;

using testing::read_text;

struct CheckRun {
  int status = -1;
  std::string output;
};

// Runs the checker against whatever robot listens on suffix. The figures of a loaded CI machine
// are not what these tests are about: rate and watchdog upper-bound tolerances are wide (the
// watchdog lower bound stays exact, load cannot break it).
CheckRun run_checker(const ScratchDir& dir, const std::string& suffix,
                     const std::vector<std::string>& extra = {}) {
  const auto log = dir.path() / ("check" + suffix + ".txt");
  std::vector<std::string> argv;
  // The checker plays a real-time controller: as root (CI), give it SCHED_FIFO like the robot,
  // so a loaded machine does not starve it of the states it judges.
  if (::geteuid() == 0 && std::filesystem::exists("/usr/bin/chrt")) {
    argv = {"/usr/bin/chrt", "-f", "70"};
  }
  const std::vector<std::string> checker = {
      bin_path("evoloco-robot-check").string(), "--lcm.channel_suffix=" + suffix,
      "--check.robot=" + source_path("config/robots/anymal.ini").string(),
      "--check.rate_tolerance=0.5", "--check.watchdog_tolerance_ms=30"};
  argv.insert(argv.end(), checker.begin(), checker.end());
  argv.insert(argv.end(), extra.begin(), extra.end());
  Subprocess check(argv, log);
  CheckRun run;
  run.status = check.wait_for(120s).value_or(-1);
  run.output = read_text(log);
  return run;
}

TEST(RobotCheck, TheSimulatorIsConformant) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  ScratchDir dir("robot_check_sim");
  Subprocess sim({bin_path("evoloco-simulator").string(), "--config",
                  source_path("config/simulator.ini").string(), "--lcm.channel_suffix=_rcsim",
                  "--sim.report_period=0",
                  // As the demo runs it: at load 18 under SCHED_OTHER it stepped at 461 Hz and
                  // failed the rate check (+-50 %); refused without CAP_SYS_NICE, it runs on.
                  "--realtime.fifo_priority=80"},
                 dir.path() / "sim.txt");
  const CheckRun run = run_checker(dir, "_rcsim");
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("CONFORMANT: 18 checks, 0 failed"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("FAIL"), std::string::npos) << run.output;
  EXPECT_EQ(sim.stop(), 0) << read_text(dir.path() / "sim.txt");
}

// With a key on both sides: the authentication rows are added (unauthenticated, forged,
// tampered and replayed commands refused, counted and never applied) and everything passes.
TEST(RobotCheck, TheKeyedSimulatorRefusesEveryUnauthenticCommand) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  ScratchDir dir("robot_check_keyed");
  const std::string key = (dir.path() / "robot.key").string();
  Subprocess keygen({bin_path("evoloco-keygen").string(), "--out", key}, dir.path() / "kg.txt");
  ASSERT_EQ(keygen.wait_for(10s).value_or(-1), 0);
  Subprocess sim(
      {bin_path("evoloco-simulator").string(), "--config",
       source_path("config/simulator.ini").string(), "--lcm.channel_suffix=_rckey",
       "--sim.report_period=0", "--realtime.fifo_priority=80", "--security.key_file=" + key},
      dir.path() / "sim.txt");
  const CheckRun run = run_checker(dir, "_rckey", {"--security.key_file=" + key});
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("CONFORMANT: 23 checks, 0 failed"), std::string::npos) << run.output;
  for (const char* row : {"reject unauthenticated", "reject forged", "reject tampered",
                          "reject replayed (a good", "reject replayed (utime"}) {
    EXPECT_NE(run.output.find(std::string("PASS  ") + row), std::string::npos) << row << "\n"
                                                                               << run.output;
  }
  EXPECT_EQ(sim.stop(), 0) << read_text(dir.path() / "sim.txt");
}

TEST(RobotCheck, NoRobotFailsTheFirstRow) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  ScratchDir dir("robot_check_none");
  const auto log = dir.path() / "check.txt";
  Subprocess check({bin_path("evoloco-robot-check").string(), "--lcm.channel_suffix=_rcnone",
                    "--check.startup_timeout=0.5"},
                   log);
  EXPECT_EQ(check.wait_for(60s).value_or(-1), 1);
  EXPECT_NE(read_text(log).find("FAIL  state received"), std::string::npos) << read_text(log);
}

struct Flaw {
  std::string name;     // fake_robot's flaw
  std::string failing;  // the row that must fail ("" : none, the robot is conformant)
};

class FakeRobotCheck : public ::testing::TestWithParam<Flaw> {};

TEST_P(FakeRobotCheck, OnlyTheBrokenClauseFails) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  const Flaw& flaw = GetParam();
  ScratchDir dir("robot_check_fake");
  const std::string suffix = "_rc_" + flaw.name;
  Subprocess robot(
      {FAKE_ROBOT, source_path("config/robots/anymal.ini").string(), suffix, flaw.name},
      dir.path() / "robot.txt");
  const CheckRun run = run_checker(dir, suffix);
  if (flaw.failing.empty()) {
    EXPECT_EQ(run.status, 0) << run.output;
    EXPECT_EQ(run.output.find("FAIL"), std::string::npos) << run.output;
  } else {
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_NE(run.output.find("FAIL  " + flaw.failing), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("NOT CONFORMANT"), std::string::npos) << run.output;
  }
  EXPECT_EQ(robot.stop(), 0);
}

INSTANTIATE_TEST_SUITE_P(
    Flaws, FakeRobotCheck,
    ::testing::Values(Flaw{"none", ""}, Flaw{"no-watchdog", "watchdog trips"},
                      Flaw{"accept-out-of-order", "reject out-of-order"},
                      Flaw{"accept-nonfinite", "reject non-finite (NaN tau_ff)"},
                      Flaw{"repeat-seq", "state seq order"}, Flaw{"no-clamp", "torque clamp"}),
    [](const ::testing::TestParamInfo<Flaw>& info) {
      std::string n = info.param.name;
      for (char& c : n) c = c == '-' ? '_' : c;
      return n;
    });

}  // namespace
}  // namespace evoloco
