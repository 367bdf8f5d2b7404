#include "tools/timing/timing_bench_options.h"

#include <unistd.h>

#include <cstdlib>

#include "core/transport/lcm_bus.h"

namespace evoloco {

void add_timing_bench_options(po::options_description& options) {
  options.add_options()("duration-s", po::value<double>()->default_value(30),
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
}

BenchOptions timing_bench_options(const Config& cfg, const std::filesystem::path& json,
                                  const std::filesystem::path& source_dir) {
  BenchOptions o;
  o.duration_s = cfg.get_in_range<double>("duration-s", 1.0, 3600.0);
  o.warmup_s = cfg.get_in_range<double>("warmup-s", 0.0, 60.0);
  o.work_dir = cfg.get<std::string>("work-dir").empty()
                   ? json.parent_path()
                   : std::filesystem::absolute(cfg.get_path("work-dir"));
  if (const std::string a = cfg.get<std::string>("archive"); !a.empty()) {
    o.archive = std::filesystem::absolute(resolve_project_path(cfg.get_path("archive")));
    if (!std::filesystem::exists(o.archive)) cfg.fail("archive", "no such file");
  }
  const auto headings = cfg.get_numbers("headings");
  o.headings_deg.assign(headings.begin(), headings.end());
  o.heading_s = cfg.get_in_range<double>("heading-s", 0.5, 3600.0);
  o.fifo_priority = cfg.get_in_range<int>("fifo-priority", 0, 99);
  o.lock_memory = cfg.get<bool>("lock-memory");
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  // One CPU: the default CPU 1 does not exist; the controller then runs on any.
  o.controller_cpu = cpus < 2 && cfg.origin("controller-cpu") == "default"
                         ? -1
                         : cfg.get_in_range<int>("controller-cpu", -1, static_cast<int>(cpus) - 1);
  o.simulator_cpu = cfg.get_in_range<int>("simulator-cpu", -1, static_cast<int>(cpus) - 1);
  o.control_mode = cfg.get<std::string>("control-mode");
  if (o.control_mode != "real-time" && o.control_mode != "state-triggered") {
    cfg.fail("control-mode", "must be real-time or state-triggered");
  }
  const BusOptions bus = bus_options(cfg);
  o.url = bus.url.empty()
              ? (std::getenv("LCM_DEFAULT_URL") ? std::getenv("LCM_DEFAULT_URL") : kDefaultLcmUrl)
              : bus.url;
  // Its own channels by default, so a stack elsewhere on the network does not mix in.
  o.channel_suffix = cfg.origin("lcm.channel_suffix") == "default" && bus.channel_suffix.empty()
                         ? "_timing" + std::to_string(getpid())
                         : bus.channel_suffix;
  o.bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path();
  o.source_dir = source_dir;

  return o;
}

}  // namespace evoloco
