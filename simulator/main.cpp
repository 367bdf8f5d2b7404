// evoloco-simulator: the ODE full-body robot on LCM. Publishes ROBOT_STATE, applies
// ROBOT_COMMAND, obeys SIM_CONTROL; real-time (default) or lockstep. See docs/simulator.md.

#include <csignal>
#include <cstdio>

#include "core/config/config.h"
#include "core/timing/realtime.h"
#include "core/transport/lcm_bus.h"
#include "simulator/sim_node.h"
#include "simulator/simulator_options.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace evoloco;
  return run_main("evoloco-simulator", [&] {
    Config cfg("evoloco-simulator",
               "The ODE full-body robot simulator: publishes ROBOT_STATE, applies ROBOT_COMMAND "
               "(joint impedance, torque limits, watchdog, validation), obeys SIM_CONTROL.",
               "config/simulator.ini");
    add_simulator_options(cfg.options());
    add_bus_options(cfg.options());
    cfg.options().add_options()(
        "sim.mode", po::value<std::string>()->default_value("real-time"),
        "real-time (paced to CLOCK_MONOTONIC) or lockstep (steps when state k is answered)")(
        "sim.publish_every", po::value<int>()->default_value(1),
        "physics steps per published ROBOT_STATE")(
        "sim.duration", po::value<double>()->default_value(0.0, "0.0"),
        "s of simulated time, then exit; 0: run until SIGINT/SIGTERM")(
        "sim.report_period", po::value<double>()->default_value(5.0, "5.0"),
        "s between status reports on stderr (0: only at exit)")(
        "lockstep.timeout_ms", po::value<int>()->default_value(2000),
        "ms without the command answering the published state")(
        "lockstep.on_timeout", po::value<std::string>()->default_value("exit"),
        "exit (status 3) or wait (warn and keep waiting)")(
        "lockstep.resend_ms", po::value<int>()->default_value(100),
        "ms between re-sends of the awaited state")(
        "push.force", po::value<std::string>()->default_value("0 0 0"),
        "N, world frame: scripted push at the trunk COM")(
        "push.duration", po::value<double>()->default_value(0.0, "0.0"),
        "s, scripted push duration")("push.at", po::value<double>()->default_value(-1.0, "-1.0"),
                                     "s of simulated time of the scripted push; < 0: none")(
        "push.frame", po::value<std::string>()->default_value("world"),
        "frame of push.force: world, or heading (x along the trunk's heading, y left, z up)")(
        "realtime.fifo_priority", po::value<int>()->default_value(0),
        "SCHED_FIFO priority (1-99) with mlockall; 0: normal scheduling")(
        "realtime.cpu", po::value<int>()->default_value(-1), "pin to this CPU; -1: any");
    if (!cfg.parse(argc, argv)) return 0;

    NodeOptions node;
    const std::string mode = cfg.get<std::string>("sim.mode");
    if (mode == "real-time") {
      node.mode = NodeOptions::Mode::kRealTime;
    } else if (mode == "lockstep") {
      node.mode = NodeOptions::Mode::kLockstep;
    } else {
      cfg.fail("sim.mode", "must be 'real-time' or 'lockstep'");
    }
    node.publish_every = cfg.get_in_range<int>("sim.publish_every", 1, 1000);
    node.duration_s = cfg.get_in_range<double>("sim.duration", 0.0, 1e9);
    node.report_s = cfg.get_in_range<double>("sim.report_period", 0.0, 1e6);
    node.lockstep_timeout_ms = cfg.get_in_range<int>("lockstep.timeout_ms", 1, 3'600'000);
    node.lockstep_resend_ms = cfg.get_in_range<int>("lockstep.resend_ms", 1, 60'000);
    const std::string on_timeout = cfg.get<std::string>("lockstep.on_timeout");
    if (on_timeout != "exit" && on_timeout != "wait") {
      cfg.fail("lockstep.on_timeout", "must be 'exit' or 'wait'");
    }
    node.lockstep_exit_on_timeout = on_timeout == "exit";
    const auto force = cfg.get_numbers("push.force", 3);
    node.push_force_world = {force[0], force[1], force[2]};
    node.push_duration_s = cfg.get_in_range<double>("push.duration", 0.0, 1e6);
    node.push_at_s = cfg.get<double>("push.at");
    const std::string push_frame = cfg.get<std::string>("push.frame");
    if (push_frame != "world" && push_frame != "heading") {
      cfg.fail("push.frame", "must be 'world' or 'heading'");
    }
    node.push_heading_frame = push_frame == "heading";
    const int priority = cfg.get_in_range<int>("realtime.fifo_priority", 0, 99);
    const int cpu = cfg.get_in_range<int>("realtime.cpu", -1, 4095);

    const SimulatorParams params = simulator_params(cfg);
    Simulator sim(load_robot(cfg), params);
    for (const auto& w : sim.world().warnings()) {
      std::fprintf(stderr, "evoloco-simulator: warning: %s\n", w.c_str());
    }
    LcmBus bus(bus_options(cfg));

    if (priority > 0 || cpu >= 0) {
      const RealtimeReport rt =
          apply_realtime({.fifo_priority = priority, .lock_memory = priority > 0, .cpu = cpu});
      std::fprintf(stderr, "evoloco-simulator: real-time settings: %s\n", rt.summary().c_str());
    }
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    std::fprintf(stderr,
                 "evoloco-simulator: %s, %d joints, %d feet, %.2f kg, %s mode, dt %.4f s, %s, "
                 "mu %.2f, payload %.2f kg, state delay %d steps, command loss %.3f, on %s\n",
                 sim.robot().name().c_str(), sim.robot().num_joints(), sim.world().num_feet(),
                 sim.world().total_mass(), mode.c_str(), params.world.dt_s,
                 to_string(params.world.stepper), params.world.mu, params.world.payload_mass_kg,
                 params.link.state_delay_steps, params.link.command_loss, bus.url().c_str());
    SimNode runner(sim, bus, node);
    return runner.run(g_stop);
  });
}
