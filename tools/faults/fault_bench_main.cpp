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
#include <string>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "core/config/config.h"
#include "core/timing/realtime.h"
#include "core/transport/lcm_bus.h"
#include "tools/faults/fault_bench.h"
#include "tools/faults/kill_matrix.h"
#include "tools/timing/timing_bench.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-fault-bench", [&] {
    evoloco::Config cfg("evoloco-fault-bench",
                        "the stack in real time under network faults (--network: loss, delay, "
                        "blackout through evoloco-lcm-relay) and process death (--kill: kill -9 "
                        "of each process under evoloco-launch). Run it inside scripts/netns-run.");
    evoloco::add_fault_bench_options(cfg.options());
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
    for (int i = 0; i < argc; ++i) {
      if (i > 0) command += ' ';
      command += argv[i];
    }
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
      out["network"] = evoloco::run_network_matrix(
          o, evoloco::network_phases(cfg, !archive.empty(), o.duration_s), archive, command, ok);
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
      out["kill"] = evoloco::kill_json(run);
    }
    std::filesystem::create_directories(json.parent_path());
    std::ofstream(json) << out.dump(2) << "\n";
    std::fprintf(stderr, "evoloco-fault-bench: results in %s\n", json.c_str());
    return ok ? 0 : 1;
  });
}
