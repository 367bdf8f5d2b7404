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

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-timing-bench", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg(
        "evoloco-timing-bench",
        "times the stack: evoloco-simulator and evoloco-controller in real time at 1 kHz over "
        "udpm LCM, idle and with a CPU load; prints a table and writes a JSON file. Run it "
        "inside scripts/netns-run (or on a host with a multicast route).");
    evoloco::add_bus_options(cfg.options());
    cfg.options().add_options()("duration-s", po::value<double>()->default_value(30),
                                "s measured per phase")(
        "warmup-s", po::value<double>()->default_value(3),
        "s after the first robot state before measuring (stand-up and settling)")(
        "load", po::value<int>()->default_value(2),
        "CPU burners of the second phase (0: only the idle phase)")(
        "idle", po::value<bool>()->default_value(true), "run the idle phase")(
        "json", po::value<std::string>()->default_value("out/timing/timing.json"),
        "JSON file of the results")("work-dir", po::value<std::string>()->default_value(""),
                                    "process logs and controller reports; empty: beside --json")(
        "archive", po::value<std::string>()->default_value(""),
        "archive to walk during the measurement; empty: the robot stands")(
        "headings", po::value<std::string>()->default_value("0 90 180 -90"),
        "deg, headings walked in turn (with --archive)")(
        "heading-s", po::value<double>()->default_value(5), "s per heading")(
        "fifo-priority", po::value<int>()->default_value(80),
        "SCHED_FIFO priority of controller and simulator (the bench runs 20 below); 0: none")(
        "lock-memory", po::value<bool>()->default_value(true), "mlockall in the controller")(
        "controller-cpu", po::value<int>()->default_value(1),
        "CPU of the controller; -1: any (so on a one-CPU machine)")(
        "simulator-cpu", po::value<int>()->default_value(0), "CPU of the simulator; -1: any")(
        "control-mode", po::value<std::string>()->default_value("real-time"),
        "controller loop: real-time (its own 1 kHz clock) or state-triggered (each arriving "
        "state starts a tick)");
    if (!cfg.parse(argc, argv)) return 0;

    evoloco::BenchOptions o;
    o.duration_s = cfg.get_in_range<double>("duration-s", 1.0, 3600.0);
    o.warmup_s = cfg.get_in_range<double>("warmup-s", 0.0, 60.0);
    const int load = cfg.get_in_range<int>("load", 0, 256);
    const bool idle = cfg.get<bool>("idle");
    if (!idle && load == 0) cfg.fail("idle", "is false and --load is 0: nothing to run");
    const std::filesystem::path json = std::filesystem::absolute(cfg.get_path("json"));
    o.work_dir = cfg.get<std::string>("work-dir").empty()
                     ? json.parent_path()
                     : std::filesystem::absolute(cfg.get_path("work-dir"));
    if (const std::string a = cfg.get<std::string>("archive"); !a.empty()) {
      o.archive = std::filesystem::absolute(evoloco::resolve_project_path(cfg.get_path("archive")));
      if (!std::filesystem::exists(o.archive)) cfg.fail("archive", "no such file");
    }
    const auto headings = cfg.get_numbers("headings");
    o.headings_deg.assign(headings.begin(), headings.end());
    o.heading_s = cfg.get_in_range<double>("heading-s", 0.5, 3600.0);
    o.fifo_priority = cfg.get_in_range<int>("fifo-priority", 0, 99);
    o.lock_memory = cfg.get<bool>("lock-memory");
    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    // One CPU: the default CPU 1 does not exist; the controller then runs on any.
    o.controller_cpu =
        cpus < 2 && cfg.origin("controller-cpu") == "default"
            ? -1
            : cfg.get_in_range<int>("controller-cpu", -1, static_cast<int>(cpus) - 1);
    o.simulator_cpu = cfg.get_in_range<int>("simulator-cpu", -1, static_cast<int>(cpus) - 1);
    o.control_mode = cfg.get<std::string>("control-mode");
    if (o.control_mode != "real-time" && o.control_mode != "state-triggered") {
      cfg.fail("control-mode", "must be real-time or state-triggered");
    }
    const evoloco::BusOptions bus = evoloco::bus_options(cfg);
    o.url = bus.url.empty() ? (std::getenv("LCM_DEFAULT_URL") ? std::getenv("LCM_DEFAULT_URL")
                                                              : evoloco::kDefaultLcmUrl)
                            : bus.url;
    // Its own channels by default, so a stack elsewhere on the network does not mix in.
    o.channel_suffix = cfg.origin("lcm.channel_suffix") == "default" && bus.channel_suffix.empty()
                           ? "_timing" + std::to_string(getpid())
                           : bus.channel_suffix;
    o.bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path();
    o.source_dir = EVOLOCO_SOURCE_DIR;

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
