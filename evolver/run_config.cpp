#include "evolver/run_config.h"

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <sstream>

#include "evolver/make_evaluator.h"

namespace evoloco {

void add_evolver_run_options(po::options_description& options) {
  options.add_options()("seed", po::value<uint64_t>()->default_value(1),
                        "random seed; fixes the run")(
      "budget-s", po::value<double>()->default_value(60), "s of wall time (0: none)")(
      "budget-evals", po::value<int64_t>()->default_value(0), "episodes (0: none)")(
      "threads", po::value<int>()->default_value(2), "evaluation threads (per rank)")(
      "rank-timeout-s", po::value<double>()->default_value(60),
      "under mpirun: a rank that sends nothing for this long ends the run (it died or hangs)")(
      "evaluator", po::value<std::string>()->default_value("batched"),
      "batched (SIMD lanes, the default) or scalar (the reference)")(
      "verify-elites", po::value<bool>()->default_value(true),
      "batched: re-evaluate every would-be elite with the scalar reference before it enters "
      "the archive (the archive then holds what the controller's double-precision SRBD does)")(
      "out", po::value<std::string>()->default_value("out/evolver"), "output folder")(
      "resume", po::value<bool>()->default_value(false)->implicit_value(true),
      "continue from OUT/checkpoint.bin when it exists")(
      "checkpoint-interval-s", po::value<double>()->default_value(10), "s between checkpoints")(
      "bench-kernel", po::value<int>()->default_value(0),
      "N >= 2: time the batched kernel on evoloco-bench's whole-episode workload N times in this "
      "process (before, during and after the run, the run paused) and write it and the "
      "evolver's share of it into summary.json (\"kernel\"); 0: off")(
      "bench-kernel-genomes", po::value<int>()->default_value(8192),
      "episodes per kernel sample (--bench-kernel)")(
      "no-lcm", po::value<bool>()->default_value(false)->implicit_value(true),
      "do not publish over LCM")("quiet",
                                 po::value<bool>()->default_value(false)->implicit_value(true),
                                 "no progress line on the terminal");
}

RunOptions evolver_run_options(const Config& cfg, const std::filesystem::path& out) {
  RunOptions ro;
  ro.seed = cfg.get<uint64_t>("seed");
  ro.budget_s = cfg.get_in_range<double>("budget-s", 0.0, 1e9);
  ro.budget_evals = cfg.get_in_range<int64_t>("budget-evals", 0, int64_t{1} << 60);
  if (ro.budget_s <= 0 && ro.budget_evals <= 0) {
    cfg.fail("budget-s", "and --budget-evals are both 0: give the run a budget");
  }
  ro.checkpoint = out / "checkpoint.bin";
  ro.checkpoint_interval_s = cfg.get_in_range<double>("checkpoint-interval-s", 0.0, 1e9);
  ro.resume = cfg.get<bool>("resume");
  ro.config_text = search_config_text(cfg.effective_text());
  return ro;
}

RunEvaluators make_run_evaluators(const Config& cfg, const SrbdWorld& world, int num_cells,
                                  int threads) {
  RunEvaluators e;
  e.kind = cfg.get<std::string>("evaluator");
  if (e.kind != "batched" && e.kind != "scalar") cfg.fail("evaluator", "must be batched or scalar");
  e.evaluator = make_evaluator(e.kind, world, num_cells, threads);
  if (e.kind == "batched" && cfg.get<bool>("verify-elites")) {
    e.verifier = make_evaluator("scalar", world, num_cells, 1);
  }
  return e;
}

std::string search_config_text(const std::string& effective) {
  std::istringstream in(effective);
  std::ostringstream out;
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') section = line;
    if (section.empty() || section == "[lcm]" || section == "[progress]") continue;
    out << line << "\n";
  }
  return out.str();
}

std::string archive_config_text(const std::string& effective) {
  static const char* kept[] = {"seed", "budget-s", "budget-evals", "evaluator", "verify-elites"};
  std::istringstream in(effective);
  std::ostringstream out;
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') section = line;
    if (section == "[lcm]" || section == "[progress]") continue;
    if (section.empty()) {
      const std::string key = line.substr(0, line.find(" = "));
      if (std::find(std::begin(kept), std::end(kept), key) == std::end(kept)) continue;
    }
    out << line << "\n";
  }
  return out.str();
}

}  // namespace evoloco
