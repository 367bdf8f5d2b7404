// The stack in real time: evoloco-simulator and evoloco-controller at 1 kHz over udpm LCM
// (inside a private network namespace), the robot standing, idle and with two CPU burners.
// Only what a busy machine cannot break is asserted: every period is served or counted as an
// overrun, overruns are published, nothing is lost or undecodable. The figures themselves
// (rate, period, compute, latency, watchdog states, faults) are printed; their targets live in
// the benchmark's report and docs/results.md.
#include "tools/timing/timing_bench.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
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

// The total overruns the controller counted, from its exit line "stopped (N ticks, M overruns)".
long long exit_overruns(const testing::ScratchDir& dir, const PhaseResult& p) {
  std::string tag = p.name;
  for (char& c : tag)
    if (c == ' ') c = '-';
  const std::string log = testing::read_text(dir.path() / (tag + "-controller.log"));
  const size_t at = log.find("ticks, ");
  return at == std::string::npos ? -1 : std::atoll(log.c_str() + at + 7);
}

// Only what holds on any machine, however busy: the run measured, every period was either
// served or counted as an overrun (absolute deadlines), the overruns are published (status,
// exit line), nothing was lost or undecodable on the bus, both processes ended cleanly. Rates,
// latencies, watchdog states and compute time are figures: printed here, judged in the
// benchmark's report and docs/results.md (evoloco-timing-bench), not asserted.
void expect_robust_figures(const testing::ScratchDir& dir, const PhaseResult& p) {
  SCOPED_TRACE(p.name);
  ASSERT_TRUE(p.ok()) << p.error;
  const double span_s = p.number("span_s");
  const double ticks = p.number("ticks");
  const double overruns = p.number("overruns");
  ASSERT_GT(span_s, 7.0);
  // Served plus skipped periods fill the span at 1 kHz: every missed period is counted (a
  // loop that slept a relative 1 ms, or lost count, would not add up).
  EXPECT_NEAR((ticks + overruns) / span_s, 1000.0, 10.0);
  // Counted overruns are published: the exit line's total covers the measured window's, and
  // CONTROLLER_STATUS carried the running count.
  const long long total = exit_overruns(dir, p);
  EXPECT_GE(total, static_cast<long long>(overruns));
  EXPECT_GT(p.probe.statuses, 0);
  EXPECT_GE(p.status_overruns, 0);
  EXPECT_LE(p.status_overruns, total);
  // Every figure of the report is there.
  for (const char* key :
       {"rate_hz", "period_us.p50", "period_us.p99", "compute_us.p99", "lateness_us.p99"})
    EXPECT_FALSE(std::isnan(p.number(key))) << key;
  // The bus: every state and command arrived and decoded.
  EXPECT_GT(p.probe.states, 1000);
  EXPECT_GT(p.probe.commands, 1000);
  EXPECT_EQ(p.probe.states_missing, 0);
  EXPECT_EQ(p.probe.commands_missing, 0);
  EXPECT_EQ(p.probe.undecodable, 0);
  EXPECT_GT(p.latency_us.count, 0);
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
  for (const auto& p : phases) expect_robust_figures(dir, p);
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
  const auto doc = nlohmann::json::parse(testing::read_text(json));
  ASSERT_EQ(doc.at("phases").size(), 1u) << doc.dump(2);
  const auto& phase = doc.at("phases").at(0);
  EXPECT_EQ(phase.at("name"), "load 1");
  EXPECT_EQ(phase.at("ok"), true);
  EXPECT_GT(phase.at("bus").at("latency_us").at("count").get<int64_t>(), 0) << phase.dump(2);
  EXPECT_TRUE(phase.at("controller").at("rate_hz").is_number()) << phase.dump(2);
  EXPECT_EQ(doc.at("duration_s"), 2);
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
