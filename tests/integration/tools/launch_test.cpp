// evoloco-launch with short configs: the simulator and controller started, their output
// prefixed, a clean stop on Ctrl-C; an exit stops the rest or restarts the process; a process
// ignoring SIGTERM is killed after the grace period; the exit status says what happened.
#include <gtest/gtest.h>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <cerrno>
#include <csignal>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "core/transport/lcm_bus.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using namespace std::chrono_literals;
using testing::bin_path;
using testing::ScratchDir;
using testing::source_path;
using testing::Subprocess;

using testing::read_text;

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

bool contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

// [simulator] and [controller] sections on channel suffix s, real time, no logger.
std::string stack_ini(const std::string& s, const std::string& extra = "") {
  return "[launch]\ngrace = 5\n"
         "[simulator]\nargs = --config " +
         source_path("config/simulator.ini").string() +
         " --sim.report_period=0 --lcm.channel_suffix=" + s + "\n[controller]\nargs = --config " +
         source_path("config/controller.ini").string() + " --lcm.channel_suffix=" + s +
         "\n[logger]\nrun = false\n" + extra;
}

std::vector<std::string> launch_argv(const std::filesystem::path& ini) {
  return {bin_path("evoloco-launch").string(), "--config", ini.string()};
}

// Every "started NAME (pid N)" of the output names a process that no longer exists.
void expect_no_children_left(const std::string& out) {
  const std::regex started(R"(started (\w+) \(pid (\d+)\))");
  int seen = 0;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), started);
       it != std::sregex_iterator(); ++it) {
    const pid_t pid = std::stoi((*it)[2]);
    errno = 0;
    EXPECT_TRUE(kill(pid, 0) != 0 && errno == ESRCH)
        << (*it)[1] << " pid " << pid << " still exists";
    ++seen;
  }
  EXPECT_GT(seen, 0) << out;
}

TEST(Launch, StartsTheStackPrefixesOutputAndStopsCleanlyOnCtrlC) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  ScratchDir dir("launch_stack");
  write_text(dir.path() / "stack.ini", stack_ini("_launch1"));
  const auto log = dir.path() / "out.txt";
  Subprocess launch(launch_argv(dir.path() / "stack.ini"), log);

  // The stack runs: states from the simulator, commands from the controller answering them.
  LcmBus bus({.url = "", .channel_suffix = "_launch1"});
  int64_t answered = -1;
  auto sub = bus.subscribe<robot_state_t>(
      "ROBOT_STATE", [&](const robot_state_t& s, int64_t) { answered = s.last_command_seq; });
  EXPECT_TRUE(testing::eventually(
      [&] {
        bus.handle_timeout_ms(5);
        return answered >= 0;
      },
      30s))
      << read_text(log);
  EXPECT_TRUE(testing::eventually(
      [&] { return contains(read_text(log), "controller | evoloco-controller: mode idle"); }, 30s))
      << read_text(log);

  launch.signal(SIGINT);  // Ctrl-C
  const auto status = launch.wait_for(30s);
  const std::string out = read_text(log);
  EXPECT_EQ(status, 0) << out;
  EXPECT_TRUE(contains(out, "simulator  | evoloco-simulator: anymal")) << out;
  EXPECT_TRUE(contains(out, "stop requested")) << out;
  EXPECT_TRUE(contains(out, "evoloco-launch: simulator  exit 0")) << out;
  EXPECT_TRUE(contains(out, "evoloco-launch: controller exit 0")) << out;
  // Every line the children wrote carries a name prefix.
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_TRUE(line.rfind("evoloco-launch: ", 0) == 0 || line.rfind("simulator  | ", 0) == 0 ||
                line.rfind("controller | ", 0) == 0)
        << line;
  }
  expect_no_children_left(out);
}

