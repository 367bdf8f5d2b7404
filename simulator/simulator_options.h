#pragma once
// The simulator's physics and safety options (INI sections physics, contact, safety, robot),
// shared by the process, the benchmark and tests. See config/simulator.ini for every key.
#include "core/config/config.h"
#include "simulator/simulator.h"

namespace evoloco {

void add_simulator_options(po::options_description& options);

/// Reads and range-checks the options; errors name the key, its value and where it came from.
SimulatorParams simulator_params(const Config& config);

/// The robot description named by robot.file (resolved against the project when relative).
RobotModel load_robot(const Config& config);

}  // namespace evoloco
