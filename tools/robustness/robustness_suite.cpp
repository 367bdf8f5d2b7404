#include "tools/robustness/robustness_suite.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

namespace evoloco {

std::vector<ScenarioResult> run_robustness(const RobotModel& robot, const SimulatorParams& sim,
                                           const ControllerParams& ctrl, const archive_t& archive,
                                           const RobustnessOptions& o,
                                           const std::function<void(int, int)>& progress) {
  std::vector<ScenarioResult> results;
  for (const Scenario& s : o.scenarios) {
    for (const bool closed : o.closed_loop) {
      ScenarioResult r;
      r.scenario = s.name;
      r.loop = closed ? "closed" : "open";
      r.cells.resize(o.cells.size());
      results.push_back(std::move(r));
    }
  }
  const size_t per_result = o.cells.size();
  const size_t total = results.size() * per_result;
  std::atomic<size_t> next{0};
  std::mutex mutex;
  int done = 0;
  std::exception_ptr error;
  auto worker = [&] {
    for (size_t job; (job = next++) < total;) {
      const size_t ri = job / per_result, ci = job % per_result;
      const Scenario& scenario = o.scenarios[ri / o.closed_loop.size()];
      try {
        SimulatorParams sp = sim;
        TrackOptions walk = o.walk;
        apply_scenario(scenario, o.seed, o.cells[ci], sp, walk);
        ControllerParams cp = ctrl;
        cp.closed_loop = o.closed_loop[ri % o.closed_loop.size()];
        results[ri].cells[ci] = track_cell(robot, sp, cp, archive, o.cells[ci], walk);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next = total;  // stop the others
      }
      const std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (progress) progress(done, static_cast<int>(total));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, o.threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  for (auto& r : results) r.summary = summarise(r.cells);
  return results;
}

nlohmann::json robustness_json(const std::vector<ScenarioResult>& results,
                               const std::vector<Scenario>& scenarios) {
  std::map<std::string, const Scenario*> by_name;
  for (const auto& s : scenarios) by_name[s.name] = &s;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : results) {
    nlohmann::json fell = nlohmann::json::array();
    for (const auto& c : r.cells)
      if (c.fell) fell.push_back(c.cell);
    const Scenario* s = by_name.at(r.scenario);
    list.push_back({{"name", r.scenario},
                    {"loop", r.loop},
                    {"cells", r.summary.cells},
                    {"survived", r.summary.tracked},
                    {"median_position_error_ratio", r.summary.median_position_error_ratio},
                    {"median_heading_error_deg", r.summary.median_heading_error_deg},
                    {"description", s->description},
                    {"simulator_args", s->simulator_args},
                    {"fell", fell}});
  }
  return {{"scenarios", list}};
}

std::string robustness_table(const std::vector<ScenarioResult>& results,
                             const std::vector<Scenario>& scenarios) {
  std::vector<std::string> loops;
  for (const auto& r : results)
    if (std::find(loops.begin(), loops.end(), r.loop) == loops.end()) loops.push_back(r.loop);
  std::string out = "| scenario |";
  std::string rule = "|---|";
  for (const auto& l : loops) {
    out += " " + l + ": survived | err ratio | heading (deg) |";
    rule += "---|---|---|";
  }
  out += "\n" + rule + "\n";
  for (const auto& s : scenarios) {
    std::string row = "| " + s.name + " |";
    bool any = false;
    for (const auto& l : loops) {
      for (const auto& r : results) {
        if (r.scenario != s.name || r.loop != l) continue;
        char cell[96];
        std::snprintf(cell, sizeof cell, " %d/%d | %.3f | %.1f |", r.summary.tracked,
                      r.summary.cells, r.summary.median_position_error_ratio,
                      r.summary.median_heading_error_deg);
        row += cell;
        any = true;
      }
    }
    if (any) out += row + "\n";
  }
  return out;
}

}  // namespace evoloco
