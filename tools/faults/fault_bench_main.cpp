// evoloco-fault-bench: the stack under network faults and process death, in real time.
//   --network: simulator and controller at 1 kHz through evoloco-lcm-relay, standing and
//     walking, at each loss (of ROBOT_STATE and ROBOT_COMMAND) and each delay (one way, on
//     both), plus a 50 ms blackout while walking: survived or fell, watchdog trips, stale-state
//     faults, trunk height and drift, tick rate.
//   --kill: kill -9 of simulator, controller, logger and launcher in turn while walking: who
//     noticed and how fast, restarts, the killed logger's log.
// Needs multicast: run it as `scripts/netns-run build/bin/evoloco-fault-bench`.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "core/config/config.h"
#include "core/timing/realtime.h"
#include "core/transport/lcm_bus.h"
#include "tools/faults/kill_matrix.h"
#include "tools/timing/timing_bench.h"

namespace {

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-fault-bench", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-fault-bench",
                        "the stack in real time under network faults (--network: loss, delay, "
                        "blackout through evoloco-lcm-relay) and process death (--kill: kill -9 "
                        "of each process under evoloco-launch). Run it inside scripts/netns-run.");
    cfg.options().add_options()("network", po::value<bool>()->default_value(true),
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
        "JSON file of the results")(
        "lcm.url", po::value<std::string>()->default_value(evoloco::kDefaultLcmUrl),
        "LCM URL of the control side");
    if (!cfg.parse(argc, argv)) return 0;
    const bool network = cfg.get<bool>("network"), kill = cfg.get<bool>("kill");
    if (!network && !kill) cfg.fail("network", "and --kill are both false: nothing to run");
    const std::filesystem::path json = std::filesystem::absolute(cfg.get_path("json"));
    const std::filesystem::path work = json.parent_path();
    std::string archive;
    {
      const auto a = evoloco::resolve_project_path(cfg.get_path("archive"));
      if (std::filesystem::exists(a)) archive = std::filesystem::absolute(a).string();
    }
    if (kill && archive.empty())
      cfg.fail("archive", "no such file: the kill matrix walks (run scripts/demo first)");
    const std::string url = cfg.get<std::string>("lcm.url");
    if (!lcm::LCM(url).good()) {
      std::fprintf(stderr,
                   "evoloco-fault-bench: error: LCM cannot open %s: no multicast route. Run it "
                   "in a private network namespace:\n  scripts/netns-run %s\n",
                   url.c_str(), argv[0]);
      return 3;
    }
    const int fifo = cfg.get_in_range<int>("fifo-priority", 0, 99);
    if (fifo > 20) evoloco::apply_realtime({.fifo_priority = fifo - 20});
    std::string command;
    for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
    nlohmann::json out = {{"command", command}, {"machine", evoloco::machine_text()}};
    bool ok = true;

    if (network) {
      evoloco::BenchOptions o;
      o.bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path();
      o.source_dir = EVOLOCO_SOURCE_DIR;
      o.work_dir = work / "network";
      o.url = url;
      o.channel_suffix = "_faults" + std::to_string(getpid());
      o.duration_s = cfg.get_in_range<double>("duration-s", 1.0, 3600.0);
      o.warmup_s = cfg.get_in_range<double>("warmup-s", 0.0, 60.0);
      o.fifo_priority = fifo;
      o.lock_memory = fifo > 0;
      o.relay = true;
      {
        std::istringstream in(cfg.get<std::string>("simulator-args"));
        for (std::string w; in >> w;) o.simulator_args.push_back(w);
      }
      o.headings_deg = {0, 90, 180, -90};
      o.heading_s = 5;
      const std::string seed = std::to_string(cfg.get<uint64_t>("seed"));
      struct Phase {
        std::string name;
        std::vector<std::string> args;
        bool walk;
        double blackout_at_s = -1;
      };
      std::vector<Phase> phases;
      std::vector<bool> modes;
      if (cfg.get<bool>("standing")) modes.push_back(false);
      if (cfg.get<bool>("walking") && !archive.empty()) modes.push_back(true);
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
      if (blackout_ms > 0 && !archive.empty()) {
        phases.push_back({"walk, blackout " + num(blackout_ms) + " ms",
                          {"--blackout-ms", num(blackout_ms), "--seed", seed},
                          true,
                          o.duration_s / 3});
      }
      std::vector<evoloco::PhaseResult> results;
      for (const Phase& p : phases) {
        evoloco::BenchOptions po = o;
        po.relay_args = p.args;
        po.archive = p.walk ? archive : "";
        po.blackout_at_s = p.blackout_at_s;
        std::fprintf(stderr, "evoloco-fault-bench: %s (%.0f s + %.0f s warm-up)...\n",
                     p.name.c_str(), po.duration_s, po.warmup_s);
        results.push_back(evoloco::run_phase(po, p.name, 0));
        if (!results.back().ok()) {
          ok = false;
          std::fprintf(stderr, "evoloco-fault-bench: %s failed: %s\n", p.name.c_str(),
                       results.back().error.c_str());
        }
      }
      std::cout << "## network faults (impaired: ROBOT_STATE and ROBOT_COMMAND)\n\n"
                << evoloco::results_table(results) << "\n"
                << std::flush;
      out["network"] = nlohmann::json::parse(
          evoloco::results_json(results, command, o));  // the timing bench's document
    }

    if (kill) {
      evoloco::KillOptions k;
      k.bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path();
      k.source_dir = EVOLOCO_SOURCE_DIR;
      k.work_dir = work / "kill";
      k.url = url;
      k.channel_suffix = "_kill" + std::to_string(getpid());
      k.archive = archive;
      k.walk_s = cfg.get_in_range<double>("walk-s", 0.5, 60.0);
      k.fifo_priority = fifo;
      std::fprintf(stderr, "evoloco-fault-bench: kill matrix (launcher output in %s)...\n",
                   (k.work_dir / "launcher.log").c_str());
      const evoloco::KillRun run = evoloco::run_kill_matrix(k);
      if (!run.error.empty()) {
        ok = false;
        std::fprintf(stderr, "evoloco-fault-bench: kill matrix failed: %s\n", run.error.c_str());
      }
      std::cout << "## kill matrix (kill -9 while walking; load " << evoloco::read_loadavg()
                << ")\n\n"
                << evoloco::kill_table(run) << std::flush;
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
      out["kill"] = {{"error", run.error}, {"results", rows}, {"loadavg", evoloco::read_loadavg()}};
    }
    std::filesystem::create_directories(json.parent_path());
    std::ofstream(json) << out.dump(2) << "\n";
    std::fprintf(stderr, "evoloco-fault-bench: results in %s\n", json.c_str());
    return ok ? 0 : 1;
  });
}
