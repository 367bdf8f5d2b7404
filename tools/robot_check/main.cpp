// evoloco-robot-check: conformance check of a robot process (the simulator in real-time mode or a
// hardware driver) against the hardware contract, docs/lcm-interface.md. Prints a pass/fail
// table; exit status 0 when every check passes, 1 when one fails, 2 on a usage error.
#include <cstdio>

#include "core/config/config.h"
#include "core/robot/robot_model.h"
#include "core/transport/lcm_bus.h"
#include "tools/robot_check/robot_checker.h"

int main(int argc, char** argv) {
  using namespace evoloco;
  return run_main("evoloco-robot-check", [&] {
    Config cfg("evoloco-robot-check",
               "Drives a robot process over LCM (ROBOT_STATE in, ROBOT_COMMAND out) and checks it "
               "against the hardware contract: state rate and seq order, the command law, the "
               "watchdog to damping, rejection of stale, out-of-order, non-finite and mis-sized "
               "commands. The robot must run in real-time mode; it receives small hold torques "
               "(a real robot should be hung up). Exit status 0: conformant, 1: a check failed.");
    add_bus_options(cfg.options());
    cfg.options().add_options()(
        "check.robot", po::value<std::string>()->default_value("config/robots/anymal.ini"),
        "robot description: joint order and torque limits to expect (\"\" : take the robot's)")(
        "check.state_rate", po::value<double>()->default_value(1000.0, "1000"),
        "Hz, expected ROBOT_STATE rate")("check.rate_tolerance",
                                         po::value<double>()->default_value(0.1, "0.1"),
                                         "relative tolerance on the mean state rate")(
        "check.command_rate", po::value<double>()->default_value(1000.0, "1000"),
        "Hz, rate of the checker's commands")(
        "check.watchdog_ms", po::value<double>()->default_value(20.0, "20"),
        "ms, the robot's watchdog time (simulator: safety.watchdog_ms)")(
        "check.watchdog_tolerance_ms", po::value<double>()->default_value(5.0, "5"),
        "ms beyond watchdog_ms allowed for the best trial (includes LCM latency)")(
        "check.watchdog_trials", po::value<int>()->default_value(3), "watchdog trials")(
        "check.startup_timeout", po::value<double>()->default_value(10.0, "10"),
        "s to wait for the first ROBOT_STATE")("check.kp",
                                               po::value<double>()->default_value(40.0, "40"),
                                               "N m/rad, stiffness of the hold command")(
        "check.kd", po::value<double>()->default_value(1.0, "1"),
        "N m s/rad, damping of the hold command")(
        "check.law_tolerance", po::value<double>()->default_value(0.2, "0.2"),
        "N m (+ 2% of |tau|), measured tau vs the command law")(
        "check.damping_kd_max", po::value<double>()->default_value(10.0, "10"),
        "N m s/rad, largest damping gain accepted in watchdog damping")(
        "check.stale_age", po::value<int>()->default_value(1000),
        "states: how old (and how far in the future) the stale test commands are; must exceed "
        "the robot's allowed age")(
        "check.clamp", po::value<bool>()->default_value(true),
        "check the torque clamp: 20 ms of tau_ff = limit + 10 N m on the first joint")(
        "check.verbose", po::bool_switch(), "progress on stderr");
    if (!cfg.parse(argc, argv)) return 0;

    CheckOptions o;
    o.state_rate_hz = cfg.get_in_range<double>("check.state_rate", 1.0, 100000.0);
    o.rate_tolerance = cfg.get_in_range<double>("check.rate_tolerance", 0.0, 1.0);
    o.command_rate_hz = cfg.get_in_range<double>("check.command_rate", 50.0, 100000.0);
    o.watchdog_ms = cfg.get_in_range<double>("check.watchdog_ms", 1.0, 10000.0);
    o.watchdog_tolerance_ms = cfg.get_in_range<double>("check.watchdog_tolerance_ms", 0.0, 10000.0);
    o.watchdog_trials = cfg.get_in_range<int>("check.watchdog_trials", 1, 100);
    o.startup_timeout_s = cfg.get_in_range<double>("check.startup_timeout", 0.1, 3600.0);
    o.kp = cfg.get_in_range<double>("check.kp", 0.0, 1000.0);
    o.kd = cfg.get_in_range<double>("check.kd", 0.0, 100.0);
    o.law_tolerance_nm = cfg.get_in_range<double>("check.law_tolerance", 0.0, 100.0);
    o.damping_kd_max = cfg.get_in_range<double>("check.damping_kd_max", 0.0, 1000.0);
    o.stale_age = cfg.get_in_range<int>("check.stale_age", 1, 1'000'000);
    o.verbose = cfg.get<bool>("check.verbose");
    o.clamp = cfg.get<bool>("check.clamp");
    const std::string robot_file = cfg.get<std::string>("check.robot");
    if (!robot_file.empty()) {
      const RobotModel robot = RobotModel::load(resolve_project_path(robot_file));
      o.joint_names = robot.joint_names();
      for (const auto& j : robot.joints()) o.effort_limits.push_back(j.effort_limit);
    }
    LcmBus bus(bus_options(cfg));
    RobotChecker checker(bus, o);
    const auto rows = checker.run();
    print_table(rows, stdout);
    std::fflush(stdout);
    return all_passed(rows) ? 0 : 1;
  });
}
