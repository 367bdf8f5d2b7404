// The kill matrix on the real stack under the real launcher, inside a private network
// namespace: while walking in real time, kill -9 of simulator, controller, logger and launcher
// in turn. Asserted: each death is noticed and flagged where it must be (stale state at the
// controller, watchdog damping at the robot), the launcher restarts what its config says, the
// robot stands and walks again on request, the killed logger's log reads to its last complete
// event, and a killed launcher leaves no child running. Detection times are printed and
// measured by evoloco-fault-bench --kill (docs/results.md), not asserted.
#include "tools/faults/kill_matrix.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using namespace std::chrono_literals;

std::string evolve_archive(const testing::ScratchDir& dir) {
  const auto out = dir.path() / "evolved";
  testing::Subprocess evolver(
      {testing::bin_path("evoloco-evolver").string(), "--config",
       testing::source_path("config/evolver/trot.ini").string(), "--seed", "1", "--budget-evals",
       "40000", "--threads", "2", "--out", out.string(), "--no-lcm", "--quiet"},
      dir.path() / "evolver.log");
  EXPECT_EQ(evolver.wait_for(300s).value_or(-1), 0);
  return (out / "archive.lcmbin").string();
}

const KillResult* find(const KillRun& run, const std::string& target) {
  for (const auto& r : run.results)
    if (r.target == target) return &r;
  return nullptr;
}

TEST(KillMatrix, EveryDeathIsNoticedRestartedOrCleanedUp) {
  ASSERT_TRUE(testing::udpm_available());
  testing::ScratchDir dir("kill-matrix");
  KillOptions o;
  o.bin_dir = testing::bin_path("evoloco-launch").parent_path();
  o.source_dir = testing::source_path("");
  o.work_dir = dir.path();
  o.archive = evolve_archive(dir);
  ASSERT_TRUE(std::filesystem::exists(o.archive));
  o.walk_s = 1.5;
  o.fifo_priority = 80;  // as the demo; refused without CAP_SYS_NICE, and the run goes on
  const KillRun run = run_kill_matrix(o);
  std::printf("%s", kill_table(run).c_str());
  ASSERT_EQ(run.error, "") << testing::read_text(run.launcher_log);
  ASSERT_EQ(run.results.size(), 4u);
  const std::string launcher_log = testing::read_text(run.launcher_log);

  const KillResult* sim = find(run, "simulator");
  ASSERT_TRUE(sim && sim->killed);
  EXPECT_GE(sim->detect_ms, 0) << "the controller never reported a stale state\n" << launcher_log;
  EXPECT_TRUE(sim->restarted) << launcher_log;
  EXPECT_TRUE(sim->walked_again) << launcher_log;

  const KillResult* ctrl = find(run, "controller");
  ASSERT_TRUE(ctrl && ctrl->killed);
  EXPECT_GE(ctrl->detect_ms, 0) << "the robot never damped on its watchdog\n" << launcher_log;
  EXPECT_TRUE(ctrl->restarted) << launcher_log;
  EXPECT_TRUE(ctrl->walked_again) << launcher_log;

  const KillResult* logger = find(run, "logger");
  ASSERT_TRUE(logger && logger->killed);
  EXPECT_TRUE(logger->restarted) << launcher_log;
  EXPECT_EQ(logger->error, "");
  // Readable up to its last complete event: many events, and reading stops only at the end
  // (a clean end, or a last event cut by the kill).
  EXPECT_GT(logger->log_events, 1000);
  EXPECT_GT(logger->log_valid_bytes, 0);
  EXPECT_LE(logger->log_file_bytes - logger->log_valid_bytes, 64 * 1024) << logger->log_error;
  EXPECT_TRUE(logger->walked_again) << launcher_log;

  const KillResult* launcher = find(run, "launcher");
  ASSERT_TRUE(launcher && launcher->killed);
  EXPECT_TRUE(launcher->children_exited) << launcher->children_status;
  EXPECT_EQ(launcher->children_status.find("STILL RUNNING"), std::string::npos)
      << launcher->children_status;
}

}  // namespace
}  // namespace evoloco
