#include "tools/faults/fault_bench.h"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "core/transport/lcm_bus.h"

namespace evoloco {

namespace {

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

void add_fault_bench_options(po::options_description& options) {
  options.add_options()("network", po::value<bool>()->default_value(true),
                        "run the network fault matrix")(
      "kill", po::value<bool>()->default_value(true), "run the kill matrix")(
      "archive", po::value<std::string>()->default_value("out/demo/archive.lcmbin"),
      "archive to walk (the kill matrix needs it; without it the network matrix only stands)")(
      "duration-s", po::value<double>()->default_value(10), "s measured per network phase")(
      "warmup-s", po::value<double>()->default_value(3), "s after the first state (stand-up)")(
      "losses", po::value<std::string>()->default_value("1 5 20"), "% loss per phase")(
      "delays", po::value<std::string>()->default_value("2 5 10"), "ms one-way delay per phase")(
      "standing", po::value<bool>()->default_value(true), "network phases standing")(
      "walking", po::value<bool>()->default_value(true), "network phases walking")(
      "blackout-ms", po::value<double>()->default_value(50), "blackout while walking (0: none)")(
      "seed", po::value<uint64_t>()->default_value(1), "relay seed")(
      "fifo-priority", po::value<int>()->default_value(80),
      "SCHED_FIFO priority of simulator, controller, relay (0: none)")(
      "walk-s", po::value<double>()->default_value(2), "kill matrix: s walked before each kill")(
      "simulator-args", po::value<std::string>()->default_value(""),
      "network matrix: extra simulator options, e.g. \"--safety.max_state_age 30\"")(
      "json", po::value<std::string>()->default_value("out/faults/faults.json"),
      "JSON file of the results")("lcm.url",
                                  po::value<std::string>()->default_value(kDefaultLcmUrl),
                                  "LCM URL of the control side");
}

std::vector<NetworkPhase> network_phases(const Config& cfg, bool have_archive, double duration_s) {
  const std::string seed = std::to_string(cfg.get<uint64_t>("seed"));
  std::vector<NetworkPhase> phases;
  std::vector<bool> modes;
  if (cfg.get<bool>("standing")) modes.push_back(false);
  if (cfg.get<bool>("walking") && have_archive) modes.push_back(true);
  for (const bool walk : modes) {
    const std::string how = walk ? "walk" : "stand";
    phases.push_back({how + ", relay only", {"--seed", seed}, walk});
    for (const double l : cfg.get_numbers("losses"))
      phases.push_back(
          {how + ", loss " + num(l) + " %", {"--loss-pct", num(l), "--seed", seed}, walk});
    for (const double d : cfg.get_numbers("delays"))
      phases.push_back(
          {how + ", delay " + num(d) + " ms", {"--delay-ms", num(d), "--seed", seed}, walk});
  }
  const double blackout_ms = cfg.get_in_range<double>("blackout-ms", 0, 10'000);
  if (blackout_ms > 0 && have_archive) {
    phases.push_back({"walk, blackout " + num(blackout_ms) + " ms",
                      {"--blackout-ms", num(blackout_ms), "--seed", seed},
                      true,
                      duration_s / 3});
  }
  return phases;
}

nlohmann::json run_network_matrix(const BenchOptions& o, const std::vector<NetworkPhase>& phases,
                                  const std::string& archive, const std::string& command,
                                  bool& ok) {
  std::vector<PhaseResult> results;
  for (const NetworkPhase& p : phases) {
    BenchOptions po = o;
    po.relay_args = p.args;
    po.archive = p.walk ? archive : "";
    po.blackout_at_s = p.blackout_at_s;
    std::fprintf(stderr, "evoloco-fault-bench: %s (%.0f s + %.0f s warm-up)...\n", p.name.c_str(),
                 po.duration_s, po.warmup_s);
    results.push_back(run_phase(po, p.name, 0));
    if (!results.back().ok()) {
      ok = false;
      std::fprintf(stderr, "evoloco-fault-bench: %s failed: %s\n", p.name.c_str(),
                   results.back().error.c_str());
    }
  }
  std::cout << "## network faults (impaired: ROBOT_STATE and ROBOT_COMMAND)\n\n"
            << results_table(results) << "\n"
            << std::flush;
  return nlohmann::json::parse(results_json(results, command, o));  // the timing bench's
}

nlohmann::json kill_json(const KillRun& run) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : run.results) {
    rows.push_back({{"target", r.target},
                    {"killed", r.killed},
                    {"detected_by", r.detected_by},
                    {"detect_ms", r.detect_ms},
                    {"restarted", r.restarted},
                    {"restart_ms", r.restart_ms},
                    {"walked_again", r.walked_again},
                    {"unexpected_watchdog_ms", r.unexpected_watchdog_ms},
                    {"unexpected_stale_ms", r.unexpected_stale_ms},
                    {"log_file", r.log_file},
                    {"log_events", r.log_events},
                    {"log_valid_bytes", r.log_valid_bytes},
                    {"log_file_bytes", r.log_file_bytes},
                    {"log_error", r.log_error},
                    {"children_exited", r.children_exited},
                    {"children_exit_ms", r.children_exit_ms},
                    {"children_status", r.children_status},
                    {"error", r.error}});
  }
  return {{"error", run.error}, {"results", rows}, {"loadavg", read_loadavg()}};
}

}  // namespace evoloco
