// evoloco-lcm-sample: publishes a sample robot state (a robot standing, joints swaying) at a
// fixed rate, to check lcm-spy, loggers and the network set-up.
#include <evoloco/robot_state_t.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include "core/robot/gravity.h"
#include "core/robot/robot_model.h"
#include "core/transport/lcm_bus.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
}

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-lcm-sample", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-lcm-sample",
                        "publishes a sample ROBOT_STATE "
                        "(a robot standing still, joints swaying slowly) to check "
                        "lcm-spy and the network");
    evoloco::add_bus_options(cfg.options());
    cfg.options().add_options()("rate", po::value<double>()->default_value(50), "Hz")(
        "duration", po::value<double>()->default_value(-1), "s, -1: until Ctrl-C")(
        "robot", po::value<std::string>()->default_value("config/robots/anymal.ini"),
        "robot description file");
    if (!cfg.parse(argc, argv)) return 0;
    const double rate = cfg.get_in_range<double>("rate", 0.1, 10000);
    const double duration = cfg.get<double>("duration");
    const auto robot =
        evoloco::RobotModel::load(evoloco::resolve_project_path(cfg.get_path("robot")));
    evoloco::LcmBus bus(evoloco::bus_options(cfg));
    std::signal(SIGINT, [](int) { g_stop = 1; });
    std::signal(SIGTERM, [](int) { g_stop = 1; });

    evoloco::robot_state_t state{};
    state.num_joints = robot.num_joints();
    state.joint_names = robot.joint_names();
    state.q.resize(state.num_joints);
    state.qd.assign(state.num_joints, 0.0);
    state.tau.assign(state.num_joints, 0.0);
    state.base_pos_world[2] = robot.srbd_parameters().base_height;
    state.base_quat_world[0] = 1;
    state.num_feet = robot.num_legs();
    state.foot_names = robot.foot_names();
    state.foot_contact.assign(state.num_feet, true);
    const double weight_per_foot =
        robot.srbd_parameters().mass * evoloco::kStandardGravity / state.num_feet;
    state.foot_force_world.assign(state.num_feet, {0.0, 0.0, weight_per_foot});
    state.last_command_seq = -1;

    std::printf("evoloco-lcm-sample: publishing ROBOT_STATE%s at %.1f Hz on %s\n",
                bus.channel("").c_str(), rate, bus.url().c_str());
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    for (int64_t k = 0; !g_stop; ++k) {
      const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (duration >= 0 && t > duration) break;
      for (int j = 0; j < state.num_joints; ++j) {
        state.q[j] = robot.nominal_q()[j] + 0.05 * std::sin(2 * M_PI * 0.5 * t + j);
        state.qd[j] = 0.05 * 2 * M_PI * 0.5 * std::cos(2 * M_PI * 0.5 * t + j);
      }
      state.utime = evoloco::wall_utime();
      state.seq = k;
      bus.publish("ROBOT_STATE", state);
      next += std::chrono::microseconds(static_cast<int64_t>(1e6 / rate));
      std::this_thread::sleep_until(next);
    }
    return 0;
  });
}
