// evoloco-timing-bench: the soft-real-time figures of the stack. Runs the simulator and the
// controller in real-time mode at 1 kHz over udpm LCM, idle and then under a CPU load, and
// prints period, overruns, compute time per tick and state-to-command latency (p50/p99/max) as
// a table and a JSON file. Needs multicast: run it as `scripts/netns-run
// build/bin/evoloco-timing-bench`.
#include <unistd.h>
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "core/config/config.h"
#include "core/timing/realtime.h"
#include "core/transport/lcm_bus.h"
#include "tools/timing/timing_bench.h"
#include "tools/timing/timing_bench_options.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-timing-bench", [&] {
    evoloco::Config cfg(
        "evoloco-timing-bench",
        "times the stack: evoloco-simulator and evoloco-controller in real time at 1 kHz over "
        "udpm LCM, idle and with a CPU load; prints a table and writes a JSON file. Run it "
        "inside scripts/netns-run (or on a host with a multicast route).");
    evoloco::add_bus_options(cfg.options());
    evoloco::add_timing_bench_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;

    const int load = cfg.get_in_range<int>("load", 0, 256);
    const bool idle = cfg.get<bool>("idle");
    if (!idle && load == 0) cfg.fail("idle", "is false and --load is 0: nothing to run");
    const std::filesystem::path json = std::filesystem::absolute(cfg.get_path("json"));
    const evoloco::BenchOptions o = evoloco::timing_bench_options(cfg, json, EVOLOCO_SOURCE_DIR);

    if (o.url.rfind("udpm://", 0) == 0 && !lcm::LCM(o.url).good()) {
      std::fprintf(stderr,
                   "evoloco-timing-bench: error: LCM cannot open %s: this machine has no multicast "
                   "route (no network). Run it in a private network namespace:\n"
                   "  scripts/netns-run %s\n",
                   o.url.c_str(), argv[0]);
      return 3;
    }
    // The probe timestamps arrivals: it must not wait behind the load either.
    const evoloco::RealtimeReport rt =
        evoloco::apply_realtime({.fifo_priority = o.fifo_priority > 20 ? o.fifo_priority - 20 : 0,
                                 .lock_memory = false,
                                 .cpu = -1});
    std::fprintf(stderr, "evoloco-timing-bench: probe: %s\n", rt.fifo.text.c_str());
    std::string command;
    for (int i = 0; i < argc; ++i) {
      if (i > 0) command += ' ';
      command += argv[i];
    }

    std::vector<evoloco::PhaseResult> phases;
    const auto run = [&](const std::string& name, int workers) {
      std::fprintf(stderr, "evoloco-timing-bench: %s: %.0f s warm-up + %.0f s measured%s%s...\n",
                   name.c_str(), o.warmup_s, o.duration_s,
                   o.archive.empty() ? ", standing" : ", walking ",
                   o.archive.empty() ? "" : cfg.get<std::string>("headings").c_str());
      phases.push_back(evoloco::run_phase(o, name, workers));
      const auto& p = phases.back();
      if (!p.ok())
        std::fprintf(stderr, "evoloco-timing-bench: %s failed: %s\n", name.c_str(),
                     p.error.c_str());
      else
        std::fprintf(stderr, "evoloco-timing-bench: %s: %.2f Hz, compute p99 %.0f us\n",
                     name.c_str(), p.number("rate_hz"), p.number("compute_us.p99"));
    };
    if (idle) run("idle", 0);
    if (load > 0) run("load " + std::to_string(load), load);

    std::cout << evoloco::results_table(phases) << std::flush;
    std::filesystem::create_directories(json.parent_path());
    std::ofstream(json) << evoloco::results_json(phases, command, o);
    std::fprintf(stderr, "evoloco-timing-bench: results in %s (logs in %s)\n", json.c_str(),
                 o.work_dir.c_str());
    for (const auto& p : phases)
      if (!p.ok()) return 1;
    return 0;
  });
}
