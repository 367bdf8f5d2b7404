#include "tools/robustness/scenarios.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace evoloco {

SensorNoise scenario_sensor_noise() {
  // Per-sample white noise at 1 kHz, of the order of an ANYmal-class robot's state estimator
  // output (position and velocity from leg odometry fused with the IMU), its IMU and joint
  // encoders with differenced velocities.
  SensorNoise n;
  n.joint_pos_std_rad = 0.002;
  n.joint_vel_std_rad_s = 0.05;
  n.base_pos_std_m = 0.005;
  n.base_vel_std_m_s = 0.03;
  n.base_rot_std_rad = 0.5 * std::numbers::pi / 180.0;
  n.base_angvel_std_rad_s = 0.02;
  return n;
}

std::vector<Scenario> robustness_scenarios() {
  std::vector<Scenario> s;
  s.push_back({"nominal", "no perturbation", ""});
  const char* dir_names[] = {"forward", "backward", "left", "right"};
  const double dir_deg[] = {0, 180, 90, -90};
  for (const double force : {50.0, 100.0}) {
    for (int d = 0; d < 4; ++d) {
      Scenario p;
      const int f = static_cast<int>(force);
      p.name = "push_" + std::to_string(f) + "N_" + dir_names[d];
      p.description = std::to_string(f) + " N for 0.1 s at 5 s, " + dir_names[d];
      const double a = dir_deg[d] * std::numbers::pi / 180.0;
      char args[160];
      std::snprintf(args, sizeof args,
                    "--push.frame heading --push.force \"%.0f %.0f 0\" --push.duration 0.1 "
                    "--push.at T",
                    std::abs(force * std::cos(a)) < 1e-9 ? 0.0 : force * std::cos(a),
                    std::abs(force * std::sin(a)) < 1e-9 ? 0.0 : force * std::sin(a));
      p.simulator_args = args;
      p.push_force_n = force;
      p.push_direction_deg = dir_deg[d];
      s.push_back(p);
    }
  }
  for (const double kg : {3.0, 6.0}) {
    Scenario p;
    p.name = "payload_" + std::to_string(static_cast<int>(kg)) + "kg";
    p.description = "+" + std::to_string(static_cast<int>(kg)) + " kg on the trunk";
    p.simulator_args = "--payload.mass_kg " + std::to_string(static_cast<int>(kg));
    p.payload_kg = kg;
    s.push_back(p);
  }
  for (const double mu : {0.5, 0.3}) {
    Scenario p;
    p.name = mu == 0.5 ? "friction_0.5" : "friction_0.3";
    p.description = std::string("ground friction ") + (mu == 0.5 ? "0.5" : "0.3");
    p.simulator_args = std::string("--contact.mu ") + (mu == 0.5 ? "0.5" : "0.3");
    p.friction = mu;
    s.push_back(p);
  }
  {
    Scenario p;
    p.name = "sensor_noise";
    p.description = "IMU, encoder and estimator noise";
    p.simulator_args =
        "--sensor.joint_pos_std 0.002 --sensor.joint_vel_std 0.05 --sensor.base_pos_std 0.005 "
        "--sensor.base_vel_std 0.03 --sensor.base_rot_std_deg 0.5 --sensor.base_angvel_std 0.02";
    p.sensor_noise = true;
    s.push_back(p);
  }
  for (const double ms : {2.0, 5.0}) {
    Scenario p;
    const int m = static_cast<int>(ms);
    p.name = "state_delay_" + std::to_string(m) + "ms";
    p.description = "state " + std::to_string(m) + " ms late";
    p.simulator_args = "--link.state_delay_ms " + std::to_string(m);
    p.state_delay_ms = ms;
    s.push_back(p);
  }
  {
    Scenario p;
    p.name = "command_loss_5pct";
    p.description = "5 % of commands lost";
    p.simulator_args = "--link.command_loss 0.05";
    p.command_loss = 0.05;
    s.push_back(p);
  }
  return s;
}

void apply_scenario(const Scenario& sc, uint64_t seed, int cell, SimulatorParams& sim,
                    TrackOptions& walk) {
  const uint64_t stream = seed * 1'000'003ULL + static_cast<uint64_t>(cell);
  if (sc.payload_kg > 0) sim.world.payload_mass_kg = sc.payload_kg;
  if (sc.friction >= 0) sim.world.mu = sc.friction;
  if (sc.sensor_noise) {
    sim.sensor = scenario_sensor_noise();
    sim.sensor.seed = stream;
  }
  if (sc.state_delay_ms > 0) {
    const double steps = sc.state_delay_ms * 1e-3 / sim.world.dt_s;
    sim.link.state_delay_steps = static_cast<int>(std::lround(steps));
    if (std::abs(steps - sim.link.state_delay_steps) > 1e-9) {
      throw std::invalid_argument("scenario " + sc.name +
                                  ": the delay is not a whole number of physics steps");
    }
  }
  if (sc.command_loss > 0) {
    sim.link.command_loss = sc.command_loss;
    sim.link.seed = stream ^ 0x9e3779b97f4a7c15ULL;
  }
  if (sc.push_force_n > 0) {
    const double a = sc.push_direction_deg * std::numbers::pi / 180.0;
    walk.push_at_walk_s = kScenarioPushAtWalkS;
    walk.push_duration_s = kScenarioPushDurationS;
    walk.push_force_heading = {sc.push_force_n * std::cos(a), sc.push_force_n * std::sin(a), 0};
  }
}

}  // namespace evoloco
