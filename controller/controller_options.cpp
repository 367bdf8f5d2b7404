#include "controller/controller_options.h"

#include <cmath>
#include <sstream>

#include "core/archive/archive_file.h"

namespace evoloco {

void add_controller_options(po::options_description& o) {
  o.add_options()("control.rate", po::value<double>()->default_value(1000),
                  "Hz, control loop rate")(
      "control.stand_up_s", po::value<double>()->default_value(1.5), "s, stand-up move")(
      "control.stop_settle_s", po::value<double>()->default_value(0.5), "s, base settling on stop")(
      "control.stop_at_episode_end", po::value<bool>()->default_value(true),
      "stop a walk after one episode (the policy's evolved horizon)")(
      "impedance.kp", po::value<std::string>()->default_value("600 300 300"),
      "N m/rad: one value, one per joint of a leg (HAA HFE KFE), or one per joint")(
      "impedance.kd", po::value<std::string>()->default_value("12 8 8"), "N m s/rad, as kp")(
      "impedance.jump_kd", po::value<std::string>()->default_value("16 12 12"),
      "N m s/rad, as kp: impedance.kd for jump archives (same: impedance.kd)")(
      "impedance.gravity_compensation", po::value<bool>()->default_value(false),
      "add the legs' gravity torques to tau_ff")("impedance.feedforward_acceleration",
                                                 po::value<bool>()->default_value(true),
                                                 "add M(q) qdd_d to tau_ff")(
      "impedance.contact_feedforward", po::value<std::string>()->default_value("horizontal"),
      "while walking, add -J^T f of the SRBD's stance forces to tau_ff: off, horizontal (x, y "
      "only) or full")("impedance.torque_limit_scale", po::value<double>()->default_value(1.0),
                       "fraction of the URDF effort limits used to clamp torques")(
      "impedance.damping_kd", po::value<double>()->default_value(2.0),
      "N m s/rad, the controller's own damping command")(
      "wbik.weight_base_position", po::value<double>()->default_value(10.0), "task weight")(
      "wbik.weight_base_orientation", po::value<double>()->default_value(10.0), "task weight")(
      "wbik.weight_foot", po::value<double>()->default_value(1.0), "task weight")(
      "wbik.max_iterations", po::value<int>()->default_value(5), "QPs per tick")(
      "wbik.tolerance", po::value<double>()->default_value(1e-4), "m, stop below this error")(
      "wbik.damping", po::value<double>()->default_value(1e-6), "Tikhonov damping")(
      "wbik.velocity_limit_scale", po::value<double>()->default_value(1.0),
      "fraction of the URDF velocity limits the IK may use")(
      "reference.swing_clearance", po::value<double>()->default_value(0.15), "m, swing apex")(
      "reference.closed_loop", po::value<bool>()->default_value(true),
      "closed loop on the measured base (reference.closed_loop_scheme: track, the default, "
      "holds the robot on the policy's open-loop plan; resync re-synchronises the SRBD)")(
      "reference.closed_loop_gain", po::value<double>()->default_value(1.0),
      "closed loop: fraction (0, 1] of the way to the measured state per SRBD step")(
      "reference.closed_loop_channels", po::value<std::string>()->default_value("all"),
      "closed loop: what is fed back, any of position velocity yaw yaw_rate height attitude "
      "angular_velocity feet, or all (the whole base state and the stance feet); with height "
      "the contact forces are fed forward in full (the targets no longer carry the weight)")(
      "reference.closed_loop_lag_ms", po::value<double>()->default_value(5.0, "5"),
      "closed loop: feed back the robot as it was this long ago (ms, whole control ticks; "
      "a lag lets the joint springs damp the velocity error)")(
      "reference.closed_loop_scheme", po::value<std::string>()->default_value("track"),
      "closed loop: track (the policy's open-loop episode is the plan; a PD wrench on the "
      "measured base, corrected footholds and stance targets hold the robot on it) or resync "
      "(the SRBD is re-synchronised with the measured base and the policy acts from there)")(
      "track.kp_position_per_s2", po::value<double>()->default_value(50.0),
      "track scheme: corrective force = mass (kp e_pos + kd e_vel), COM, plan minus measured")(
      "track.kd_position_per_s", po::value<double>()->default_value(10.0), "track scheme: as kp")(
      "track.vertical_gain_scale", po::value<double>()->default_value(0.0, "0"),
      "track scheme: the vertical part of that force is scaled by this (0: the joint springs "
      "alone hold the height; 1: the same gains on every axis)")(
      "track.kp_orientation_per_s2", po::value<double>()->default_value(100.0),
      "track scheme: corrective moment = I (kp e_rot + kd e_angvel), world axes")(
      "track.kd_orientation_per_s", po::value<double>()->default_value(20.0),
      "track scheme: as kp_orientation")(
      "track.jump_kd_orientation_per_s", po::value<double>()->default_value(60.0),
      "track scheme: track.kd_orientation_per_s for jump archives (-1: the same)")(
      "track.kd_tilt_per_s", po::value<double>()->default_value(40.0),
      "track scheme: damping of the roll and pitch rate errors alone (world x, y), archives "
      "other than jump; -1: track.kd_orientation_per_s")(
      "track.ki_height_per_s3", po::value<double>()->default_value(0.0),
      "track scheme: vertical corrective force += mass ki (integral of the vertical COM error "
      "dt, while a foot is loaded), for unmodelled weight; 0: off")(
      "track.jump_ki_height_per_s3", po::value<double>()->default_value(0.0),
      "track scheme: track.ki_height_per_s3 for jump archives (-1: the same)")(
      "track.max_integral_accel_m_s2", po::value<double>()->default_value(2.0),
      "m/s^2, track scheme: bound of the height integral's force over the mass")(
      "track.friction_mu", po::value<double>()->default_value(0.6),
      "track scheme: friction pyramid of the corrected foot forces")(
      "track.normal_force_min_n", po::value<double>()->default_value(0.0),
      "N, track scheme: least normal force of a loaded foot")(
      "track.normal_force_max_n", po::value<double>()->default_value(400.0),
      "N, track scheme: largest normal force of a loaded foot")(
      "track.moment_weight_per_m2", po::value<double>()->default_value(10.0),
      "track scheme: weight of the moment rows in the force distribution")(
      "track.foothold_velocity_gain_s", po::value<double>()->default_value(0.1),
      "s, track scheme: swing footholds move by this times (v_meas - v_plan)")(
      "track.foothold_position_gain", po::value<double>()->default_value(0.0),
      "track scheme: swing footholds move by this times (p_meas - p_plan)")(
      "track.max_foothold_shift_m", po::value<double>()->default_value(0.15),
      "m, track scheme: bound of the foothold correction")(
      "track.swing_from_measured", po::value<std::string>()->default_value("auto"),
      "track scheme: swing targets expressed from the measured trunk, so that the foot lands "
      "where asked in the world: none, position (the trunk's position error), yaw (position "
      "and yaw), full (the whole pose) or auto (by the archive's gait: full for jump, none "
      "otherwise; the measured best)")(
      "track.swing_from_measured_gain", po::value<double>()->default_value(1.0),
      "track scheme: fraction of the move of track.swing_from_measured (0 to 1)")(
      "track.stance_targets", po::value<std::string>()->default_value("plan"),
      "track scheme: a stance foot's target after touch-down: plan (the plan's foothold), "
      "measured_feet (where the foot stands: the springs pull the trunk to the plan), "
      "measured_base (legs' targets from the measured trunk: the springs only damp)")(
      "track.stance_blend_s", po::value<double>()->default_value(0.1),
      "s, track scheme: blend of a stance target from its touch-down value")(
      "track.extra_mass_kg", po::value<double>()->default_value(0.0, "0"),
      "kg, track scheme: declared mass beyond the model's (a payload); the plan's forces are "
      "scaled by (m + extra) / m, and the online estimate starts here at each walk")(
      "track.mass_estimate_rate_per_m", po::value<double>()->default_value(0.0, "0"),
      "1/m, track scheme: online estimate of the extra mass from the vertical error in stance, "
      "d extra/dt = rate m (e_vz + lambda e_z) (plan normal force / m g); 0: off")(
      "track.mass_estimate_lambda_per_s", po::value<double>()->default_value(5.0, "5"),
      "1/s, track scheme: weight of the height error against the vertical velocity error")(
      "track.max_extra_mass_fraction", po::value<double>()->default_value(0.5, "0.5"),
      "track scheme: bound of the extra mass (declared or estimated), fraction of the model's")(
      "track.flight_compensation_gain", po::value<double>()->default_value(0.7, "0.7"),
      "track scheme, gaits with a flight (jump): gain of the law learning the rotation the "
      "legs turn the trunk by in flight; the trunk lifts off turning to cancel it (0: off)")(
      "track.flight_compensation_max_rad", po::value<double>()->default_value(1.0, "1"),
      "track scheme: bound of the flight rotation compensated, rad")(
      "track.flight_compensation_lean_s", po::value<double>()->default_value(0.25, "0.25"),
      "track scheme: s before lift-off over which the trunk is given its lift-off rate")(
      "track.flight_compensation_from_liftoff_rate", po::value<bool>()->default_value(true),
      "track scheme: learn from what the legs turned in flight, each flight's rotation less "
      "what the measured lift-off rate (beyond the plan's) turned (false: the whole rotation)")(
      "drive.continuous", po::value<bool>()->default_value(true),
      "walks go on gait cycle after gait cycle until stopped (false: one policy episode)")(
      "drive.resync", po::value<std::string>()->default_value("robot"),
      "where each next gait cycle starts: none (where the reference is), robot (the measured "
      "COM and yaw), robot_feet (also the stance feet at the robot's feet)")(
      "drive.hold_window_s", po::value<double>()->default_value(1.2),
      "s, window of the measured walked direction the heading hold corrects")(
      "drive.hold_gain", po::value<double>()->default_value(0.5),
      "heading hold: correction += gain * error at each boundary")(
      "drive.hold_max_correction_deg", po::value<double>()->default_value(45.0),
      "deg, bound of the heading hold's accumulated correction")(
      "drive.max_mismatch", po::value<double>()->default_value(1.0),
      "a cycle whose start state differs more from the current one is never switched to")(
      "drive.mismatch_weight_deg", po::value<double>()->default_value(30.0),
      "deg of heading error one unit of state mismatch costs when choosing a cycle")(
      "drive.switch_penalty_deg", po::value<double>()->default_value(1.0),
      "deg, staying with the current cell is preferred by this much")(
      "drive.min_cycle_distance", po::value<double>()->default_value(0.03),
      "m, cycles walking less are not chosen to hold a heading")(
      "drive.goto_stop_radius", po::value<double>()->default_value(0.12),
      "m, goto: stop walking this close to the goal")(
      "drive.goto_tolerance", po::value<double>()->default_value(0.25),
      "m, goto: reached when the robot stands this close")(
      "drive.goto_no_progress_s", po::value<double>()->default_value(8.0),
      "s, goto: unreachable (stop) after this long without getting 5 cm closer")(
      "drive.goto_yaw_weight", po::value<double>()->default_value(10.0),
      "goto with a final yaw: cost per rad of yaw error, against heading error")(
      "drive.skip_start_s", po::value<double>()->default_value(1.0),
      "s, a walk's start transient: no cell switch before")(
      "drive.speed_cap", po::value<double>()->default_value(0.5),
      "m/s, heading hold: cycles ending faster cost drive.speed_weight_deg per m/s over it (0: "
      "no cap)")("drive.speed_weight_deg", po::value<double>()->default_value(115.0),
                 "deg of heading error one m/s over drive.speed_cap costs")(
      "drive.max_play_s", po::value<double>()->default_value(0.0),
      "s, cycles starting later in a policy's episode are not played (0: up to its end)")(
      "drive.match", po::value<std::string>()->default_value("robot"),
      "state a cycle's start must match at a boundary: reference (the SRBD reference's) or robot "
      "(the measured robot's velocity, yaw rate, tilt and feet)")(
      "drive.turn_settle_s", po::value<double>()->default_value(0.8),
      "s, after a new heading the hold measures the walked direction only from this late (the "
      "turn would wind its correction up); drive.long_walk_gaits only")(
      "drive.yaw_hold_weight_deg", po::value<double>()->default_value(0.0),
      "deg of heading error one rad of yaw off the walk's start yaw costs, after a cycle (keeps "
      "the yaw, so the same cycles go on matching)")(
      "drive.yaw_steer_deg", po::value<double>()->default_value(0.0),
      "deg per cycle, holding a heading: each cycle is placed turned towards the yaw to hold (a "
      "goto's final yaw, else the walk's start yaw) by up to this")(
      "drive.match_robot_after_s", po::value<double>()->default_value(7.0),
      "s, drive.match robot: the reference's state is matched for this long after a new heading "
      "(the turn), the robot's after")(
      "drive.long_walk_gaits", po::value<std::string>()->default_value("trot"),
      "archive gaits (space-separated) for which drive.match robot and drive.speed_cap are used, "
      "drive.match_robot_after_s after a new heading; others match the reference, uncapped")(
      "drive.closed_loop_gaits", po::value<std::string>()->default_value("trot"),
      "archive gaits (space-separated) whose continuous walks run closed loop with "
      "reference.closed_loop on; others walk their gait cycles open loop")(
      "drive.yaw_change_weight_deg", po::value<double>()->default_value(0.0),
      "deg of heading error one rad of a cycle's yaw change costs (keeps the yaw steady)")(
      "faults.max_tilt", po::value<double>()->default_value(0.8), "rad, trunk tilt -> damping")(
      "faults.min_height", po::value<double>()->default_value(0.2), "m, trunk height -> damping");
}

namespace {
ClosedLoopChannels closed_loop_channels(const Config& c, const std::string& key) {
  ClosedLoopChannels ch{false, false, false, false, false, false, false, false};
  std::istringstream words(c.get<std::string>(key));
  std::string w;
  int named = 0;
  while (words >> w) {
    ++named;
    if (w == "position")
      ch.position = true;
    else if (w == "velocity")
      ch.velocity = true;
    else if (w == "yaw")
      ch.yaw = true;
    else if (w == "yaw_rate")
      ch.yaw_rate = true;
    else if (w == "height")
      ch.height = true;
    else if (w == "attitude")
      ch.attitude = true;
    else if (w == "angular_velocity")
      ch.angular_velocity = true;
    else if (w == "feet")
      ch.feet = true;
    else if (w == "all")
      ch = ClosedLoopChannels::all();
    else
      c.fail(key, "unknown channel '" + w +
                      "' (allowed: position velocity yaw yaw_rate height attitude "
                      "angular_velocity feet all)");
  }
  if (named == 0) c.fail(key, "names no channel");
  return ch;
}

Eigen::VectorXd per_joint(const Config& c, const std::string& key, const RobotModel& robot) {
  const std::vector<double> v = c.get_numbers(key);
  const int n = robot.num_joints(), per_leg = n / std::max(robot.num_legs(), 1);
  Eigen::VectorXd out(n);
  if (v.size() == 1) {
    out.setConstant(v[0]);
  } else if (static_cast<int>(v.size()) == per_leg) {
    for (int j = 0; j < n; ++j) out[j] = v[j % per_leg];
  } else if (static_cast<int>(v.size()) == n) {
    for (int j = 0; j < n; ++j) out[j] = v[j];
  } else {
    c.fail(key, "must hold 1, " + std::to_string(per_leg) + " or " + std::to_string(n) + " values");
  }
  if ((out.array() < 0).any()) c.fail(key, "must not be negative");
  return out;
}
}  // namespace

ControllerParams controller_params(const Config& c, const RobotModel& robot,
                                   const std::string& robot_file) {
  ControllerParams p;
  p.robot_file = robot_file;
  p.dt_s = 1.0 / c.get_in_range<double>("control.rate", 10.0, 20000.0);
  p.stand_up_s = c.get_in_range<double>("control.stand_up_s", 0.01, 60.0);
  p.stop_settle_s = c.get_in_range<double>("control.stop_settle_s", 0.01, 60.0);
  p.stop_at_episode_end = c.get<bool>("control.stop_at_episode_end");
  p.kp = per_joint(c, "impedance.kp", robot);
  p.kd = per_joint(c, "impedance.kd", robot);
  if (c.get<std::string>("impedance.jump_kd") != "same")
    p.jump_kd = per_joint(c, "impedance.jump_kd", robot);
  p.gravity_compensation = c.get<bool>("impedance.gravity_compensation");
  p.feedforward_acceleration = c.get<bool>("impedance.feedforward_acceleration");
  const std::string ff = c.get<std::string>("impedance.contact_feedforward");
  if (ff == "off")
    p.contact_feedforward = ControllerParams::ContactFeedforward::off;
  else if (ff == "horizontal")
    p.contact_feedforward = ControllerParams::ContactFeedforward::horizontal;
  else if (ff == "full")
    p.contact_feedforward = ControllerParams::ContactFeedforward::full;
  else
    c.fail("impedance.contact_feedforward", "must be off, horizontal or full");
  p.torque_limit_scale = c.get_in_range<double>("impedance.torque_limit_scale", 0.01, 10.0);
  p.damping_kd = c.get_in_range<double>("impedance.damping_kd", 0.0, 1000.0);
  p.wbik.weight_base_position = c.get_in_range<double>("wbik.weight_base_position", 0.0, 1e6);
  p.wbik.weight_base_orientation = c.get_in_range<double>("wbik.weight_base_orientation", 0.0, 1e6);
  p.wbik.weight_foot = c.get_in_range<double>("wbik.weight_foot", 1e-6, 1e6);
  p.wbik.max_iterations = c.get_in_range<int>("wbik.max_iterations", 1, 1000);
  p.wbik.tolerance_m = c.get_in_range<double>("wbik.tolerance", 1e-9, 1.0);
  p.wbik.damping = c.get_in_range<double>("wbik.damping", 0.0, 1.0);
  p.wbik.velocity_limit_scale = c.get_in_range<double>("wbik.velocity_limit_scale", 0.01, 10.0);
  p.swing_clearance_m = c.get_in_range<double>("reference.swing_clearance", 0.0, 1.0);
  p.closed_loop = c.get<bool>("reference.closed_loop");
  p.closed_loop_gain = c.get_in_range<double>("reference.closed_loop_gain", 1e-6, 1.0);
  p.closed_loop_channels = closed_loop_channels(c, "reference.closed_loop_channels");
  p.closed_loop_lag_ticks = static_cast<int>(std::lround(
      c.get_in_range<double>("reference.closed_loop_lag_ms", 0.0, 1000.0) * 1e-3 / p.dt_s));
  if (p.closed_loop_lag_ticks > 64)
    c.fail("reference.closed_loop_lag_ms", "is more than 64 control ticks");
  const std::string scheme = c.get<std::string>("reference.closed_loop_scheme");
  if (scheme == "resync")
    p.closed_loop_scheme = ControllerParams::ClosedLoopScheme::resync;
  else if (scheme == "track")
    p.closed_loop_scheme = ControllerParams::ClosedLoopScheme::track;
  else
    c.fail("reference.closed_loop_scheme", "must be resync or track");
  PlanTrackingParams& tr = p.tracking;
  tr.kp_position_per_s2 = c.get_in_range<double>("track.kp_position_per_s2", 0.0, 1e5);
  tr.kd_position_per_s = c.get_in_range<double>("track.kd_position_per_s", 0.0, 1e4);
  tr.vertical_gain_scale = c.get_in_range<double>("track.vertical_gain_scale", 0.0, 10.0);
  tr.kp_orientation_per_s2 = c.get_in_range<double>("track.kp_orientation_per_s2", 0.0, 1e5);
  tr.kd_orientation_per_s = c.get_in_range<double>("track.kd_orientation_per_s", 0.0, 1e4);
  tr.jump_kd_orientation_per_s =
      c.get_in_range<double>("track.jump_kd_orientation_per_s", -1.0, 1e4);
  tr.kd_tilt_per_s = c.get_in_range<double>("track.kd_tilt_per_s", -1.0, 1e4);
  tr.ki_height_per_s3 = c.get_in_range<double>("track.ki_height_per_s3", 0.0, 1e5);
  tr.jump_ki_height_per_s3 = c.get_in_range<double>("track.jump_ki_height_per_s3", -1.0, 1e5);
  tr.max_integral_accel_m_s2 = c.get_in_range<double>("track.max_integral_accel_m_s2", 0.0, 100.0);
  tr.distribution.friction_mu = c.get_in_range<double>("track.friction_mu", 0.0, 10.0);
  tr.distribution.normal_force_min_n = c.get_in_range<double>("track.normal_force_min_n", 0.0, 1e4);
  tr.distribution.normal_force_max_n =
      c.get_in_range<double>("track.normal_force_max_n", tr.distribution.normal_force_min_n, 1e5);
  tr.distribution.moment_weight_per_m2 =
      c.get_in_range<double>("track.moment_weight_per_m2", 0.0, 1e6);
  tr.foothold_velocity_gain_s = c.get_in_range<double>("track.foothold_velocity_gain_s", 0.0, 10.0);
  tr.foothold_position_gain = c.get_in_range<double>("track.foothold_position_gain", -10.0, 10.0);
  tr.max_foothold_shift_m = c.get_in_range<double>("track.max_foothold_shift_m", 0.0, 1.0);
  const std::string sf = c.get<std::string>("track.swing_from_measured");
  if (sf == "none")
    tr.swing_from_measured = PlanTrackingParams::SwingFrame::none;
  else if (sf == "position")
    tr.swing_from_measured = PlanTrackingParams::SwingFrame::position;
  else if (sf == "yaw")
    tr.swing_from_measured = PlanTrackingParams::SwingFrame::yaw;
  else if (sf == "full")
    tr.swing_from_measured = PlanTrackingParams::SwingFrame::full;
  else if (sf == "auto")
    tr.swing_frame_by_gait = true;
  else
    c.fail("track.swing_from_measured", "must be none, position, yaw, full or auto");
  tr.swing_from_measured_gain = c.get_in_range<double>("track.swing_from_measured_gain", 0.0, 1.0);
  const std::string st = c.get<std::string>("track.stance_targets");
  if (st == "plan")
    tr.stance_targets = PlanTrackingParams::StanceTargets::plan;
  else if (st == "measured_feet")
    tr.stance_targets = PlanTrackingParams::StanceTargets::measured_feet;
  else if (st == "measured_base")
    tr.stance_targets = PlanTrackingParams::StanceTargets::measured_base;
  else
    c.fail("track.stance_targets", "must be plan, measured_feet or measured_base");
  tr.stance_blend_s = c.get_in_range<double>("track.stance_blend_s", 0.0, 10.0);
  tr.max_extra_mass_fraction = c.get_in_range<double>("track.max_extra_mass_fraction", 0.0, 2.0);
  tr.extra_mass_kg = c.get_in_range<double>("track.extra_mass_kg", -1000.0, 1000.0);
  p.flight.gain = c.get_in_range<double>("track.flight_compensation_gain", 0.0, 1.0);
  p.flight.max_rad = c.get_in_range<double>("track.flight_compensation_max_rad", 0.0, 1.5);
  p.flight.lean_s = c.get_in_range<double>("track.flight_compensation_lean_s", 0.0, 1.0);
  p.flight.from_liftoff_rate = c.get<bool>("track.flight_compensation_from_liftoff_rate");
  // A declared payload beyond the estimate's bound would be clipped without a word: refuse it.
  const double robot_mass_kg = robot.srbd_parameters().mass;
  if (std::abs(tr.extra_mass_kg) > tr.max_extra_mass_fraction * robot_mass_kg) {
    std::ostringstream why;
    why << "is " << tr.extra_mass_kg << " kg, beyond track.max_extra_mass_fraction ("
        << tr.max_extra_mass_fraction << ") of the robot's " << robot_mass_kg << " kg";
    c.fail("track.extra_mass_kg", why.str());
  }
  tr.mass_estimate_rate_per_m = c.get_in_range<double>("track.mass_estimate_rate_per_m", 0.0, 1e3);
  tr.mass_estimate_lambda_per_s =
      c.get_in_range<double>("track.mass_estimate_lambda_per_s", 0.0, 1e3);
  DriveParams& d = p.drive;
  d.continuous = c.get<bool>("drive.continuous");
  const std::string resync = c.get<std::string>("drive.resync");
  if (resync == "none")
    d.resync = DriveParams::Resync::none;
  else if (resync == "robot")
    d.resync = DriveParams::Resync::robot;
  else if (resync == "robot_feet")
    d.resync = DriveParams::Resync::robot_feet;
  else
    c.fail("drive.resync", "must be none, robot or robot_feet");
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  d.hold_window_s = c.get_in_range<double>("drive.hold_window_s", 0.1, 10.0);
  d.hold_gain = c.get_in_range<double>("drive.hold_gain", 0.0, 2.0);
  d.hold_max_correction_rad =
      kDeg * c.get_in_range<double>("drive.hold_max_correction_deg", 0.0, 180.0);
  d.max_mismatch = c.get_in_range<double>("drive.max_mismatch", 0.0, 1e6);
  d.mismatch_weight_rad = kDeg * c.get_in_range<double>("drive.mismatch_weight_deg", 0.0, 1e6);
  d.switch_penalty_rad = kDeg * c.get_in_range<double>("drive.switch_penalty_deg", 0.0, 180.0);
  d.min_cycle_distance_m = c.get_in_range<double>("drive.min_cycle_distance", 0.0, 10.0);
  d.goto_stop_radius_m = c.get_in_range<double>("drive.goto_stop_radius", 0.0, 10.0);
  d.goto_tolerance_m = c.get_in_range<double>("drive.goto_tolerance", 0.0, 10.0);
  d.goto_no_progress_s = c.get_in_range<double>("drive.goto_no_progress_s", 0.1, 1e6);
  d.goto_yaw_weight = c.get_in_range<double>("drive.goto_yaw_weight", 0.0, 100.0);
  d.skip_start_s = c.get_in_range<double>("drive.skip_start_s", 0.0, 60.0);
  d.max_play_s = c.get_in_range<double>("drive.max_play_s", 0.0, 3600.0);
  d.speed_cap_mps = c.get_in_range<double>("drive.speed_cap", 0.0, 10.0);
  d.speed_weight_rad = kDeg * c.get_in_range<double>("drive.speed_weight_deg", 0.0, 1e6);
  const std::string match = c.get<std::string>("drive.match");
  if (match == "reference") {
    d.match = DriveParams::Match::reference;
  } else if (match == "robot") {
    d.match = DriveParams::Match::robot;
  } else {
    c.fail("drive.match", "must be reference or robot");
  }
  d.yaw_hold_weight_rad = kDeg * c.get_in_range<double>("drive.yaw_hold_weight_deg", 0.0, 1e6);
  d.yaw_steer_rad = kDeg * c.get_in_range<double>("drive.yaw_steer_deg", 0.0, 90.0);
  d.match_robot_after_s = c.get_in_range<double>("drive.match_robot_after_s", 0.0, 3600.0);
  d.long_walk_gaits = c.get<std::string>("drive.long_walk_gaits");
  d.closed_loop_gaits = c.get<std::string>("drive.closed_loop_gaits");
  d.turn_settle_s = c.get_in_range<double>("drive.turn_settle_s", 0.0, 60.0);
  d.yaw_change_weight_rad = kDeg * c.get_in_range<double>("drive.yaw_change_weight_deg", 0.0, 1e6);
  p.max_tilt_rad = c.get_in_range<double>("faults.max_tilt", 0.01, 3.2);
  p.min_base_height_m = c.get_in_range<double>("faults.min_height", -10.0, 10.0);
  return p;
}

void add_controller_process_options(po::options_description& o) {
  add_controller_options(o);
  o.add_options()("robot.file", po::value<std::string>()->default_value("config/robots/anymal.ini"),
                  "robot description (URDF, feet, nominal stance)")(
      "archive", po::value<std::string>()->default_value(""),
      "archive file to load at start; empty: wait for EVOLOCO_ARCHIVE on the bus")(
      "control.mode", po::value<std::string>()->default_value("real-time"),
      "real-time (fixed-rate loop), lockstep (one command per state) or state-triggered (real "
      "time, each arriving state starts a tick: a sensor-clocked loop)")(
      "control.state_timeout_ms", po::value<double>()->default_value(20),
      "ms without a robot state -> stale-state fault and damping (real-time and "
      "state-triggered modes)")(
      "control.lockstep_state_timeout_ms", po::value<double>()->default_value(2000),
      "lockstep mode: ms without a robot state -> stale-state fault and damping (the robot "
      "re-sends a state it has no answer to; keep this above its lockstep.resend_ms)")(
      "control.status_rate", po::value<double>()->default_value(10), "Hz, CONTROLLER_STATUS")(
      "control.reference_every", po::value<int>()->default_value(10),
      "publish SRBD_REFERENCE every N ticks while walking (0: never)")(
      "control.duration", po::value<double>()->default_value(0), "s, then exit; 0: until Ctrl-C")(
      "control.auto_stand", po::value<bool>()->default_value(false),
      "stand up as soon as the first robot state arrives")(
      "realtime.fifo_priority", po::value<int>()->default_value(0),
      "SCHED_FIFO priority of the loop (1-99); 0: normal scheduling")(
      "realtime.lock_memory", po::value<bool>()->default_value(false),
      "mlockall: no page faults in the loop")("realtime.cpu", po::value<int>()->default_value(-1),
                                              "pin to this CPU; -1: any")(
      "timing.warmup", po::value<double>()->default_value(1.0),
      "s after the first robot state before ticks count in the timing figures")(
      "timing.report", po::value<std::string>()->default_value(""),
      "file for the per-tick timing figures at exit (key value lines); empty: none");
}

ControllerProcessSettings controller_process_settings(const Config& cfg) {
  ControllerProcessSettings s;
  s.robot_file = resolve_project_path(cfg.get_path("robot.file")).string();
  if (!cfg.get<std::string>("archive").empty()) s.archive_file = cfg.get_path("archive").string();
  s.auto_stand = cfg.get<bool>("control.auto_stand");
  s.mode_name = cfg.get<std::string>("control.mode");
  using Mode = ControllerNodeOptions::Mode;
  if (s.mode_name == "real-time")
    s.node.mode = Mode::kRealTime;
  else if (s.mode_name == "lockstep")
    s.node.mode = Mode::kLockstep;
  else if (s.mode_name == "state-triggered")
    s.node.mode = Mode::kStateTriggered;
  else
    cfg.fail("control.mode", "must be real-time, lockstep or state-triggered");
  s.node.state_timeout_s =
      cfg.get_in_range<double>("control.state_timeout_ms", 1.0, 60000.0) * 1e-3;
  s.node.lockstep_state_timeout_s =
      cfg.get_in_range<double>("control.lockstep_state_timeout_ms", 1.0, 3600000.0) * 1e-3;
  s.node.status_rate_hz = cfg.get_in_range<double>("control.status_rate", 0.1, 1000.0);
  s.node.reference_every = cfg.get_in_range<int>("control.reference_every", 0, 1000000);
  s.node.duration_s = cfg.get_in_range<double>("control.duration", 0.0, 1e9);
  s.node.timing_warmup_s = cfg.get_in_range<double>("timing.warmup", 0.0, 1e6);
  s.timing_report = cfg.get<std::string>("timing.report");
  s.realtime.fifo_priority = cfg.get_in_range<int>("realtime.fifo_priority", 0, 99);
  s.realtime.lock_memory = cfg.get<bool>("realtime.lock_memory");
  s.realtime.cpu = cfg.get_in_range<int>("realtime.cpu", -1, 1023);
  return s;
}

std::optional<archive_t> start_controller(Controller& controller,
                                          const ControllerProcessSettings& settings) {
  std::optional<archive_t> archive;
  if (!settings.archive_file.empty()) {
    archive = load_archive(settings.archive_file);
    controller.set_archive(*archive);
  }
  if (settings.auto_stand) {
    policy_select_t stand{};
    stand.command = policy_select_t::COMMAND_STAND;
    controller.request(stand);
  }
  return archive;
}

}  // namespace evoloco
