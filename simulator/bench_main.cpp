// evoloco-sim-bench: physics steps per second of the ODE robot standing under joint PD, with
// dWorldStep and dWorldQuickStep, as real-time factor and 10-second episodes per second; and,
// in the same run, 10-second episodes per second of the SRBD model (core/srbd, the scalar
// reference evaluator, one thread) for the paper's comparison.
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "core/config/config.h"
#include "simulator/sim_bench.h"
#include "simulator/simulator_options.h"

int main(int argc, char** argv) {
  using namespace evoloco;
  return run_main("evoloco-sim-bench", [&] {
    Config cfg("evoloco-sim-bench",
               "Times the ODE robot standing under joint PD with both ODE steppers.",
               "config/simulator.ini");
    add_simulator_options(cfg.options());
    add_sim_bench_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;
    SimulatorParams params = simulator_params(cfg);
    const RobotModel robot = load_robot(cfg);
    const double seconds = cfg.get_in_range<double>("bench.seconds", 0.01, 1e4);
    const int repeats = cfg.get_in_range<int>("bench.repeats", 1, 100);
    const double kp = cfg.get<double>("bench.kp");
    const double kd = cfg.get<double>("bench.kd");
    const int steps = static_cast<int>(seconds / params.world.dt_s + 0.5);

    std::printf("robot %s: %d joints, dt %.4f s, %d steps (%.1f s) per run, best of %d\n",
                robot.name().c_str(), robot.num_joints(), params.world.dt_s, steps, seconds,
                repeats);
    std::printf("%-28s %12s %10s %14s %10s\n", "stepper", "steps/s", "RTF", "10s-episodes/s",
                "height_m");
    double full_body_eps = 0;  // 10-second episodes/s with the configured stepper
    for (const Stepper stepper : {Stepper::kStep, Stepper::kQuickStep}) {
      params.world.stepper = stepper;
      SimBenchFigures best;
      for (int r = 0; r < repeats; ++r) {
        const SimBenchFigures f = run_standing(robot, params, steps, kp, kd);
        if (f.steps_per_s > best.steps_per_s) best = f;
      }
      char name[64];
      std::snprintf(name, sizeof name, "%s",
                    stepper == Stepper::kStep ? "dWorldStep" : "dWorldQuickStep");
      if (stepper == Stepper::kQuickStep) {
        std::snprintf(name, sizeof name, "dWorldQuickStep (%d it)", params.world.quick_iterations);
      }
      const double episode_steps = 10.0 / params.world.dt_s;
      std::printf("%-28s %12.0f %10.1f %14.2f %10.4f\n", name, best.steps_per_s,
                  best.steps_per_s * params.world.dt_s, best.steps_per_s / episode_steps,
                  best.final_height_m);
      if (stepper == simulator_params(cfg).world.stepper)
        full_body_eps = best.steps_per_s / episode_steps;
    }
    const int srbd_episodes = cfg.get_in_range<int>("bench.srbd_episodes", 0, 10'000'000);
    if (srbd_episodes > 0) {
      const SrbdBenchFigures srbd =
          run_srbd_episodes(robot, srbd_episodes, cfg.get<unsigned>("bench.seed"));
      std::printf(
          "\n10-second episodes per second, one thread (paper: 45,504 SRBD vs 11.3 full body)\n");
      std::printf("  full body (ODE, %s, dt %.4f s)   %10.2f episodes/s\n",
                  to_string(simulator_params(cfg).world.stepper), params.world.dt_s, full_body_eps);
      std::printf(
          "  SRBD (scalar reference, dt %.2f s)  %10.0f episodes/s (%.0f steps/s, %d episodes)\n",
          srbd.dt_s, srbd.episodes_per_s, srbd.steps_per_s, srbd_episodes);
      std::printf("  ratio SRBD / full body                %10.0f x\n",
                  srbd.episodes_per_s / full_body_eps);
    }
    const int threads = cfg.get_in_range<int>("bench.threads", 1, 256);
    if (threads > 1 && srbd_episodes > 0) {
      // Both workloads on `threads` threads at once, each with its own world / model; the
      // aggregate rate is total work over the group's wall time.
      const auto timed = [&](auto&& work) {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t) pool.emplace_back(work, t);
        for (auto& th : pool) th.join();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      };
      SimulatorParams chosen = simulator_params(cfg);
      const double body_s = timed([&](int) { run_standing(robot, chosen, steps, kp, kd); });
      const int per_thread = std::max(1, srbd_episodes / threads);
      const double srbd_s = timed([&](int t) {
        run_srbd_episodes(robot, per_thread,
                          cfg.get<unsigned>("bench.seed") + static_cast<unsigned>(t));
      });
      const double body_eps = threads * steps / (10.0 / params.world.dt_s) / body_s;
      const double srbd_eps = static_cast<double>(threads) * per_thread / srbd_s;
      std::printf("\n10-second episodes per second, %d threads at once\n", threads);
      std::printf("  full body                              %10.2f episodes/s\n", body_eps);
      std::printf("  SRBD (scalar reference)                %10.0f episodes/s\n", srbd_eps);
      std::printf("  ratio SRBD / full body                 %10.0f x\n", srbd_eps / body_eps);
    }
    return 0;
  });
}
