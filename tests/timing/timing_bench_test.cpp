// The stack in real time: evoloco-simulator and evoloco-controller at 1 kHz over udpm LCM
// (inside a private network namespace), the robot standing, idle and with two CPU burners.
// Only what a noisy machine cannot break is asserted: the deadline schedule keeps 1 kHz, the
// median period is the nominal one, most periods are served, compute stays far below the
// period, and nothing is lost, rejected or faulted. The figures themselves are printed.
#include "tools/timing/timing_bench.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "core/timing/realtime.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

BenchOptions short_bench(const testing::ScratchDir& dir) {
  BenchOptions o;
  o.bin_dir = testing::bin_path("evoloco-simulator").parent_path();
  o.source_dir = testing::source_path("");
  o.work_dir = dir.path();
  o.duration_s = 8;
  o.warmup_s = 2.5;
  // This VM has stalled a vCPU for 40-100 ms now and then (even under SCHED_FIFO): allow a
  // second without a state, so such a stall is counted in the figures instead of ending the run
  // in damping.
  o.state_timeout_ms = 1000;
  return o;
}

void expect_robust_figures(const PhaseResult& p) {
  SCOPED_TRACE(p.name);
  ASSERT_TRUE(p.ok()) << p.error;
  const double span_s = p.number("span_s");
  const double ticks = p.number("ticks");
  const double overruns = p.number("overruns");
  ASSERT_GT(span_s, 7.0);
  // Absolute deadlines: served plus skipped periods fill the span at 1 kHz (a loop that slept
  // a relative 1 ms would drift below by its compute and wake-up time).
  EXPECT_NEAR((ticks + overruns) / span_s, 1000.0, 10.0);
  EXPECT_NEAR(p.number("rate_hz"), 1000.0, 50.0) << "more than 5% of the periods skipped";
  EXPECT_NEAR(p.number("period_us.p50"), 1000.0, 10.0);
  EXPECT_LT(p.number("compute_us.p99"), 500.0) << "compute p99 not below half the period";
  EXPECT_NEAR(p.command_period_us.p50, 1000.0, 10.0);
  // The bus: every state and command arrived and decoded, the robot accepted every command and
  // never fell back to damping, the controller never faulted.
  EXPECT_GT(p.probe.states, 7000);
  EXPECT_GT(p.probe.commands, 7000);
  EXPECT_EQ(p.probe.states_missing, 0);
  EXPECT_EQ(p.probe.commands_missing, 0);
  EXPECT_EQ(p.probe.undecodable, 0);
  EXPECT_EQ(p.probe.rejected_commands, 0);
  EXPECT_EQ(p.probe.watchdog_states, 0);
  EXPECT_EQ(p.probe.faults, 0) << p.probe.fault_text;
  // Nearly every command answers a state the probe saw in the window: latency is measured.
  EXPECT_GT(p.latency_us.count, p.probe.commands * 9 / 10);
  EXPECT_EQ(p.controller_exit, 0);
  EXPECT_EQ(p.simulator_exit, 0);
}

TEST(TimingBench, StandingAtOneKilohertzIdleAndUnderLoad) {
  ASSERT_TRUE(testing::udpm_available());
  // The probe timestamps arrivals; like the benchmark program, keep it ahead of the load.
  apply_realtime({.fifo_priority = 60});
  testing::ScratchDir dir("timing-bench");
  const BenchOptions o = short_bench(dir);
  std::vector<PhaseResult> phases;
  phases.push_back(run_phase(o, "idle", 0));
  phases.push_back(run_phase(o, "load 2", 2));
  std::printf("%s", results_table(phases).c_str());
  for (const auto& p : phases) expect_robust_figures(p);
  // What the run was measured under is reported, applied or not.
  for (const auto& p : phases) {
    EXPECT_NE(p.controller.count("realtime.fifo"), 0u);
    EXPECT_NE(p.simulator_scheduling, "");
  }
}

TEST(TimingBench, ProgramPrintsTheTableAndWritesJson) {
  ASSERT_TRUE(testing::udpm_available());
  testing::ScratchDir dir("timing-bench-program");
  const auto json = dir.path() / "t.json";
  testing::Subprocess bench(
      {testing::bin_path("evoloco-timing-bench").string(), "--duration-s", "2", "--warmup-s", "2",
       "--load", "1", "--idle", "false", "--json", json.string()},
      dir.path() / "bench.log");
  ASSERT_EQ(bench.wait_for(std::chrono::seconds(60)).value_or(-1), 0)
      << testing::read_text(dir.path() / "bench.log");
  const std::string out = testing::read_text(dir.path() / "bench.log");
  EXPECT_NE(out.find("| mean rate (Hz) |"), std::string::npos) << out;
  EXPECT_NE(out.find("| figure | load 1 |"), std::string::npos) << out;
  const std::string text = testing::read_text(json);
  EXPECT_NE(text.find("\"name\": \"load 1\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"latency_us\": {\"count\": "), std::string::npos) << text;
  EXPECT_NE(text.find("\"ok\": true"), std::string::npos) << text;
}

TEST(TimingBench, ProgramNamesABadOption) {
  testing::ScratchDir dir("timing-bench-usage");
  testing::Subprocess bench(
      {testing::bin_path("evoloco-timing-bench").string(), "--controller-cpu", "4096"},
      dir.path() / "bench.log");
  EXPECT_EQ(bench.wait_for(std::chrono::seconds(10)).value_or(-1), 2);
  EXPECT_NE(testing::read_text(dir.path() / "bench.log").find("controller-cpu"), std::string::npos);
}

TEST(TimingBench, ProgramWithoutMulticastSaysHowToRunIt) {
  if (geteuid() != 0) GTEST_SKIP() << "unshare -n needs root";
  testing::ScratchDir dir("timing-bench-nonet");
  // A fresh network namespace without even loopback up: no multicast route.
  testing::Subprocess bench(
      {"/usr/bin/unshare", "-n", testing::bin_path("evoloco-timing-bench").string()},
      dir.path() / "bench.log");
  EXPECT_EQ(bench.wait_for(std::chrono::seconds(10)).value_or(-1), 3);
  const std::string out = testing::read_text(dir.path() / "bench.log");
  EXPECT_NE(out.find("no multicast route"), std::string::npos) << out;
  EXPECT_NE(out.find("scripts/netns-run"), std::string::npos) << out;
}

}  // namespace
}  // namespace evoloco
