// evoloco-lcm-relay: joins the robot's LCM URL and the control side's URL and impairs the
// robot link (loss, delay, jitter, duplication, reordering; blackouts on SIGUSR1) by seeded
// random choice. See tools/faults/lcm_relay.h and docs/faults.md.
#include <csignal>
#include <cstdio>
#include <sstream>

#include "core/config/config.h"
#include "core/timing/realtime.h"
#include "core/transport/lcm_bus.h"
#include "tools/faults/lcm_relay.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_blackout = 0;
void on_stop(int) {
  g_stop = 1;
}
void on_blackout(int) {
  g_blackout = 1;
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-lcm-relay", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg(
        "evoloco-lcm-relay",
        "relays LCM between the robot's URL and the control side's URL and impairs the robot "
        "link: ROBOT_STATE and ROBOT_COMMAND lose, delay, duplicate and reorder messages by "
        "seeded random choice; SIGUSR1 starts a blackout (every impaired message dropped for "
        "--blackout-ms). Start the robot with --lcm.url ROBOT_URL and everything else on the "
        "control URL. Prints its counters at exit (SIGINT/SIGTERM).");
    cfg.options().add_options()(
        "robot-url", po::value<std::string>()->default_value("udpm://239.255.76.68:7668?ttl=0"),
        "LCM URL of the robot side (simulator or driver)")(
        "control-url", po::value<std::string>()->default_value(evoloco::kDefaultLcmUrl),
        "LCM URL of the control side (controller, logger, tools)")(
        "lcm.channel_suffix", po::value<std::string>()->default_value(""),
        "suffix of every channel name (as the stack's --lcm.channel_suffix)")(
        "impaired", po::value<std::string>()->default_value("ROBOT_STATE ROBOT_COMMAND"),
        "base channel names that are impaired")(
        "to-robot", po::value<std::string>()->default_value("ROBOT_COMMAND SIM_CONTROL"),
        "base channel names relayed control -> robot; all others go robot -> control")(
        "loss-pct", po::value<double>()->default_value(0), "% of impaired messages dropped")(
        "delay-ms", po::value<double>()->default_value(0), "ms every impaired message is held")(
        "jitter-ms", po::value<double>()->default_value(0), "ms, uniform extra delay [0, jitter]")(
        "duplicate-pct", po::value<double>()->default_value(0), "% of messages sent twice")(
        "reorder-pct", po::value<double>()->default_value(0),
        "% of messages held back --reorder-ms more, so later ones overtake them")(
        "reorder-ms", po::value<double>()->default_value(3), "ms, hold of a reordered message")(
        "seed", po::value<uint64_t>()->default_value(1), "seed of every random choice")(
        "blackout-ms", po::value<double>()->default_value(50),
        "ms of a blackout started by SIGUSR1")(
        "report-s", po::value<double>()->default_value(0),
        "s between counter reports on stderr; 0: only at exit")(
        "fifo-priority", po::value<int>()->default_value(0),
        "SCHED_FIFO priority (needs CAP_SYS_NICE); 0: normal scheduling");
    if (!cfg.parse(argc, argv)) return 0;

    evoloco::RelayOptions o;
    o.robot_url = cfg.get<std::string>("robot-url");
    o.control_url = cfg.get<std::string>("control-url");
    o.channel_suffix = cfg.get<std::string>("lcm.channel_suffix");
    o.impaired = words(cfg.get<std::string>("impaired"));
    o.to_robot = words(cfg.get<std::string>("to-robot"));
    o.impairment.loss = cfg.get_in_range<double>("loss-pct", 0, 100) / 100;
    o.impairment.delay_ms = cfg.get_in_range<double>("delay-ms", 0, 60'000);
    o.impairment.jitter_ms = cfg.get_in_range<double>("jitter-ms", 0, 60'000);
    o.impairment.duplicate = cfg.get_in_range<double>("duplicate-pct", 0, 100) / 100;
    o.impairment.reorder = cfg.get_in_range<double>("reorder-pct", 0, 100) / 100;
    o.impairment.reorder_ms = cfg.get_in_range<double>("reorder-ms", 0, 60'000);
    o.impairment.seed = cfg.get<uint64_t>("seed");
    o.blackout_ms = cfg.get_in_range<double>("blackout-ms", 0, 60'000);
    const double report_s = cfg.get_in_range<double>("report-s", 0, 3600);
    const int fifo = cfg.get_in_range<int>("fifo-priority", 0, 99);

    evoloco::LcmRelay relay(o);
    if (fifo > 0) {
      const auto rt = evoloco::apply_realtime({.fifo_priority = fifo});
      std::fprintf(stderr, "evoloco-lcm-relay: %s\n", rt.fifo.text.c_str());
    }
    std::signal(SIGINT, on_stop);
    std::signal(SIGTERM, on_stop);
    std::signal(SIGUSR1, on_blackout);
    std::fprintf(stderr,
                 "evoloco-lcm-relay: robot %s <-> control %s; impaired %s: loss %.2f %%, delay "
                 "%.2f ms + jitter %.2f ms, duplicate %.2f %%, reorder %.2f %% (+%.2f ms), seed "
                 "%llu; SIGUSR1: %.0f ms blackout\n",
                 o.robot_url.c_str(), o.control_url.c_str(),
                 cfg.get<std::string>("impaired").c_str(), o.impairment.loss * 100,
                 o.impairment.delay_ms, o.impairment.jitter_ms, o.impairment.duplicate * 100,
                 o.impairment.reorder * 100, o.impairment.reorder_ms,
                 static_cast<unsigned long long>(o.impairment.seed), o.blackout_ms);
    const int64_t report_ns = static_cast<int64_t>(report_s * 1e9);
    int64_t next_report = evoloco::wall_utime() * 1000 + report_ns;
    while (!g_stop) {
      if (g_blackout) {
        g_blackout = 0;
        relay.start_blackout();
        std::fprintf(stderr, "evoloco-lcm-relay: blackout %lld (%.0f ms)\n",
                     static_cast<long long>(relay.blackouts()), o.blackout_ms);
      }
      relay.spin(10);
      if (report_ns > 0 && evoloco::wall_utime() * 1000 >= next_report) {
        std::fprintf(stderr, "evoloco-lcm-relay: status:\n%s", relay.stats_text().c_str());
        next_report += report_ns;
      }
    }
    std::fprintf(stderr, "evoloco-lcm-relay: exit after %lld blackouts:\n%s",
                 static_cast<long long>(relay.blackouts()), relay.stats_text().c_str());
    return 0;
  });
}
