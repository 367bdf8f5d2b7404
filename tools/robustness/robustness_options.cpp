#include "tools/robustness/robustness_options.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace evoloco {

void add_robustness_options(po::options_description& options) {
  options.add_options()("cell_stride", po::value<int>()->default_value(1),
                        "with --cells all: every N-th filled cell (a stated subset)")(
      "scenarios", po::value<std::string>()->default_value("all"),
      "scenarios to run: all, or a list of names (--list-scenarios)")(
      "list-scenarios", po::bool_switch(), "print the scenarios and exit")(
      "loop", po::value<std::string>()->default_value("both"), "open, closed or both")(
      "seed", po::value<int>()->default_value(1), "seed of the sensor noise and command losses")(
      "trace", po::value<bool>()->default_value(false),
      "also write DIR/trace/SCENARIO-LOOP/cell_NNN.csv: reference and robot trunk at 100 Hz "
      "(to see how a walk fell)");
}

RobustnessOptions robustness_options(const Config& cfg, const TrackSetup& setup,
                                     const std::vector<Scenario>& all) {
  RobustnessOptions o;
  o.walk.walk_s = setup.walk_s;
  o.walk.physics_per_tick = setup.physics_per_tick;
  o.threads = setup.threads;
  if (cfg.get<bool>("trace")) {
    o.walk.trace_every = std::max(1, static_cast<int>(std::lround(0.01 / setup.ctrl_params.dt_s)));
  }
  o.seed = static_cast<uint64_t>(cfg.get_in_range<int>("seed", 0, 2'000'000'000));
  const std::string loop = cfg.get<std::string>("loop");
  if (loop == "open" || loop == "both") o.closed_loop.push_back(false);
  if (loop == "closed" || loop == "both") o.closed_loop.push_back(true);
  if (o.closed_loop.empty()) cfg.fail("loop", "must be open, closed or both");
  o.cells = select_cells(cfg, setup.archive, cfg.get_in_range<int>("cell_stride", 1, 1000));
  if (o.cells.empty()) cfg.fail("cells", "selects no filled cell");
  if (cfg.get<std::string>("scenarios") == "all") {
    o.scenarios = all;
    return o;
  }
  std::istringstream words(cfg.get<std::string>("scenarios"));
  for (std::string w; words >> w;) {
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const auto& s) { return s.name == w; });
    if (it == all.end()) {
      cfg.fail("scenarios", "names '" + w + "', not a scenario (--list-scenarios)");
    }
    o.scenarios.push_back(*it);
  }
  if (o.scenarios.empty()) cfg.fail("scenarios", "names no scenario");
  return o;
}

}  // namespace evoloco
