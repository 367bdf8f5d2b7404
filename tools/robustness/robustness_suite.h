#pragma once
// The robustness suite: every chosen archive cell walked on the ODE robot (controller and
// simulator coupled in one process, as evoloco-track does) under every scenario of
// robustness_scenarios(), open loop and/or closed loop, on a pool of threads.
#include <evoloco/archive_t.hpp>

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/robustness/scenarios.h"

namespace evoloco {

struct RobustnessOptions {
  std::vector<int> cells;           ///< filled cells to walk
  std::vector<Scenario> scenarios;  ///< usually robustness_scenarios(), or a subset
  std::vector<bool> closed_loop;    ///< loops to run: false = open, true = closed
  int threads = 2;
  uint64_t seed = 1;  ///< of the noise and losses (each cell its own stream)
  TrackOptions walk;  ///< walk length, physics steps per tick
};

/// One scenario in one loop over the cells.
struct ScenarioResult {
  std::string scenario;
  std::string loop;  ///< "open" or "closed"
  TrackingSummary summary;
  std::vector<CellTracking> cells;
};

/// Runs every (scenario, loop, cell); results in the order scenario-major, then loop. The
/// result does not depend on the thread count. `progress` (may be empty) is called after each
/// walk with (done, total), from the worker threads but never concurrently.
std::vector<ScenarioResult> run_robustness(const RobotModel& robot, const SimulatorParams& sim,
                                           const ControllerParams& ctrl, const archive_t& archive,
                                           const RobustnessOptions& options,
                                           const std::function<void(int, int)>& progress = {});

/// {"scenarios": [{"name", "loop", "cells", "survived", "median_position_error_ratio",
/// "median_heading_error_deg", "description", "simulator_args", "fell": [cells]}, ...]}
nlohmann::json robustness_json(const std::vector<ScenarioResult>& results,
                               const std::vector<Scenario>& scenarios);

/// A markdown table: one row per scenario, survival / error ratio / heading per loop.
std::string robustness_table(const std::vector<ScenarioResult>& results,
                             const std::vector<Scenario>& scenarios);

}  // namespace evoloco
