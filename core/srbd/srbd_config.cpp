#include "core/srbd/srbd_config.h"

#include <cmath>
#include <cstdint>

#include "core/robot/robot_model.h"

namespace evoloco {

void add_srbd_options(po::options_description& o) {
  o.add_options()("robot.description",
                  po::value<std::string>()->default_value("config/robots/anymal.ini"),
                  "robot description INI (URDF, feet, nominal stance)")(
      "gait.name", po::value<std::string>()->default_value("trot"), "gait name")(
      "gait.cycle_steps", po::value<int>()->default_value(60), "T, steps per gait cycle")(
      "gait.swing_steps", po::value<int>()->default_value(25), "T_swing, steps in swing")(
      "gait.initial_phase", po::value<std::string>()->default_value("0 25 25 0"),
      "steps, one per foot in the robot's foot order (LF RF LH RH)")(
      "model.dt", po::value<double>()->default_value(0.01), "s, integration step")(
      "model.gravity", po::value<double>()->default_value(9.81), "m/s^2")(
      "model.mu", po::value<double>()->default_value(1.0), "friction coefficient (pyramid)")(
      "model.normal_force_min", po::value<double>()->default_value(0.0), "N per stance foot")(
      "model.normal_force_max", po::value<double>()->default_value(250.0), "N per stance foot")(
      "model.k_foot", po::value<double>()->default_value(0.4), "s, Raibert foot placement gain")(
      "model.box_half_extent", po::value<std::string>()->default_value("0.15 0.10 0.10"),
      "m, x y z half sizes of each foot's kinematic box (body axes)")(
      "model.start_height_offset", po::value<double>()->default_value(0.0),
      "m, start the COM this much above the nominal stance height")(
      "model.unload_outside_box", po::value<bool>()->default_value(true),
      "a stance foot outside its box exerts no force")(
      "model.legs", po::value<std::string>()->default_value("box"),
      "box: the box only (the paper's model) | urdf: also the URDF legs' reach within their "
      "joint limits and torque limits J^T f")(
      "model.leg_torque_fraction", po::value<double>()->default_value(1.0),
      "share (0, 1] of the URDF joint torque limits the legs may use (model.legs = urdf): "
      "under 1 the plans leave the robot torque for feedback and unmodelled load")(
      "policy.hidden", po::value<int>()->default_value(5), "hidden neurons")(
      "policy.residual", po::value<double>()->default_value(0.5),
      "normal force = baseline (1 + residual * output)")(
      "policy.tangential_ratio", po::value<double>()->default_value(0.3),
      "tangential force up to ratio * mu * normal")(
      "policy.attitude_kp", po::value<double>()->default_value(0.0),
      "N m/rad, fixed roll/pitch stabiliser under the network (0: off, the paper's policy)")(
      "policy.attitude_kd", po::value<double>()->default_value(0.0), "N m s/rad")(
      "policy.attitude_vertical", po::value<bool>()->default_value(false),
      "stabiliser torque first by shifting normal force between stance feet")(
      "policy.yaw_kd", po::value<double>()->default_value(0.0),
      "N m s/rad, fixed yaw-rate damper under the network (0: off)")(
      "policy.height_kp", po::value<double>()->default_value(0.0),
      "1/s^2, fixed height stabiliser under the network (0: off)")(
      "policy.height_kd", po::value<double>()->default_value(0.0), "1/s")(
      "episode.steps", po::value<int>()->default_value(1000), "steps per episode")(
      "episode.min_height", po::value<double>()->default_value(0.25), "m, COM below: fallen")(
      "episode.max_tilt", po::value<double>()->default_value(0.8),
      "rad, |roll|,|pitch| above: fallen")(
      "episode.on_fall", po::value<std::string>()->default_value("penalise"),
      "penalise | terminate")("episode.on_box", po::value<std::string>()->default_value("penalise"),
                              "penalise | terminate")(
      "episode.fall_margin_steps", po::value<int>()->default_value(0),
      "steps run after the episode only to check that the body does not fall")(
      "fitness.lateral", po::value<double>()->default_value(1.0), "weight, per m RMS")(
      "fitness.yaw", po::value<double>()->default_value(2.0),
      "weight of mean 1 - cos(yaw - alpha)")(
      "fitness.tilt", po::value<double>()->default_value(2.0), "weight, per rad^2")(
      "fitness.height", po::value<double>()->default_value(20.0), "weight, per m^2")(
      "fitness.box", po::value<double>()->default_value(20.0), "weight, per m")(
      "fitness.fall", po::value<double>()->default_value(5.0), "weight of the fallen fraction")(
      "fitness.fall_event", po::value<double>()->default_value(0.0),
      "subtracted once from an episode that falls at all");
  add_robust_options(o);
}

namespace {
ViolationRule rule(const Config& c, const std::string& key) {
  const auto v = c.get<std::string>(key);
  if (v == "penalise") return ViolationRule::penalise;
  if (v == "terminate") return ViolationRule::terminate;
  c.fail(key, "must be 'penalise' or 'terminate'");
}
}  // namespace

SrbdSetup srbd_setup(const Config& c) {
  SrbdSetup s;
  s.robot_file = resolve_project_path(c.get_path("robot.description")).string();
  std::vector<int> phases;
  for (double v : c.get_numbers("gait.initial_phase")) {
    // Bounded before the cast: a double beyond int's range does not convert (UB).
    if (!(v == std::floor(v) && v >= 0 && v <= 100000)) {
      c.fail("gait.initial_phase", "must hold whole steps in [0, 100000]");
    }
    phases.push_back(static_cast<int>(v));
  }
  const int cycle = c.get_in_range<int>("gait.cycle_steps", 2, 100000);
  const int swing = c.get_in_range<int>("gait.swing_steps", 0, cycle - 1);
  if (phases.empty() || static_cast<int>(phases.size()) > kMaxFeet) {
    c.fail("gait.initial_phase", "must hold 1.." + std::to_string(kMaxFeet) + " phases");
  }
  s.gait = Gait::make(c.get<std::string>("gait.name"), cycle, swing, phases);
  s.model.dt_s = c.get_in_range<double>("model.dt", 1e-5, 1.0);
  s.model.gravity = c.get_in_range<double>("model.gravity", 0.0, 100.0);
  s.model.mu = c.get_in_range<double>("model.mu", 0.0, 10.0);
  s.model.normal_force_min = c.get_in_range<double>("model.normal_force_min", 0.0, 1e6);
  s.model.normal_force_max =
      c.get_in_range<double>("model.normal_force_max", s.model.normal_force_min, 1e6);
  s.model.k_foot_s = c.get_in_range<double>("model.k_foot", 0.0, 10.0);
  const auto box = c.get_numbers("model.box_half_extent", 3);
  for (double v : box) {
    if (!(v > 0)) c.fail("model.box_half_extent", "must hold three sizes > 0");
  }
  s.model.box_half_extent = Eigen::Vector3d(box[0], box[1], box[2]);
  s.model.unload_outside_box = c.get<bool>("model.unload_outside_box");
  s.model.start_height_offset_m = c.get_in_range<double>("model.start_height_offset", -1.0, 1.0);
  const auto legs = c.get<std::string>("model.legs");
  if (legs != "box" && legs != "urdf") c.fail("model.legs", "must be 'box' or 'urdf'");
  s.model.legs_from_urdf = legs == "urdf";
  s.model.leg_torque_fraction = c.get_in_range<double>("model.leg_torque_fraction", 1e-3, 1.0);
  s.num_hidden = c.get_in_range<int>("policy.hidden", 1, kMaxPolicyHidden);
  s.mapping.residual = c.get_in_range<double>("policy.residual", 0.0, 1.0);
  s.mapping.tangential_ratio = c.get_in_range<double>("policy.tangential_ratio", 0.0, 1.0);
  s.mapping.attitude_kp = c.get_in_range<double>("policy.attitude_kp", 0.0, 1e5);
  s.mapping.attitude_kd = c.get_in_range<double>("policy.attitude_kd", 0.0, 1e5);
  s.mapping.attitude_vertical = c.get<bool>("policy.attitude_vertical");
  s.mapping.yaw_kd = c.get_in_range<double>("policy.yaw_kd", 0.0, 1e5);
  s.mapping.height_kp = c.get_in_range<double>("policy.height_kp", 0.0, 1e5);
  s.mapping.height_kd = c.get_in_range<double>("policy.height_kd", 0.0, 1e5);
  s.rules.steps = c.get_in_range<int>("episode.steps", 1, 10000000);
  s.rules.min_height_m = c.get_in_range<double>("episode.min_height", -10.0, 10.0);
  s.rules.max_tilt_rad = c.get_in_range<double>("episode.max_tilt", 0.0, 4.0);
  s.rules.on_fall = rule(c, "episode.on_fall");
  s.rules.on_box = rule(c, "episode.on_box");
  s.rules.fall_margin_steps = c.get_in_range<int>("episode.fall_margin_steps", 0, 10000000);
  s.weights.lateral = c.get_in_range<double>("fitness.lateral", 0.0, 1e6);
  s.weights.yaw = c.get_in_range<double>("fitness.yaw", 0.0, 1e6);
  s.weights.tilt = c.get_in_range<double>("fitness.tilt", 0.0, 1e6);
  s.weights.height = c.get_in_range<double>("fitness.height", 0.0, 1e6);
  s.weights.box = c.get_in_range<double>("fitness.box", 0.0, 1e6);
  s.weights.fall = c.get_in_range<double>("fitness.fall", 0.0, 1e6);
  s.weights.fall_event = c.get_in_range<double>("fitness.fall_event", 0.0, 1e6);
  s.robust = robust_options(c);
  return s;
}

SrbdSetup srbd_setup_from_text(const std::string& text, const std::filesystem::path& base_dir,
                               const std::string& source, const std::string& robot_file) {
  namespace fs = std::filesystem;
  Config cfg("srbd", "SRBD setup from an archive");
  add_srbd_options(cfg.options());
  std::vector<std::string> overrides;
  if (!robot_file.empty()) overrides = {"--robot.description", robot_file};
  // The other sections of the text (the evolver's own keys) are not ours: ignored.
  cfg.parse_ini_text(text, source, overrides, /*allow_unknown=*/true);
  SrbdSetup setup = srbd_setup(cfg);
  if (robot_file.empty() && cfg.origin("robot.description") == source) {
    // Relative to the evolver's config directory, where the text came from.
    const fs::path value(cfg.get<std::string>("robot.description"));
    const fs::path base = base_dir.empty() ? resolve_project_path("config/evolver") : base_dir;
    setup.robot_file =
        value.is_absolute() ? value.string() : fs::weakly_canonical(base / value).string();
  }
  return setup;
}

namespace {
SrbdModel make_model(const SrbdSetup& setup, std::string& robot_name) {
  const RobotModel robot = RobotModel::load(setup.robot_file);
  robot_name = robot.name();
  const SrbdParameters sp = robot.srbd_parameters();
  SrbdModelParameters p = SrbdModelParameters::from_robot(sp, setup.model);
  if (setup.model.legs_from_urdf) {
    p.legs = LegLimits::from_robot(robot, sp.com_body);
    for (LegGeometry& leg : p.legs.legs) {
      for (double& tau_max : leg.torque_max) tau_max *= setup.model.leg_torque_fraction;
    }
  }
  return SrbdModel(p, setup.gait);
}
}  // namespace

SrbdWorld::SrbdWorld(const SrbdSetup& setup)
    : setup_(setup),
      model_(make_model(setup_, robot_name_)),
      runner_(model_, setup_.mapping, setup_.num_hidden) {}

}  // namespace evoloco
