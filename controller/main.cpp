// evoloco-controller: runs the selected policy of an archive on the robot over LCM.
#include <csignal>
#include <cstdio>
#include <fstream>

#include "controller/controller_node.h"
#include "controller/controller_options.h"
#include "core/archive/archive_file.h"
#include "core/timing/realtime.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
}

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-controller", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-controller",
                        "tracks a policy of an archive on the robot: SRBD reference, whole-body "
                        "IK, joint impedance commands over LCM",
                        "config/controller.ini");
    evoloco::add_bus_options(cfg.options());
    evoloco::add_controller_options(cfg.options());
    cfg.options().add_options()("robot.file",
                                po::value<std::string>()->default_value("config/robots/anymal.ini"),
                                "robot description (URDF, feet, nominal stance)")(
        "archive", po::value<std::string>()->default_value(""),
        "archive file to load at start; empty: wait for EVOLOCO_ARCHIVE on the bus")(
        "control.mode", po::value<std::string>()->default_value("real-time"),
        "real-time (fixed-rate loop) or lockstep (one command per state)")(
        "control.state_timeout_ms", po::value<double>()->default_value(20),
        "ms without a robot state -> stale-state fault and damping (real-time mode)")(
        "control.lockstep_state_timeout_ms", po::value<double>()->default_value(2000),
        "lockstep mode: ms without a robot state -> stale-state fault and damping (the robot "
        "re-sends a state it has no answer to; keep this above its lockstep.resend_ms)")(
        "control.status_rate", po::value<double>()->default_value(10), "Hz, CONTROLLER_STATUS")(
        "control.reference_every", po::value<int>()->default_value(10),
        "publish SRBD_REFERENCE every N ticks while walking (0: never)")(
        "control.duration", po::value<double>()->default_value(0), "s, then exit; 0: until Ctrl-C")(
        "control.auto_stand", po::value<bool>()->default_value(false),
        "stand up as soon as the first robot state arrives")(
        "realtime.fifo_priority", po::value<int>()->default_value(0),
        "SCHED_FIFO priority of the loop (1-99); 0: normal scheduling")(
        "realtime.lock_memory", po::value<bool>()->default_value(false),
        "mlockall: no page faults in the loop")("realtime.cpu", po::value<int>()->default_value(-1),
                                                "pin to this CPU; -1: any")(
        "timing.warmup", po::value<double>()->default_value(1.0),
        "s after the first robot state before ticks count in the timing figures")(
        "timing.report", po::value<std::string>()->default_value(""),
        "file for the per-tick timing figures at exit (key value lines); empty: none");
    if (!cfg.parse(argc, argv)) return 0;
    const std::string robot_file =
        evoloco::resolve_project_path(cfg.get_path("robot.file")).string();
    const evoloco::RobotModel robot = evoloco::RobotModel::load(robot_file);
    const evoloco::ControllerParams params = evoloco::controller_params(cfg, robot, robot_file);
    evoloco::ControllerNodeOptions node;
    const std::string mode = cfg.get<std::string>("control.mode");
    if (mode == "real-time")
      node.mode = evoloco::ControllerNodeOptions::Mode::kRealTime;
    else if (mode == "lockstep")
      node.mode = evoloco::ControllerNodeOptions::Mode::kLockstep;
    else
      cfg.fail("control.mode", "must be real-time or lockstep");
    node.state_timeout_s =
        cfg.get_in_range<double>("control.state_timeout_ms", 1.0, 60000.0) * 1e-3;
    node.lockstep_state_timeout_s =
        cfg.get_in_range<double>("control.lockstep_state_timeout_ms", 1.0, 3600000.0) * 1e-3;
    node.status_rate_hz = cfg.get_in_range<double>("control.status_rate", 0.1, 1000.0);
    node.reference_every = cfg.get_in_range<int>("control.reference_every", 0, 1000000);
    node.duration_s = cfg.get_in_range<double>("control.duration", 0.0, 1e9);
    node.timing_warmup_s = cfg.get_in_range<double>("timing.warmup", 0.0, 1e6);
    const std::string report_file = cfg.get<std::string>("timing.report");
    evoloco::RealtimeRequest rt;
    rt.fifo_priority = cfg.get_in_range<int>("realtime.fifo_priority", 0, 99);
    rt.lock_memory = cfg.get<bool>("realtime.lock_memory");
    rt.cpu = cfg.get_in_range<int>("realtime.cpu", -1, 1023);

    evoloco::Controller controller(robot, params);
    if (const std::string a = cfg.get<std::string>("archive"); !a.empty()) {
      const evoloco::archive_t archive = evoloco::load_archive(cfg.get_path("archive"));
      controller.set_archive(archive);
      std::fprintf(stderr, "evoloco-controller: archive %s (%s, %d cells) from %s\n",
                   archive.archive_id.c_str(), archive.gait.c_str(), archive.num_cells, a.c_str());
    }
    if (cfg.get<bool>("control.auto_stand")) {
      evoloco::policy_select_t stand{};
      stand.command = evoloco::policy_select_t::COMMAND_STAND;
      controller.request(stand);
    }
    evoloco::LcmBus bus(evoloco::bus_options(cfg));
    std::signal(SIGINT, [](int) { g_stop = 1; });
    std::signal(SIGTERM, [](int) { g_stop = 1; });
    std::fprintf(stderr, "evoloco-controller: %s at %.0f Hz on %s\n", mode.c_str(),
                 1.0 / params.dt_s, bus.url().c_str());
    evoloco::ControllerNode n(controller, bus, node);
    // After every big allocation (archive, buffers, histograms): mlockall then pins them all.
    const evoloco::RealtimeReport rt_report = evoloco::apply_realtime(rt);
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
