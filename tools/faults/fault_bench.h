#pragma once
/// @file
/// The fault benchmark behind evoloco-fault-bench: its options, the network fault matrix (the
/// timing bench's phases through evoloco-lcm-relay at each loss, delay and a blackout) and the
/// JSON records of both matrices (docs/faults.md has the schema of out/faults/faults.json).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/config/config.h"
#include "tools/faults/kill_matrix.h"
#include "tools/timing/timing_bench.h"

namespace evoloco {

/// network, kill, archive, duration-s, warmup-s, losses, delays, standing, walking,
/// blackout-ms, seed, fifo-priority, walk-s, simulator-args, json, lcm.url.
void add_fault_bench_options(po::options_description& options);

/// One phase of the network matrix: relay arguments, standing or walking, when to black out.
struct NetworkPhase {
  std::string name;               ///< "walk, loss 5 %", ...
  std::vector<std::string> args;  ///< evoloco-lcm-relay's options
  bool walk = false;
  double blackout_at_s = -1;  ///< s into the measurement; < 0: none
};

/// The phases the options ask for: per mode (standing; walking when there is an archive) the
/// relay alone, each loss and each delay; then the blackout while walking.
std::vector<NetworkPhase> network_phases(const Config& cfg, bool have_archive, double duration_s);

/// Runs the phases (each the timing bench's run_phase() with `base` and the phase's relay
/// arguments), prints the table on stdout and returns the timing bench's document of them.
/// `ok` turns false when a phase fails.
nlohmann::json run_network_matrix(const BenchOptions& base, const std::vector<NetworkPhase>& phases,
                                  const std::string& archive, const std::string& command, bool& ok);

/// The kill matrix's record: error, results[] (one per target), loadavg.
nlohmann::json kill_json(const KillRun& run);

}  // namespace evoloco
