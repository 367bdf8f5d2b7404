#pragma once
// The fixed scenario list of the robustness suite (evoloco-robustness): what each scenario
// changes in the simulated robot, the link or the walk, and the evoloco-simulator options that
// reproduce it on the real LCM stack.
#include <string>
#include <vector>

#include "tools/tracking/batch_tracker.h"
#include "simulator/simulator.h"

namespace evoloco {

/// One perturbation scenario.
struct Scenario {
  std::string name;            ///< e.g. "push_50N_forward"
  std::string description;     ///< one line for the table
  std::string simulator_args;  ///< the same on the LCM stack: evoloco-simulator options
  // What it changes (applied on top of the configured simulator and walk).
  double payload_kg = 0;
  double friction = -1;  ///< < 0: unchanged
  bool sensor_noise = false;
  double state_delay_ms = 0;
  double command_loss = 0;
  double push_force_n = 0;  ///< along push_direction_deg in the trunk's heading frame
  double push_direction_deg = 0;
};

/// The noise of the sensor_noise scenario (IMU, encoders, a state estimator's output).
SensorNoise scenario_sensor_noise();

/// Push time into the walk and duration.
inline constexpr double kScenarioPushAtWalkS = 5.0;
inline constexpr double kScenarioPushDurationS = 0.1;

/// nominal; pushes of 50 N and 100 N for 0.1 s at 5 s into the walk, forward, backward, left,
/// right; payload +3 kg and +6 kg; friction 0.5 and 0.3; sensor noise; the state 2 ms and 5 ms
/// late; 5 % of the commands lost.
std::vector<Scenario> robustness_scenarios();

/// The simulator parameters and walk options of a scenario for one cell. `seed` and `cell`
/// seed the noise and the losses (each cell its own stream, any thread count).
void apply_scenario(const Scenario& scenario, uint64_t seed, int cell, SimulatorParams& sim,
                    TrackOptions& walk);

}  // namespace evoloco
