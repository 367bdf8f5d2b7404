#include "simulator/sim_bench.h"

#include <chrono>
#include <random>
#include <vector>

#include "core/srbd/episode.h"

namespace evoloco {

void add_sim_bench_options(po::options_description& options) {
  options.add_options()("bench.seconds", po::value<double>()->default_value(10.0, "10.0"),
                        "s of simulated time per stepper")(
      "bench.repeats", po::value<int>()->default_value(3), "runs per stepper (best is kept)")(
      "bench.kp", po::value<double>()->default_value(200.0, "200.0"), "N m/rad")(
      "bench.kd", po::value<double>()->default_value(4.0, "4.0"), "N m s/rad")(
      "bench.srbd_episodes", po::value<int>()->default_value(2000),
      "SRBD episodes timed for the comparison (0: skip)")(
      "bench.seed", po::value<unsigned>()->default_value(1), "seed of the SRBD policies")(
      "bench.threads", po::value<int>()->default_value(2),
      "also time this many threads at once, one world / model each (1: skip)");
  // The process's own options may be in the shared INI file: accept and ignore them.
  options.add_options()("sim.mode", po::value<std::string>(), "")(
      "sim.publish_every", po::value<int>(), "")("sim.duration", po::value<double>(), "")(
      "sim.report_period", po::value<double>(), "")("lockstep.timeout_ms", po::value<int>(), "")(
      "lockstep.on_timeout", po::value<std::string>(), "")(
      "lockstep.resend_ms", po::value<int>(), "")("push.force", po::value<std::string>(), "")(
      "push.duration", po::value<double>(), "")("push.at", po::value<double>(), "")(
      "realtime.fifo_priority", po::value<int>(), "")("lcm.url", po::value<std::string>(), "")(
      "lcm.channel_suffix", po::value<std::string>(), "");
}

SimBenchFigures run_standing(const RobotModel& robot, const SimulatorParams& params, int steps,
                             double kp, double kd) {
  Simulator sim(robot, params);
  sim.reset();
  joint_command_t cmd;
  const int n = robot.num_joints();
  cmd.num_joints = n;
  cmd.mode = joint_command_t::MODE_IMPEDANCE;
  cmd.tau_ff.assign(n, 0.0);
  cmd.q_des.assign(robot.nominal_q().data(), robot.nominal_q().data() + n);
  cmd.qd_des.assign(n, 0.0);
  cmd.kp.assign(n, kp);
  cmd.kd.assign(n, kd);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    cmd.seq = k;
    cmd.state_seq = sim.seq();
    sim.set_command(cmd);
    sim.step();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {steps / s, sim.state().base_pos_world[2]};
}

SrbdBenchFigures run_srbd_episodes(const RobotModel& robot, int episodes, unsigned seed) {
  const SrbdModel model(SrbdModelParameters::from_robot(robot.srbd_parameters(), SrbdOptions{}),
                        Gait::trot());
  const PolicyRunner runner(model, ForceMapping{});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> weight(-0.1f, 0.1f);
  std::vector<std::vector<float>> params(episodes);
  for (auto& p : params) {
    p.resize(runner.shape().num_params());
    for (float& w : p) w = weight(rng);
  }
  const EpisodeRules rules;  // 1000 steps of 0.01 s, violations penalised (no early end)
  const FitnessWeights weights;
  int64_t steps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& p : params) steps += run_episode(runner, p, rules, weights, 180).steps;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {static_cast<double>(steps) / rules.steps / s, static_cast<double>(steps) / s,
          model.parameters().options.dt_s};
}

}  // namespace evoloco
