// evoloco-mission: runs a mission plan ("walk 0 5; walk 90 5; goto 0 0; stop") on the driven
// robot and writes DIR/mission.json, DIR/mission.svg (the path with the asked headings) and
// DIR/path.csv. In-process by default (controller and ODE simulator coupled tick by tick:
// deterministic); --live sends the plan to a running stack over LCM.
#include <cstdio>

#include "controller/controller_options.h"
#include "core/archive/archive_file.h"
#include "core/transport/lcm_bus.h"
#include "simulator/simulator_options.h"
#include "tools/mission/robots.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-mission", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-mission",
                        "runs a mission plan on the driven robot: evoloco-mission --archive A "
                        "--plan \"walk 0 5; walk 90 5; walk -135 5; goto 0 0; stop\" --out DIR",
                        "config/mission.ini");
    evoloco::add_simulator_options(cfg.options());
    evoloco::add_controller_options(cfg.options());
    evoloco::add_bus_options(cfg.options());
    cfg.options().add_options()("archive", po::value<std::string>(),
                                "archive file (archive.lcmbin); in-process only")(
        "plan", po::value<std::string>(),
        "';'-separated steps: walk HEADING_DEG SECONDS | goto X Y [YAW_DEG] | stop")(
        "out", po::value<std::string>()->default_value("out/mission"), "output directory")(
        "live", po::value<bool>()->default_value(false)->implicit_value(true),
        "send the plan to a running stack over LCM instead of running it in-process")(
        "reset-on-fall", po::value<bool>()->default_value(false)->implicit_value(true),
        "after a fall: reset the (simulated) robot, stand and go on with the next step")(
        "goto-timeout-s", po::value<double>()->default_value(90.0),
        "s, a goto step ends after this at the latest")(
        "wait-s", po::value<double>()->default_value(20.0),
        "--live: s to wait for the stack's first ROBOT_STATE and CONTROLLER_STATUS");
    if (!cfg.parse(argc, argv)) return 0;
    if (!cfg.has("plan")) cfg.fail("plan", "is required, e.g. \"walk 0 5; goto 0 0\"");
    const std::string plan_text = cfg.get<std::string>("plan");
    std::vector<evoloco::PlanStep> plan;
    try {
      plan = evoloco::parse_plan(plan_text);
    } catch (const std::invalid_argument& e) {
      cfg.fail("plan", e.what());
    }
    evoloco::MissionOptions opt;
    opt.reset_on_fall = cfg.get<bool>("reset-on-fall");
    opt.goto_timeout_s = cfg.get_in_range<double>("goto-timeout-s", 1.0, 3600.0);
    const std::string out = cfg.get<std::string>("out");
    const bool live = cfg.get<bool>("live");
    evoloco::MissionResult result;
    std::string archive_id;
    if (live) {
      evoloco::LcmBus bus(evoloco::bus_options(cfg));
      evoloco::LiveRobot robot(bus, cfg.get_in_range<double>("wait-s", 0.1, 3600.0));
      std::fprintf(stderr, "evoloco-mission: live, plan of %zu steps on %s\n", plan.size(),
                   bus.channel("POLICY_SELECT").c_str());
      result = evoloco::run_mission(robot, plan, opt);
    } else {
      if (!cfg.has("archive")) cfg.fail("archive", "is required in-process (an archive.lcmbin)");
      const evoloco::archive_t archive = evoloco::load_archive(cfg.get<std::string>("archive"));
      archive_id = archive.archive_id;
      const evoloco::RobotModel robot_model = evoloco::load_robot(cfg);
      const evoloco::ControllerParams ctrl = evoloco::controller_params(
          cfg, robot_model, evoloco::resolve_project_path(cfg.get_path("robot.file")).string());
      evoloco::InProcessRobot robot(robot_model, evoloco::simulator_params(cfg), ctrl, archive);
      std::fprintf(stderr, "evoloco-mission: in-process, archive %s (%s), plan of %zu steps\n",
                   archive.archive_id.c_str(), archive.gait.c_str(), plan.size());
      result = evoloco::run_mission(robot, plan, opt);
    }
    evoloco::write_mission(out, result, plan_text, archive_id, live ? "live" : "in-process");
    std::printf("evoloco-mission: %s, goal error %s; wrote %s/mission.json and mission.svg\n",
                result.fell ? "FELL" : "no fall",
                result.goal_error_m ? (std::to_string(*result.goal_error_m) + " m").c_str() : "-",
                out.c_str());
    return result.fell ? 1 : 0;
  });
}
