#pragma once
/// @file
/// The measurements behind evoloco-sim-bench: physics steps per second of the ODE robot standing
/// under joint PD, and 10-second SRBD episodes per second of random policies (the scalar
/// reference, one thread) for the paper's comparison of the two models' cost.
#include "core/config/config.h"
#include "core/robot/robot_model.h"
#include "simulator/simulator.h"

namespace evoloco {

/// The bench.* options (seconds, repeats, kp, kd, srbd_episodes, seed, threads), and the
/// simulator process's own keys, accepted and ignored so it reads config/simulator.ini.
void add_sim_bench_options(po::options_description& options);

struct SimBenchFigures {
  double steps_per_s = 0;     ///< physics steps per second of wall time
  double final_height_m = 0;  ///< trunk height at the end (the robot still stands)
};

/// Stands the robot under joint PD (gains kp N m/rad, kd N m s/rad) for `steps` physics steps,
/// one command per step as the in-process tracking tool sends them, and times it.
SimBenchFigures run_standing(const RobotModel& robot, const SimulatorParams& params, int steps,
                             double kp, double kd);

struct SrbdBenchFigures {
  double episodes_per_s = 0;  ///< full-length (EpisodeRules::steps) episode equivalents per s
  double steps_per_s = 0;
  double dt_s = 0;  ///< s, the SRBD step
};

/// `episodes` trot episodes of random policies (weights uniform in [-0.1, 0.1] from `seed`),
/// violations penalised (no early end), one thread.
SrbdBenchFigures run_srbd_episodes(const RobotModel& robot, int episodes, unsigned seed);

}  // namespace evoloco