TEST(Launch, AFailingProcessStopsTheRestAndTheStatusSaysSo) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  ScratchDir dir("launch_fail");
  // The controller gets an unknown key: it exits 2 at start; the simulator must be stopped.
  std::string ini = stack_ini("_launch2");
  ini.replace(ini.find("--lcm.channel_suffix=_launch2\n[logger]"), 0, "--control.no_such_key=1 ");
  write_text(dir.path() / "fail.ini", ini);
  const auto log = dir.path() / "out.txt";
  Subprocess launch(launch_argv(dir.path() / "fail.ini"), log);
  const auto status = launch.wait_for(60s);
  const std::string out = read_text(log);
  EXPECT_EQ(status, 1) << out;
  EXPECT_TRUE(contains(out, "controller | evoloco-controller: error:")) << out;
  EXPECT_TRUE(contains(out, "controller ended (exit 2): stopping the others")) << out;
  EXPECT_TRUE(contains(out, "controller exit 2, restarts 0, FAILED")) << out;
  expect_no_children_left(out);
}

TEST(Launch, RestartsAProcessAsConfiguredThenGivesUp) {
  ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  ScratchDir dir("launch_restart");
  // A lockstep simulator with no controller ends with its timeout (status 3) after 0.2 s.
  write_text(dir.path() / "restart.ini",
             "[simulator]\nargs = --config " + source_path("config/simulator.ini").string() +
                 " --sim.mode=lockstep --lockstep.timeout_ms=200 --sim.report_period=0 "
                 "--lcm.channel_suffix=_launch3\non_exit = restart\nmax_restarts = 2\n"
                 "[controller]\nrun = false\n[logger]\nrun = false\n");
  const auto log = dir.path() / "out.txt";
  Subprocess launch(launch_argv(dir.path() / "restart.ini"), log);
  const auto status = launch.wait_for(60s);
  const std::string out = read_text(log);
  EXPECT_EQ(status, 1) << out;
  EXPECT_TRUE(contains(out, "simulator ended (exit 3): restart 1 of 2")) << out;
  EXPECT_TRUE(contains(out, "simulator ended (exit 3): restart 2 of 2")) << out;
  EXPECT_TRUE(contains(out, "simulator ended (exit 3) after 2 restarts")) << out;
  EXPECT_TRUE(contains(out, "simulator | evoloco-simulator: lockstep: no command answering"))
      << out;
}

TEST(Launch, AProcessIgnoringSigtermIsKilledAfterTheGracePeriod) {
  ScratchDir dir("launch_kill");
  const auto script = dir.path() / "stubborn.sh";
  write_text(script, "#!/bin/sh\ntrap '' TERM\necho ready\nwhile :; do sleep 0.05; done\n");
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  write_text(dir.path() / "kill.ini",
             "[launch]\ngrace = 0.5\nduration = 1\n[simulator]\nprogram = " + script.string() +
                 "\nargs =\n[controller]\nrun = false\n[logger]\nrun = false\n");
  const auto log = dir.path() / "out.txt";
  Subprocess launch(launch_argv(dir.path() / "kill.ini"), log);
  const auto status = launch.wait_for(30s);
  const std::string out = read_text(log);
  EXPECT_EQ(status, 3) << out;
  EXPECT_TRUE(contains(out, "simulator | ready")) << out;
  EXPECT_TRUE(contains(out, "simulator did not stop within 0.5 s of SIGTERM: SIGKILL")) << out;
  expect_no_children_left(out);
}

TEST(Launch, BadConfigurationIsAUsageError) {
  ScratchDir dir("launch_bad");
  write_text(dir.path() / "bad.ini", "[controller]\non_exit = sometimes\n");
  const auto log = dir.path() / "out.txt";
  Subprocess launch(launch_argv(dir.path() / "bad.ini"), log);
  EXPECT_EQ(launch.wait_for(30s), 2) << read_text(log);
  EXPECT_TRUE(contains(read_text(log), "controller.on_exit")) << read_text(log);
}

}  // namespace
}  // namespace evoloco
