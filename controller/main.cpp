// evoloco-controller: runs the selected policy of an archive on the robot over LCM.
#include <csignal>
#include <cstdio>
#include <fstream>

#include "controller/controller_node.h"
#include "controller/controller_options.h"
#include "core/timing/realtime.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
}

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-controller", [&] {
    evoloco::Config cfg("evoloco-controller",
                        "tracks a policy of an archive on the robot: SRBD reference, whole-body "
                        "IK, joint impedance commands over LCM",
                        "config/controller.ini");
    evoloco::add_bus_options(cfg.options());
    evoloco::add_controller_process_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;
    const evoloco::ControllerProcessSettings settings = evoloco::controller_process_settings(cfg);
    const evoloco::RobotModel robot = evoloco::RobotModel::load(settings.robot_file);
    const evoloco::ControllerParams params =
        evoloco::controller_params(cfg, robot, settings.robot_file);
    const evoloco::ControllerNodeOptions& node = settings.node;
    const std::string& mode = settings.mode_name;
    const std::string& report_file = settings.timing_report;

    evoloco::Controller controller(robot, params);
    if (const auto archive = evoloco::start_controller(controller, settings)) {
      std::fprintf(stderr, "evoloco-controller: archive %s (%s, %d cells) from %s\n",
                   archive->archive_id.c_str(), archive->gait.c_str(), archive->num_cells,
                   settings.archive_file.c_str());
    }
    evoloco::LcmBus bus(evoloco::bus_options(cfg));
    std::signal(SIGINT, [](int) { g_stop = 1; });
    std::signal(SIGTERM, [](int) { g_stop = 1; });
    std::fprintf(stderr, "evoloco-controller: %s at %.0f Hz on %s\n", mode.c_str(),
                 1.0 / params.dt_s, bus.url().c_str());
    evoloco::ControllerNode n(controller, bus, node);
    // After every big allocation (archive, buffers, histograms): mlockall then pins them all.
    const evoloco::RealtimeReport rt_report = evoloco::apply_realtime(settings.realtime);
    std::fprintf(stderr, "evoloco-controller: real-time settings: %s\n",
                 rt_report.summary().c_str());
    const int rc = n.run(g_stop);
    std::fprintf(stderr, "evoloco-controller: stopped (%ld ticks, %ld overruns)\n",
                 static_cast<long>(controller.status().ticks),
                 static_cast<long>(controller.status().overruns));
    const std::string drops = n.drop_text();
    std::fprintf(stderr, "evoloco-controller: messages dropped undecoded or unauthenticated: %s\n",
                 drops.empty() ? "none" : drops.c_str());
    if (node.mode == evoloco::ControllerNodeOptions::Mode::kLockstep) {
      std::fprintf(stderr,
                   "evoloco-controller: lockstep: %ld commands re-sent for states received again, "
                   "%ld late states ignored\n",
                   static_cast<long>(n.lockstep_resends()),
                   static_cast<long>(n.lockstep_late_states()));
    }
    std::fprintf(stderr, "evoloco-controller: timing after %.1f s warm-up: %s\n",
                 node.timing_warmup_s, n.tick_times().summary().c_str());
    if (!report_file.empty()) {
      std::ofstream out(report_file);
      out << "mode " << mode << "\n"
          << "rate_nominal_hz " << 1.0 / params.dt_s << "\n"
          << n.tick_times().report_text() << "realtime.fifo " << rt_report.fifo.text << "\n"
          << "realtime.fifo_applied " << rt_report.fifo.applied << "\n"
          << "realtime.memory " << rt_report.memory.text << "\n"
          << "realtime.memory_applied " << rt_report.memory.applied << "\n"
          << "realtime.affinity " << rt_report.affinity.text << "\n"
          << "realtime.affinity_applied " << rt_report.affinity.applied << "\n";
      if (!out) {
        std::fprintf(stderr, "evoloco-controller: error: cannot write timing.report '%s'\n",
                     report_file.c_str());
        return 1;
      }
    }
    return rc;
  });
}
