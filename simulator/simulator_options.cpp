#include "simulator/simulator_options.h"

#include <cmath>
#include <numbers>

#include "core/robot/gravity.h"

namespace evoloco {

void add_simulator_options(po::options_description& options) {
  options.add_options()(
      "robot.file", po::value<std::string>()->default_value("config/robots/anymal.ini"),
      "robot description (INI with robot.urdf, robot.trunk, robot.feet, robot.nominal_q)")(
      "physics.dt", po::value<double>()->default_value(0.001, "0.001"), "s, physics step")(
      "physics.stepper", po::value<std::string>()->default_value("step"),
      "step (dWorldStep, exact) or quick (dWorldQuickStep, iterative)")(
      "physics.quick_iterations", po::value<int>()->default_value(20),
      "iterations of dWorldQuickStep")(
      "physics.gravity", po::value<double>()->default_value(kStandardGravity, "9.81"),
      "m/s^2, along -z")("physics.world_cfm", po::value<double>()->default_value(1e-10, "1e-10"),
                         "joint constraint CFM")(
      "physics.world_erp", po::value<double>()->default_value(0.2, "0.2"), "joint error reduction")(
      "physics.joint_limits", po::value<bool>()->default_value(true),
      "hinge stops at the URDF joint limits")("contact.mu",
                                              po::value<double>()->default_value(1.0, "1.0"),
                                              "Coulomb friction coefficient with the ground")(
      "contact.soft_cfm", po::value<double>()->default_value(1e-5, "1e-5"),
      "contact softness (CFM)")("contact.soft_erp", po::value<double>()->default_value(0.2, "0.2"),
                                "contact error reduction")(
      "contact.surface_layer", po::value<double>()->default_value(0.001, "0.001"),
      "m, penetration allowed before correction")("contact.max_correcting_vel",
                                                  po::value<double>()->default_value(1.0, "1.0"),
                                                  "m/s, cap on the contact correction velocity")(
      "contact.max_per_pair", po::value<int>()->default_value(4),
      "contact points per pair of shapes")("safety.watchdog_ms",
                                           po::value<double>()->default_value(20.0, "20.0"),
                                           "ms without an accepted command before damping")(
      "safety.damping_kd", po::value<double>()->default_value(2.0, "2.0"),
      "N m s/rad, damping mode torque = -kd qd")(
      "safety.max_state_age", po::value<int>()->default_value(10),
      "states (physics steps): commands answering an older state are stale")(
      "safety.fall_tilt_deg", po::value<double>()->default_value(60.0, "60.0"),
      "deg, trunk tilt beyond which the robot is flagged fallen")(
      "sim.start_clearance", po::value<double>()->default_value(0.0, "0.0"),
      "m, feet above the ground at start and at a reset to the nominal stance");
  // Perturbations (evoloco-robustness; docs/simulator.md): all off by default.
  options.add_options()("payload.mass_kg", po::value<double>()->default_value(0.0, "0"),
                        "kg, payload box fixed to the trunk (unknown to the controller)")(
      "payload.offset", po::value<std::string>()->default_value("0 0 0"),
      "m, trunk frame: centre of the payload box")(
      "sensor.seed", po::value<int>()->default_value(1), "seed of the sensor noise")(
      "sensor.joint_pos_std", po::value<double>()->default_value(0.0, "0"),
      "rad, encoder noise on q (white, per sample)")(
      "sensor.joint_vel_std", po::value<double>()->default_value(0.0, "0"), "rad/s, noise on qd")(
      "sensor.base_pos_std", po::value<double>()->default_value(0.0, "0"),
      "m, state-estimator noise on the base position")("sensor.base_vel_std",
                                                       po::value<double>()->default_value(0.0, "0"),
                                                       "m/s, noise on the base linear velocity")(
      "sensor.base_rot_std_deg", po::value<double>()->default_value(0.0, "0"),
      "deg per axis, IMU noise on the base orientation")(
      "sensor.base_angvel_std", po::value<double>()->default_value(0.0, "0"),
      "rad/s, gyroscope noise on the base angular velocity")(
      "link.state_delay_ms", po::value<double>()->default_value(0.0, "0"),
      "ms, the published state is this old (whole physics steps)")(
      "link.command_loss", po::value<double>()->default_value(0.0, "0"),
      "fraction [0, 1) of commands lost before they reach the robot")(
      "link.seed", po::value<int>()->default_value(1), "seed of the command losses");
}

SimulatorParams simulator_params(const Config& cfg) {
  SimulatorParams p;
  WorldParams& w = p.world;
  w.dt_s = cfg.get_in_range<double>("physics.dt", 1e-5, 0.01);
  const std::string stepper = cfg.get<std::string>("physics.stepper");
  if (stepper == "step") {
    w.stepper = Stepper::kStep;
  } else if (stepper == "quick") {
    w.stepper = Stepper::kQuickStep;
  } else {
    cfg.fail("physics.stepper", "must be 'step' or 'quick'");
  }
  w.quick_iterations = cfg.get_in_range<int>("physics.quick_iterations", 1, 1000);
  w.gravity_world = {0, 0, -cfg.get_in_range<double>("physics.gravity", 0.0, 100.0)};
  w.world_cfm = cfg.get_in_range<double>("physics.world_cfm", 0.0, 1.0);
  w.world_erp = cfg.get_in_range<double>("physics.world_erp", 0.0, 1.0);
  w.joint_limits = cfg.get<bool>("physics.joint_limits");
  w.mu = cfg.get_in_range<double>("contact.mu", 0.0, 100.0);
  w.contact_cfm = cfg.get_in_range<double>("contact.soft_cfm", 0.0, 1.0);
  w.contact_erp = cfg.get_in_range<double>("contact.soft_erp", 0.0, 1.0);
  w.surface_layer_m = cfg.get_in_range<double>("contact.surface_layer", 0.0, 0.1);
  w.max_correcting_vel = cfg.get_in_range<double>("contact.max_correcting_vel", 0.0, 1e3);
  w.max_contacts_per_pair = cfg.get_in_range<int>("contact.max_per_pair", 1, 64);
  p.watchdog_s = cfg.get_in_range<double>("safety.watchdog_ms", 0.1, 1e4) * 1e-3;
  p.damping_kd = cfg.get_in_range<double>("safety.damping_kd", 0.0, 1e3);
  p.max_state_age = cfg.get_in_range<int>("safety.max_state_age", 0, 1000000);
  p.fall_tilt_rad =
      cfg.get_in_range<double>("safety.fall_tilt_deg", 0.0, 180.0) * std::numbers::pi / 180.0;
  p.start_clearance_m = cfg.get_in_range<double>("sim.start_clearance", 0.0, 10.0);
  w.payload_mass_kg = cfg.get_in_range<double>("payload.mass_kg", 0.0, 1000.0);
  const auto offset = cfg.get_numbers("payload.offset", 3);
  w.payload_offset_trunk = {offset[0], offset[1], offset[2]};
  SensorNoise& sn = p.sensor;
  sn.seed = static_cast<uint64_t>(cfg.get_in_range<int>("sensor.seed", 0, 2'000'000'000));
  sn.joint_pos_std_rad = cfg.get_in_range<double>("sensor.joint_pos_std", 0.0, 1.0);
  sn.joint_vel_std_rad_s = cfg.get_in_range<double>("sensor.joint_vel_std", 0.0, 100.0);
  sn.base_pos_std_m = cfg.get_in_range<double>("sensor.base_pos_std", 0.0, 1.0);
  sn.base_vel_std_m_s = cfg.get_in_range<double>("sensor.base_vel_std", 0.0, 10.0);
  sn.base_rot_std_rad =
      cfg.get_in_range<double>("sensor.base_rot_std_deg", 0.0, 45.0) * std::numbers::pi / 180.0;
  sn.base_angvel_std_rad_s = cfg.get_in_range<double>("sensor.base_angvel_std", 0.0, 100.0);
  const double delay_s = cfg.get_in_range<double>("link.state_delay_ms", 0.0, 1000.0) * 1e-3;
  p.link.state_delay_steps = static_cast<int>(std::lround(delay_s / w.dt_s));
  if (std::abs(p.link.state_delay_steps * w.dt_s - delay_s) > 1e-9) {
    cfg.fail("link.state_delay_ms", "must be a whole number of physics steps (physics.dt)");
  }
  if (p.link.state_delay_steps > 0 && p.link.state_delay_steps >= p.max_state_age) {
    cfg.fail("link.state_delay_ms",
             "delays every state by at least safety.max_state_age steps: every command would be "
             "rejected as stale");
  }
  p.link.command_loss = cfg.get_in_range<double>("link.command_loss", 0.0, 0.999);
  p.link.seed = static_cast<uint64_t>(cfg.get_in_range<int>("link.seed", 0, 2'000'000'000));
  return p;
}

RobotModel load_robot(const Config& cfg) {
  return RobotModel::load(resolve_project_path(cfg.get_path("robot.file")));
}

}  // namespace evoloco
