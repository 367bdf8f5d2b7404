#pragma once
// The timing benchmark of the stack: the simulator and the controller as separate processes in
// real-time mode (1 kHz) over udpm LCM, the robot standing (or walking an archive's headings),
// measured for a fixed time, optionally under a CPU load. Figures come from both sides:
//   the controller's own per-tick histograms (period, compute time, wake-up lateness, overruns;
//   written by evoloco-controller --timing.report), and the bus as the robot sees it
//   (state-to-command latency, command inter-arrival, lost messages; tools/timing/stack_probe.h).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tools/timing/sample_stats.h"
#include "tools/timing/stack_probe.h"

namespace evoloco {

struct BenchOptions {
  std::filesystem::path bin_dir;     ///< evoloco-simulator, evoloco-controller
  std::filesystem::path source_dir;  ///< config/simulator.ini, config/controller.ini
  std::filesystem::path work_dir;    ///< process logs and controller reports
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::string channel_suffix;  ///< keeps the benchmark's stack apart from others on the network
  double duration_s = 30;      ///< s measured per phase
  double warmup_s = 3;         ///< s after the first state before measuring (stand-up 1.5 s)
  std::string archive;         ///< archive to walk; empty: the robot stands
  std::vector<double> headings_deg{0, 90, 180, -90};
  double heading_s = 5;    ///< s per heading, cyclic
  int fifo_priority = 80;  ///< controller and simulator; the probe runs 20 below; 0: no SCHED_FIFO
  bool lock_memory = true;
  int controller_cpu = 1;  ///< -1: any
  /// ms without a state before the controller faults and damps (its default; a test may allow
  /// more, so that a stalled machine cannot end the run in damping).
  double state_timeout_ms = 20;
  int simulator_cpu = 0;  ///< -1: any
  /// Network faults (tools/faults/lcm_relay.h): with relay on, the simulator speaks on
  /// robot_url and evoloco-lcm-relay (in bin_dir) joins it to url, with these extra arguments
  /// (e.g. {"--loss-pct", "5"}).
  bool relay = false;
  std::string robot_url = "udpm://239.255.76.68:7668?ttl=0";
  std::vector<std::string> relay_args;
  double blackout_at_s =
      -1;  ///< s into the measurement: SIGUSR1 to the relay (a blackout); < 0: none
  std::vector<std::string> simulator_args;  ///< appended to the simulator's command line
  std::string control_mode = "real-time";   // evoloco-controller control.mode: or state-triggered
};

struct PhaseResult {
  std::string name;  ///< "idle", "load 2"
  int load_workers = 0;
  std::string loadavg_start, loadavg_end;         ///< /proc/loadavg
  std::map<std::string, std::string> controller;  ///< evoloco-controller --timing.report
  ProbeFigures probe;
  SampleStats latency_us, command_period_us;
  SampleStats bus_latency_us;  ///< the same from LCM's receive timestamps (probe wake-up excluded)
  std::string simulator_scheduling;  ///< as seen from outside: "SCHED_FIFO 80, CPU 0"
  int controller_exit = -1, simulator_exit = -1;
  double walked_m = 0;  ///< base path length in the window (0 when standing)
  /// With a blackout: ms from the SIGUSR1 to the first watchdog state on the robot's side of
  /// the relay / the first stale-state status on the controller's (-1: not seen), and whether
  /// the controller stood again afterwards (on request).
  double blackout_watchdog_ms = -1, blackout_stale_ms = -1;
  bool stood_again = false;
  int64_t status_overruns = -1;  ///< overruns in the last CONTROLLER_STATUS seen (since start)
  bool relay = false;            ///< run through evoloco-lcm-relay
  int relay_exit = -1;
  std::string relay_summary;  ///< the relay's counters at exit
  bool fell() const { return probe.falls > 0; }
  std::string error;  ///< non-empty: the phase failed (text says why and where the logs are)

  double number(const std::string& controller_key) const;  ///< NaN when missing
  bool ok() const { return error.empty(); }
};

/// Runs one phase: starts the load (load_workers burners), the simulator and the controller,
/// waits for the stand-up and the warm-up, measures for duration_s, stops everything.
PhaseResult run_phase(const BenchOptions& options, const std::string& name, int load_workers);

/// Table (markdown) with one column per phase, and the JSON document of the whole run.
std::string results_table(const std::vector<PhaseResult>& phases);
std::string results_json(const std::vector<PhaseResult>& phases, const std::string& command,
                         const BenchOptions& options);

std::string read_loadavg();
/// CPU model, CPU count and kernel, for the record.
std::string machine_text();

}  // namespace evoloco
