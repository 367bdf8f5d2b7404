#include "controller/controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "core/srbd/descriptor.h"

namespace evoloco {

namespace {
constexpr double kPi = 3.14159265358979323846;
// mode_time_s_ is a sum of dt, so the first tick of a mode is mode_time_s_ <= this many dt.
constexpr double kFirstTickOfMode_ticks = 1.5;
// s in stand before a queued walk starts (the stand-up's last motion settles).
constexpr double kStandBeforeWalk_s = 0.2;
// s the stop blend lasts beyond the longest swing still under way.
constexpr double kStopAfterSwing_s = 0.05;
// s, shortest time a swing foot of a stop gets to reach its foothold.
constexpr double kStopMinLanding_s = 0.1;

// Quintic smooth step on [0, 1] and its derivatives (per unit of s).
struct Blend {
  double s, ds, dds;
};
Blend smooth(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return {x * x * x * (10 - 15 * x + 6 * x * x), 30 * x * x * (1 - x) * (1 - x),
          60 * x * (1 - x) * (1 - 2 * x)};
}

Eigen::Matrix3d rz(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
}
}  // namespace

BasePose base_pose_of(const robot_state_t& s) {
  BasePose b;
  b.pos_world = Eigen::Vector3d(s.base_pos_world[0], s.base_pos_world[1], s.base_pos_world[2]);
  b.rot_world = Eigen::Quaterniond(s.base_quat_world[0], s.base_quat_world[1], s.base_quat_world[2],
                                   s.base_quat_world[3])
                    .normalized()
                    .toRotationMatrix();
  return b;
}

MeasuredBase measured_base_of(const robot_state_t& s, const Eigen::VectorXd& q,
                              const RobotModel& robot, Wbik& wbik) {
  MeasuredBase m;
  const BasePose b = base_pose_of(s);
  m.pos_world = b.pos_world;
  m.rot_world = b.rot_world;
  m.linvel_world =
      Eigen::Vector3d(s.base_linvel_world[0], s.base_linvel_world[1], s.base_linvel_world[2]);
  m.angvel_body =
      Eigen::Vector3d(s.base_angvel_body[0], s.base_angvel_body[1], s.base_angvel_body[2]);
  std::array<Eigen::Vector3d, kMaxWbikLegs> centres;
  wbik.foot_positions_world(b, q, centres);
  for (int i = 0; i < robot.num_legs(); ++i)
    m.foot_pos_world[i] = centres[i] - Eigen::Vector3d(0, 0, robot.legs()[i].foot_radius);
  return m;
}

Controller::Controller(const RobotModel& robot, const ControllerParams& params)
    : robot_(robot),
      params_(params),
      n_(robot.num_joints()),
      legs_(robot.num_legs()),
      wbik_(robot,
            [&] {
              WbikOptions o = params.wbik;
              o.dt_s = params.dt_s;
              return o;
            }()),
      impedance_(robot, ImpedanceGains{params.kp, params.kd, params.gravity_compensation,
                                       params.torque_limit_scale}),
      kd_(params.kd),
      srbd_(robot.srbd_parameters()),
      tracker_(params.tracking, srbd_.mass, srbd_.inertia_com, srbd_.com_body, legs_),
      flight_(params.flight) {
  if (params.jump_kd.size() != 0 && params.jump_kd.size() != n_) {
    throw std::invalid_argument("impedance jump_kd has " + std::to_string(params.jump_kd.size()) +
                                " values, the robot " + std::to_string(n_) + " joints");
  }
  command_.num_joints = n_;
  for (auto* v : {&command_.tau_ff, &command_.q_des, &command_.qd_des, &command_.kp, &command_.kd})
    v->assign(n_, 0.0);
  command_.mode = joint_command_t::MODE_DAMPING;
  command_.state_seq = -1;
  reference_msg_.num_feet = legs_;
  reference_msg_.foot_pos_world.assign(legs_, {0, 0, 0});
  reference_msg_.foot_vel_world.assign(legs_, {0, 0, 0});
  reference_msg_.foot_force_world.assign(legs_, {0, 0, 0});
  reference_msg_.foot_stance.assign(legs_, true);
  reference_msg_.foot_phase.assign(legs_, 0);
  reference_msg_.cell = -1;
  reference_msg_.base_quat_world[0] = 1;
  status_.mode = controller_status_t::MODE_IDLE;
  status_.active_cell = -1;
  for (auto* v : {&q_start_, &q_stand_, &q_d_, &qd_d_, &qd_prev_, &qdd_d_, &q_meas_, &qd_meas_,
                  &tau_ff_, &tau_contact_, &zero_})
    v->setZero(n_);
  q_stand_ = robot.nominal_q();
}

Controller::~Controller() = default;

void Controller::set_archive(const archive_t& archive) {
  if (archive.num_outputs != policy_num_outputs(legs_) ||
      archive.num_inputs != policy_num_inputs(legs_)) {
    throw std::invalid_argument("archive " + archive.archive_id + " is for a network of " +
                                std::to_string(archive.num_inputs) + " inputs and " +
                                std::to_string(archive.num_outputs) + " outputs; this robot has " +
                                std::to_string(legs_) + " feet");
  }
  const SrbdSetup setup = srbd_setup_from_text(archive.config_text, {},
                                               "archive " + archive.archive_id, params_.robot_file);
  if (setup.num_hidden != archive.num_hidden) {
    throw std::invalid_argument("archive " + archive.archive_id + ": hidden layer " +
                                std::to_string(archive.num_hidden) +
                                " but its configuration says " + std::to_string(setup.num_hidden));
  }
  if (status_.mode == controller_status_t::MODE_WALK ||
      status_.mode == controller_status_t::MODE_STOP) {
    // Keep the running reference alive: it refers to the old world. Swap at the next walk.
    throw std::runtime_error("a new archive cannot replace the one in use while walking");
  }
  reference_.reset();
  nominal_.reset();
  world_ = std::make_unique<SrbdWorld>(setup);
  archive_ = std::make_unique<archive_t>(archive);
  reference_ =
      std::make_unique<SrbdReference>(world_->runner(), srbd_.com_body, params_.swing_clearance_m);
  nominal_ =
      std::make_unique<SrbdReference>(world_->runner(), srbd_.com_body, params_.swing_clearance_m);
  cycles_.reset();
  long_walk_gait_ = gait_listed(params_.drive.long_walk_gaits, archive.gait);
  closed_loop_cycles_ = gait_listed(params_.drive.closed_loop_gaits, archive.gait);
  if (params_.drive.continuous) {
    CycleLibraryOptions o;
    o.skip_start_s = params_.drive.skip_start_s;
    o.max_play_s = params_.drive.max_play_s;
    cycles_ = std::make_unique<CycleLibrary>(world_->runner(), archive, setup.rules.steps, o);
  }
  status_.archive_id = archive.archive_id;
  // Measured per gait (docs/results.md, "Closed loop that tracks the plan", "Flight
  // compensation", "Height integral"): the jump's swing frame, damping and height integral.
  tracker_.set_params(params_.tracking.for_gait(archive.gait));
  kd_ = params_.kd_for_gait(archive.gait);
  // A flight: a step of the cycle where every foot swings (the jump); only then is there a
  // flight to compensate, and the plan is copied and leaned per tick.
  flight_gait_ = false;
  for (int k = 0; k < setup.gait.cycle_steps && !flight_gait_; ++k) {
    bool all_swing = setup.gait.num_feet > 0;
    for (int i = 0; i < setup.gait.num_feet; ++i)
      all_swing = all_swing && setup.gait.in_swing(setup.gait.initial_phase[i] + k);
    flight_gait_ = all_swing;
  }
}

int Controller::cell_for_heading(double heading_rad) const {
  if (!archive_) return -1;
  int best = -1;
  double best_d = 1e9;
  for (int c = 0; c < archive_->num_cells; ++c) {
    if (!archive_->cells[c].filled) continue;
    const double d =
        std::abs(wrap_angle(cell_center_heading(c, archive_->num_cells) - heading_rad));
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

bool Controller::refuse(const std::string& why) {
  status_.refusal_text = why;
  return false;
}

int Controller::start_cell_for(double heading_world_rad) const {
  const double relative = wrap_angle(heading_world_rad - heading_yaw(last_base_.rot_world));
  if (!cycles_) return cell_for_heading(relative);
  // The direction each cell walks over its start transient (before the first switch): the
  // 10 s descriptor of a curving path says little about its first second.
  int best = -1;
  double best_d = 1e9;
  const int e = cycles_->first_entry();
  for (int c = 0; c < cycles_->num_cells(); ++c) {
    const auto& cy = cycles_->cycles(c);
    if (static_cast<int>(cy.size()) <= e) continue;
    const Eigen::Vector3d d = cy[e].start.p_world - cy[0].start.p_world;
    const double diff = std::abs(wrap_angle(std::atan2(d.y(), d.x()) - relative));
    if (diff < best_d) best_d = diff, best = c;
  }
  return best >= 0 ? best : cell_for_heading(relative);
}

bool Controller::request(const policy_select_t& r) {
  status_.refusal_text.clear();
  const int8_t m = status_.mode;
  const bool damping = m == controller_status_t::MODE_IDLE || m == controller_status_t::MODE_DAMP;
  switch (r.command) {
    case policy_select_t::COMMAND_DAMP:
      if (status_.goal_state == controller_status_t::GOAL_ACTIVE) {
        finish_goal(controller_status_t::GOAL_UNREACHABLE, "goto: cancelled by a damp request");
      }
      pending_walk_.reset();
      enter(controller_status_t::MODE_DAMP);
      return true;
    case policy_select_t::COMMAND_STAND:
      if (damping) {
        if (last_tilt_rad_ > params_.max_tilt_rad) {
          return refuse(
              "stand refused: the trunk is tilted " +
              std::to_string(static_cast<int>(std::lround(last_tilt_rad_ * 180 / kPi))) +
              " deg (faults.max_tilt " +
              std::to_string(static_cast<int>(std::lround(params_.max_tilt_rad * 180 / kPi))) +
              " deg): the robot lies on its side or back; reset the simulator "
              "(evoloco-select --command reset) or right the robot by hand, then stand");
        }
        status_.faults = 0;
        status_.fault_text.clear();
        enter(controller_status_t::MODE_STAND_UP);
      } else if (m == controller_status_t::MODE_WALK) {
        enter(controller_status_t::MODE_STOP);
      }
      return true;
    case policy_select_t::COMMAND_STOP:
      pending_walk_.reset();
      switch_to_cell_.reset();
      if (status_.goal_state == controller_status_t::GOAL_ACTIVE) {
        finish_goal(controller_status_t::GOAL_NONE, "");
      }
      drive_ = Drive::cell;
      if (m == controller_status_t::MODE_WALK) enter(controller_status_t::MODE_STOP);
      return true;
    case policy_select_t::COMMAND_WALK:
    case policy_select_t::COMMAND_GOTO: {
      const bool go_to = r.command == policy_select_t::COMMAND_GOTO;
      const std::string what = go_to ? "goto" : "walk";
      if (!archive_) return refuse(what + " refused: no archive loaded");
      if (damping) {
        return refuse(
            what + " refused: stand first (the controller is " +
            (m == controller_status_t::MODE_IDLE
                 ? std::string("idle")
                 : "damping" + (status_.fault_text.empty() ? std::string()
                                                           : " after: " + status_.fault_text)) +
            ")");
      }
      double heading = 0;
      if (go_to) {
        if (!std::isfinite(r.goal_x) || !std::isfinite(r.goal_y) ||
            (r.has_goal_yaw && !std::isfinite(r.goal_yaw))) {
          return refuse("goto refused: the goal is not a finite number");
        }
        if (!cycles_) return refuse("goto refused: needs drive.continuous (gait cycles)");
        const Eigen::Vector2d d =
            Eigen::Vector2d(r.goal_x, r.goal_y) - last_base_.pos_world.head<2>();
        heading = std::atan2(d.y(), d.x());
        goal_ = Eigen::Vector2d(r.goal_x, r.goal_y);
        has_goal_yaw_ = r.has_goal_yaw;
        goal_yaw_rad_ = r.goal_yaw;
        goal_best_m_ = d.norm();
        goal_best_at_s_ = walk_time_s_;
        goal_stopping_ = false;
        status_.goal_x = r.goal_x;
        status_.goal_y = r.goal_y;
        status_.goal_distance_m = d.norm();
        if (d.norm() <= params_.drive.goto_tolerance_m && m == controller_status_t::MODE_STAND) {
          status_.goal_state = controller_status_t::GOAL_REACHED;
          return true;
        }
        status_.goal_state = controller_status_t::GOAL_ACTIVE;
      } else if (r.by_heading) {
        if (!std::isfinite(r.heading_rad)) {
          return refuse("walk refused: the heading is not a finite number");
        }
        heading = r.heading_rad;
      }
      const int cell = go_to || r.by_heading ? start_cell_for(heading) : r.cell;
      if (!archive_ || cell < 0 || cell >= archive_->num_cells || !archive_->cells[cell].filled) {
        if (go_to) status_.goal_state = controller_status_t::GOAL_NONE;
        return refuse(what + " refused: cell " + std::to_string(cell) + " is not filled");
      }
      if (!go_to && status_.goal_state == controller_status_t::GOAL_ACTIVE) {
        finish_goal(controller_status_t::GOAL_NONE, "");  // a walk replaces the goto
      }
      const Drive before = drive_;
      drive_ = go_to ? Drive::go_to : (r.by_heading ? Drive::heading : Drive::cell);
      if (drive_ != Drive::cell) {
        if (before == Drive::cell || std::abs(wrap_angle(heading - asked_heading_rad_)) > 0.35) {
          hold_correction_rad_ = 0;
          heading_since_s_ = walk_time_s_;
        }
        asked_heading_rad_ = heading;
      }
      return request_walk(cell);
    }
    default:
      return refuse("unknown command " + std::to_string(r.command));
  }
}

bool Controller::request_walk(int cell) {
  if (status_.mode == controller_status_t::MODE_WALK) {
    if (cycles_) {
      // Continuous: the next gait-cycle boundary takes it (heading and goto choose there).
      if (drive_ == Drive::cell && cell != status_.active_cell) switch_to_cell_ = cell;
      if (drive_ != Drive::cell) switch_to_cell_.reset();
      return true;
    }
    if (cell == status_.active_cell) return true;
    pending_walk_ = cell;  // finish this walk first
    enter(controller_status_t::MODE_STOP);
    return true;
  }
  pending_walk_ = cell;  // taken at the next tick in STAND (after STAND_UP / STOP)
  return true;
}

void Controller::finish_goal(int8_t goal_state, const std::string& text) {
  status_.goal_state = goal_state;
  goal_stopping_ = false;
  if (!text.empty()) status_.refusal_text = text;
  if (drive_ == Drive::go_to) drive_ = Drive::cell;
}

void Controller::enter(int8_t mode) {
  status_.mode = mode;
  mode_time_s_ = 0;
  if (mode != controller_status_t::MODE_WALK && mode != controller_status_t::MODE_STOP) {
    status_.active_cell = -1;
  }
}

void Controller::fault(int32_t bit, const std::string& text) {
  status_.faults |= bit;
  status_.fault_text = text;
  pending_walk_.reset();
  if (status_.goal_state == controller_status_t::GOAL_ACTIVE) {
    finish_goal(controller_status_t::GOAL_UNREACHABLE, "goto: stopped by a fault: " + text);
  }
  enter(controller_status_t::MODE_DAMP);
}

bool Controller::check_safety(const robot_state_t& s) {
  const int8_t m = status_.mode;
  if (m == controller_status_t::MODE_IDLE || m == controller_status_t::MODE_DAMP) {
    robot_fallen_before_ = (s.flags & robot_state_t::FLAG_FALLEN) != 0;
    return true;
  }
  const BasePose b = base_pose_of(s);
  const double tilt = std::acos(std::clamp(b.rot_world(2, 2), -1.0, 1.0));
  if (tilt > params_.max_tilt_rad) {
    fault(controller_status_t::FAULT_TILT,
          "trunk tilt " + std::to_string(tilt) + " rad > " + std::to_string(params_.max_tilt_rad));
    return false;
  }
  // During stand-up the trunk starts low: check the height only once standing.
  if (m != controller_status_t::MODE_STAND_UP && b.pos_world.z() < params_.min_base_height_m) {
    fault(controller_status_t::FAULT_LOW_BASE, "trunk height " + std::to_string(b.pos_world.z()) +
                                                   " m < " +
                                                   std::to_string(params_.min_base_height_m));
    return false;
  }
  // A robot lying on the ground reports a fall (and may latch it): that is where a stand-up
  // starts. A fall counts when the flag appears after the stand-up.
  const bool fallen = (s.flags & robot_state_t::FLAG_FALLEN) != 0;
  const bool new_fall = fallen && !robot_fallen_before_;
  robot_fallen_before_ = fallen;
  if (m != controller_status_t::MODE_STAND_UP && new_fall) {
    fault(controller_status_t::FAULT_ROBOT, "the robot reports a fall");
    return false;
  }
  return true;
}

void Controller::fill_damping(const robot_state_t& s) {
  command_.mode = joint_command_t::MODE_DAMPING;
  for (int j = 0; j < n_; ++j) {
    command_.tau_ff[j] = 0;
    command_.q_des[j] = s.q[j];
    command_.qd_des[j] = 0;
    command_.kp[j] = 0;
    command_.kd[j] = params_.damping_kd;
  }
}

void Controller::fill_impedance(const Eigen::VectorXd& q_d, const Eigen::VectorXd& qd_d,
                                const Eigen::VectorXd& qdd_d) {
  impedance_.feedforward(q_meas_, qdd_d, tau_ff_);
  command_.mode = joint_command_t::MODE_IMPEDANCE;
  for (int j = 0; j < n_; ++j) {
    command_.tau_ff[j] = impedance_.clamp(j, tau_ff_[j]);
    command_.q_des[j] = q_d[j];
    command_.qd_des[j] = qd_d[j];
    command_.kp[j] = params_.kp[j];
    command_.kd[j] = kd_[j];
  }
}

const joint_command_t& Controller::resend() {
  command_.seq = command_seq_++;
  return command_;
}

const joint_command_t& Controller::tick_stale(const std::string& why) {
  if (status_.mode != controller_status_t::MODE_IDLE &&
      status_.mode != controller_status_t::MODE_DAMP) {
    fault(controller_status_t::FAULT_STALE_STATE, why);
  } else if (status_.mode == controller_status_t::MODE_DAMP) {
    status_.faults |= controller_status_t::FAULT_STALE_STATE;
    status_.fault_text = why;
  }
  command_.mode = joint_command_t::MODE_DAMPING;
  for (int j = 0; j < n_; ++j) {
    command_.tau_ff[j] = command_.kp[j] = command_.qd_des[j] = 0;
    command_.kd[j] = params_.damping_kd;
  }
  command_.seq = command_seq_++;
  return command_;
}

const joint_command_t& Controller::tick(const robot_state_t& s) {
  command_.utime = s.utime;
  command_.seq = command_seq_++;
  command_.state_seq = s.seq;
  if (s.num_joints != n_ || static_cast<int>(s.q.size()) != n_ ||
      static_cast<int>(s.qd.size()) != n_) {
    fault(controller_status_t::FAULT_ROBOT, "robot state has " + std::to_string(s.num_joints) +
                                                " joints, expected " + std::to_string(n_));
    fill_damping(s);
    return command_;
  }
  for (int j = 0; j < n_; ++j) {
    q_meas_[j] = s.q[j];
    qd_meas_[j] = s.qd[j];
  }
  const double dt = params_.dt_s;
  mode_time_s_ += dt;
  last_base_ = base_pose_of(s);
  last_tilt_rad_ = std::acos(std::clamp(last_base_.rot_world(2, 2), -1.0, 1.0));
  if (!check_safety(s)) {
    fill_damping(s);
    return command_;
  }
  qdd_d_.setZero();
  switch (status_.mode) {
    case controller_status_t::MODE_IDLE:
    case controller_status_t::MODE_DAMP:
      fill_damping(s);
      break;
    case controller_status_t::MODE_STAND_UP: {
      if (mode_time_s_ <= dt * kFirstTickOfMode_ticks) q_start_ = q_meas_;
      const Blend b = smooth(mode_time_s_ / params_.stand_up_s);
      q_d_ = q_start_ + b.s * (q_stand_ - q_start_);
      qd_d_ = (b.ds / params_.stand_up_s) * (q_stand_ - q_start_);
      qdd_d_ = (b.dds / (params_.stand_up_s * params_.stand_up_s)) * (q_stand_ - q_start_);
      fill_impedance(q_d_, qd_d_, params_.feedforward_acceleration ? qdd_d_ : zero_);
      if (mode_time_s_ >= params_.stand_up_s) enter(controller_status_t::MODE_STAND);
      break;
    }
    case controller_status_t::MODE_STAND:
      q_d_ = q_stand_;
      qd_d_.setZero();
      fill_impedance(q_d_, qd_d_, zero_);
      if (pending_walk_ && mode_time_s_ > kStandBeforeWalk_s) {
        const int cell = *pending_walk_;
        pending_walk_.reset();
        start_walk(s, cell);
      }
      break;
    case controller_status_t::MODE_WALK:
      walk_tick(s);
      break;
    case controller_status_t::MODE_STOP:
      stop_tick();
      break;
  }
  drive_tick(s);
  return command_;
}

void Controller::drive_tick(const robot_state_t&) {
  const bool walking = status_.mode == controller_status_t::MODE_WALK;
  const Eigen::Vector2d trunk = last_base_.pos_world.head<2>();
  if (walking) {
    walk_time_s_ += params_.dt_s;
    if (path_decimation_++ % 10 == 0) path_.add(walk_time_s_, trunk.x(), trunk.y());
  }
  if (status_.goal_state == controller_status_t::GOAL_ACTIVE ||
      status_.goal_state == controller_status_t::GOAL_REACHED ||
      status_.goal_state == controller_status_t::GOAL_UNREACHABLE) {
    status_.goal_distance_m = (goal_ - trunk).norm();
  }
  status_.has_heading = walking && drive_ != Drive::cell;
  if (drive_ == Drive::go_to) {
    const Eigen::Vector2d d = goal_ - trunk;
    status_.asked_heading_rad = std::atan2(d.y(), d.x());
  } else {
    status_.asked_heading_rad = drive_ == Drive::heading ? asked_heading_rad_ : 0.0;
  }
  if (!walking || drive_ != Drive::go_to ||
      status_.goal_state != controller_status_t::GOAL_ACTIVE) {
    return;
  }
  const double dist = status_.goal_distance_m;
  const DriveParams& p = params_.drive;
  if (dist <= p.goto_stop_radius_m) {
    goal_stopping_ = true;
    enter(controller_status_t::MODE_STOP);
    return;
  }
  if (dist < goal_best_m_ - 0.05) {
    goal_best_m_ = dist;
    goal_best_at_s_ = walk_time_s_;
  } else if (walk_time_s_ - goal_best_at_s_ > p.goto_no_progress_s) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "goto: unreachable, no progress for %.0f s; stopped %.2f m from the goal",
                  p.goto_no_progress_s, dist);
    finish_goal(controller_status_t::GOAL_UNREACHABLE, text);
    enter(controller_status_t::MODE_STOP);
  }
}

void Controller::start_walk(const robot_state_t& s, int cell) {
  const BasePose measured = base_pose_of(s);
  walk_time_s_ = 0;
  heading_since_s_ = 0;
  hold_correction_rad_ = 0;
  hold_yaw_rad_ = heading_yaw(measured.rot_world);
  path_.clear();
  path_decimation_ = 0;
  switch_to_cell_.reset();
  goal_best_at_s_ = 0;
  if (cycles_ && !cycles_->cycles(cell).empty()) {
    // From a stand: the trunk pose and stance feet as measured, at rest.
    MeasuredBase m = measured_base_of(s, q_meas_, robot_, wbik_);
    m.linvel_world.setZero();
    m.angvel_body.setZero();
    restart_cycle(cell, 0, m, false);
  } else {
    const archive_cell_t& c = archive_->cells[cell];
    reference_->start(
        c.params, measured.pos_world.x(), measured.pos_world.y(), heading_yaw(measured.rot_world),
        resynchronising() ? params_.closed_loop_gain : 0.0, params_.closed_loop_channels);
    if (resynchronising()) {
      nominal_->start(c.params, measured.pos_world.x(), measured.pos_world.y(),
                      heading_yaw(measured.rot_world), 0.0);
    }
  }
  walk_ticks_ = 0;           // both paths: the closed-loop lag ring refills from this stand
  plan_clock_offset_s_ = 0;  // after the first start: a stopped walk's reference still runs
  tracker_.reset(reference_->time_s());
  const Gait& gait = world_->setup().gait;
  flight_.reset((gait.cycle_steps - gait.swing_steps) * world_->setup().model.dt_s,
                gait.swing_steps * world_->setup().model.dt_s);
  ik_base_.pos_world = reference_->sample().base_pos_world;
  ik_base_.rot_world = reference_->sample().base_rot_world;
  q_d_ = q_stand_;
  qd_prev_.setZero();
  enter(controller_status_t::MODE_WALK);
  status_.active_cell = cell;
  reference_msg_.cell = cell;
}

void Controller::track(const WbikTargets& targets, const Eigen::Vector3d& base_vel_world,
                       const Eigen::Vector3d& base_angvel_world,
                       const std::array<Eigen::Vector3d, kMaxWbikLegs>& foot_vel_world) {
  const WbikResult r = wbik_.solve(targets, ik_base_, q_d_);
  status_.wbik_residual = r.residual;
  status_.wbik_iterations = r.iterations;
  // Desired joint velocities: the velocity IK of the reference's base twist and foot velocities.
  wbik_.solve_velocity(ik_base_, q_d_, base_vel_world, base_angvel_world, foot_vel_world, qd_d_);
  qdd_d_ = (qd_d_ - qd_prev_) / params_.dt_s;
  qd_prev_ = qd_d_;
  if (!params_.feedforward_acceleration) qdd_d_.setZero();
  fill_impedance(q_d_, qd_d_, qdd_d_);
}

void Controller::walk_tick(const robot_state_t& s) {
  // Measured in open loop too: the reference records its difference from the plan.
  const MeasuredBase measured = measured_base_of(s, q_meas_, robot_, wbik_);
  // (measured_base_of always takes the stance feet from the encoders, as drive.resync =
  // robot_feet needs at a cycle boundary.)
  const SrbdSetup& setup = world_->setup();
  if (!cycles_ && params_.stop_at_episode_end &&
      reference_->time_s() + 0.5 * params_.dt_s >= setup.rules.steps * setup.model.dt_s) {
    enter(controller_status_t::MODE_STOP);  // the episode is over
    stop_tick();
    return;
  }
  const int lag = std::clamp(params_.closed_loop_lag_ticks, 0, kMaxClosedLoopLag);
  const size_t ring = measured_ring_.size();
  if (walk_ticks_ == 0) measured_ring_.fill(measured);  // before the walk: as it stood
  measured_ring_[walk_ticks_ % ring] = measured;
  const MeasuredBase& fed_back =
      measured_ring_[(walk_ticks_ + static_cast<int64_t>(ring) - lag) % ring];
  ++walk_ticks_;
  const ReferenceSample& ref =
      reference_->advance(params_.dt_s, lag > 0 && resynchronising() ? &fed_back : &measured);
  if (resynchronising()) nominal_->advance(params_.dt_s, nullptr);
  if (cycles_ && reference_->valid() && reference_->step_index() >= cycles_->cycle_steps()) {
    on_cycle_boundary(s, measured);  // ref (the reference's sample) now starts the next cycle
  }
  if (!reference_->valid()) {
    status_.fault_text = "the SRBD reference diverged: stopping";
    enter(controller_status_t::MODE_STOP);
    stop_tick();
    return;
  }
  const bool track_plan = tracking();
  // The trunk tracked and the legs placed from: the plan's, leaned in flight gaits.
  const bool leaning = track_plan && flight_gait_ && flight_.enabled();
  const ReferenceSample& plan = leaning ? leaned_ : ref;
  if (track_plan) {
    std::array<bool, kMaxWbikLegs> robot_contact{};
    std::array<double, kMaxWbikLegs> progress{};
    bool plan_flight = legs_ > 0;  // no foot of the plan on the ground
    for (int i = 0; i < legs_; ++i) {
      robot_contact[i] = s.foot_contact[i];
      progress[i] = ref.stance[i] ? 1.0 : reference_->swing_progress(i);
      plan_flight = plan_flight && !ref.stance[i];
    }
    if (leaning) {
      flight_.update(plan_clock_offset_s_ + reference_->time_s(), plan_flight, ref.base_rot_world,
                     measured.rot_world, ref.base_angvel_world, measured.angvel_body);
      lean_plan(ref, flight_.lean_world(), flight_.lean_rate_world(), leaned_);
    }
    tracker_.update(reference_->time_s(), plan, measured, robot_contact, progress);
  }
  WbikTargets t;
  t.base.pos_world = plan.base_pos_world;
  t.base.rot_world = plan.base_rot_world;
  if (track_plan &&
      params_.tracking.stance_targets == PlanTrackingParams::StanceTargets::measured_base) {
    // The legs' targets from the measured trunk: the springs hold no trunk pose of their own.
    t.base.pos_world = ik_base_.pos_world = measured.pos_world;
    t.base.rot_world = ik_base_.rot_world = measured.rot_world;
  }
  std::array<Eigen::Vector3d, kMaxWbikLegs> foot_vel;
  foot_vel.fill(Eigen::Vector3d::Zero());  // {} would leave Eigen vectors uninitialised
  for (int i = 0; i < legs_; ++i) {
    const Eigen::Vector3d& foot =
        track_plan ? tracker_.foot_target_world()[i] : ref.foot_pos_world[i];
    t.foot_pos_world[i] = foot + Eigen::Vector3d(0, 0, robot_.legs()[i].foot_radius);
    foot_vel[i] = ref.foot_vel_world[i];
  }
  track(t, plan.base_linvel_world, plan.base_angvel_world, foot_vel);
  // Closed loop with the height fed back, or tracking the plan: the position targets no
  // longer carry the weight by the springs' deflection; the SRBD's normal forces must
  // (docs/controller.md).
  const ControllerParams::ContactFeedforward feedforward =
      track_plan || (resynchronising() && params_.closed_loop_channels.height)
          ? ControllerParams::ContactFeedforward::full
          : params_.contact_feedforward;
  if (feedforward != ControllerParams::ContactFeedforward::off) {
    std::array<Eigen::Vector3d, kMaxWbikLegs> force;
    force.fill(Eigen::Vector3d::Zero());
    std::array<bool, kMaxWbikLegs> contact{};
    for (int i = 0; i < legs_; ++i) {
      force[i] = track_plan ? tracker_.foot_force_world()[i] : ref.foot_force_world[i];
      if (feedforward == ControllerParams::ContactFeedforward::horizontal) {
        force[i].z() = 0;  // the support stays with the springs: no saturation
      }
      contact[i] = ref.stance[i] && s.foot_contact[i];  // no push into the air
    }
    tau_contact_.setZero();
    wbik_.add_contact_torques(measured.rot_world, q_meas_, force, contact, tau_contact_);
    for (int j = 0; j < n_; ++j)
      command_.tau_ff[j] = impedance_.clamp(j, tau_ff_[j] + tau_contact_[j]);
  }
  fill_reference_message(ref, s.utime);
  stop_from_ = ref;
}

void Controller::stop_tick() {
  const double dt = params_.dt_s;
  if (mode_time_s_ <= dt * kFirstTickOfMode_ticks) {
    // Goal: level trunk over the centre of the final footholds, at the nominal height.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i = 0; i < legs_; ++i) {
      const bool swinging = reference_ && reference_->running() && !stop_from_.stance[i];
      centre += swinging ? reference_->touchdown_world(i) : stop_from_.foot_pos_world[i];
    }
    centre /= legs_;
    Eigen::Vector3d nominal_centre = Eigen::Vector3d::Zero();
    for (const auto& f : srbd_.feet_body) nominal_centre += f;
    nominal_centre /= legs_;
    const double yaw = heading_yaw(stop_from_.base_rot_world);
    stop_base_goal_.rot_world = rz(yaw);
    stop_base_goal_.pos_world = centre - stop_base_goal_.rot_world * nominal_centre;
  }
  double longest_swing = 0;
  for (int i = 0; i < legs_; ++i) {
    if (!stop_from_.stance[i] && reference_) {
      longest_swing = std::max(longest_swing, reference_->swing_remaining_s(i));
    }
  }
  const double duration = std::max(params_.stop_settle_s, longest_swing + kStopAfterSwing_s);
  const Blend b = smooth(mode_time_s_ / duration);
  WbikTargets t;
  t.base.pos_world =
      stop_from_.base_pos_world + b.s * (stop_base_goal_.pos_world - stop_from_.base_pos_world);
  t.base.rot_world = stop_from_.base_rot_world *
                     rotation_exp(b.s * rotation_log(stop_from_.base_rot_world.transpose() *
                                                     stop_base_goal_.rot_world));
  std::array<Eigen::Vector3d, kMaxWbikLegs> foot_vel;
  foot_vel.fill(Eigen::Vector3d::Zero());  // Eigen's default constructor leaves them undefined
  for (int i = 0; i < legs_; ++i) {
    Eigen::Vector3d p = stop_from_.foot_pos_world[i];
    if (!stop_from_.stance[i] && reference_) {
      // Straight down to the planned foothold, finishing with the rest of its swing time.
      const double remaining = std::max(reference_->swing_remaining_s(i), kStopMinLanding_s);
      const Blend f = smooth(mode_time_s_ / remaining);
      p += f.s * (reference_->touchdown_world(i) - p);
    }
    t.foot_pos_world[i] = p + Eigen::Vector3d(0, 0, robot_.legs()[i].foot_radius);
  }
  track(t, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), foot_vel);
  if (mode_time_s_ >= duration) {
    q_stand_ = q_d_;  // hold this stance
    enter(controller_status_t::MODE_STAND);
    reference_msg_.cell = -1;
    walk_entry_ = -1;
    if (goal_stopping_) {
      const double dist = (goal_ - last_base_.pos_world.head<2>()).norm();
      status_.goal_distance_m = dist;
      if (dist <= params_.drive.goto_tolerance_m) {
        finish_goal(controller_status_t::GOAL_REACHED, "");
      } else {
        char text[160];
        std::snprintf(text, sizeof text, "goto: stopped %.2f m from the goal (tolerance %.2f m)",
                      dist, params_.drive.goto_tolerance_m);
        finish_goal(controller_status_t::GOAL_UNREACHABLE, text);
      }
    }
  }
}

void Controller::on_cycle_boundary(const robot_state_t&, const MeasuredBase& measured) {
  const int cell = status_.active_cell;
  const DriveParams& p = params_.drive;
  const int n = reference_->step_index() / cycles_->cycle_steps();
  int next = walk_entry_ + n;
  if (next > cycles_->last(cell)) next = cycles_->loop_start(cell);
  int to_cell = cell, to_cycle = next;
  SrbdState current = reference_->current_state();
  // A long walk on one heading: the robot's own state is matched and the speed is capped (the
  // policies speed up over their episodes; at their final speeds few cycles match the robot).
  const bool long_walk = drive_ != Drive::cell && long_walk_gait_ &&
                         p.match == DriveParams::Match::robot &&
                         walk_time_s_ - heading_since_s_ >= p.match_robot_after_s;
  if (long_walk) {
    SrbdState ref_world = current;
    ref_world.R_world_body = reference_->to_world(current.R_world_body);
    for (int i = 0; i < current.num_feet; ++i)
      ref_world.feet[i].position_world = reference_->to_world(current.feet[i].position_world);
    current = measured_state(ref_world, measured.pos_world + measured.rot_world * srbd_.com_body,
                             measured.rot_world, measured.linvel_world, measured.angvel_body,
                             measured.foot_pos_world, cycles_->cycle_steps());
  }
  const bool settled = walk_time_s_ + 0.5 * params_.dt_s >= p.skip_start_s;
  const bool from_reference = p.resync == DriveParams::Resync::none;
  double yaw_offset = 0;
  if (drive_ == Drive::cell) {
    if (switch_to_cell_ && settled) {
      const int j =
          best_entry(*cycles_, *switch_to_cell_, current, std::numeric_limits<double>::infinity());
      if (j >= 0) to_cell = *switch_to_cell_, to_cycle = j;
      switch_to_cell_.reset();
    }
  } else if (settled) {
    const Eigen::Vector2d trunk = last_base_.pos_world.head<2>();
    double target = asked_heading_rad_;
    if (drive_ == Drive::go_to) target = std::atan2(goal_.y() - trunk.y(), goal_.x() - trunk.x());
    double walked = 0;
    // Windows reaching back into the turn to a new heading would wind the correction up.
    const double settle_s = long_walk_gait_ ? p.turn_settle_s : 0.0;
    if (path_.direction(p.hold_window_s, heading_since_s_ + settle_s, 0.03, walked)) {
      status_.walked_heading_rad = walked;
      const double e = wrap_angle(target - walked);
      // Integrate only while the cycles played could walk the corrected direction (no wind-up
      // during a turn the repertoire cannot make in one cycle).
      if (std::abs(wrap_angle(last_predicted_dir_rad_ - last_target_rad_)) < 0.25 &&
          std::abs(e) < 0.7) {
        hold_correction_rad_ = std::clamp(hold_correction_rad_ + p.hold_gain * e,
                                          -p.hold_max_correction_rad, p.hold_max_correction_rad);
      }
    }
    double yaw = heading_yaw(measured.rot_world);
    if (from_reference) yaw = heading_yaw(reference_->to_world(current.R_world_body));
    const double goal_yaw = drive_ == Drive::go_to && has_goal_yaw_
                                ? goal_yaw_rad_
                                : std::numeric_limits<double>::quiet_NaN();
    // Steer the yaw: the next cycle is placed turned towards the yaw to hold (the goal's final
    // yaw, else the walk's start yaw), at most yaw_steer per cycle; the robot tracks it.
    const double steer_to = std::isfinite(goal_yaw) ? goal_yaw : hold_yaw_rad_;
    yaw_offset = std::clamp(wrap_angle(steer_to - yaw), -p.yaw_steer_rad, p.yaw_steer_rad);
    yaw = wrap_angle(yaw + yaw_offset);
    DriveParams q = p;
    if (!long_walk) q.speed_cap_mps = 0;
    const CycleChoice c =
        choose_cycle(*cycles_, current, cell, next, yaw, wrap_angle(target + hold_correction_rad_),
                     goal_yaw, hold_yaw_rad_, q);
    if (c.cell >= 0) to_cell = c.cell, to_cycle = c.cycle;
    const double previous_prediction_rad = last_predicted_dir_rad_;
    last_predicted_dir_rad_ = c.predicted_dir_rad;
    last_target_rad_ = wrap_angle(target + hold_correction_rad_);
    static const bool debug = std::getenv("EVOLOCO_DRIVE_DEBUG") != nullptr;
    if (debug) {
      double last_cycle = 0;
      path_.direction(cycles_->cycle_s(), 0, 0.0, last_cycle);
      std::fprintf(stderr, "drive last cycle walked %.0f (predicted %.0f) speed %.2f\n",
                   last_cycle * 57.3, previous_prediction_rad * 57.3,
                   measured.linvel_world.head<2>().norm());
      std::fprintf(stderr,
                   "drive t %.2f yaw %.0f target %.0f corr %.0f walked %.0f -> cell %d cycle %d "
                   "pred %.0f cost %.2f (own %d/%d) dyaw %.1f\n",
                   walk_time_s_, yaw * 57.3, target * 57.3, hold_correction_rad_ * 57.3,
                   status_.walked_heading_rad * 57.3, c.cell, c.cycle, c.predicted_dir_rad * 57.3,
                   c.cost, cell, next,
                   c.cell >= 0 ? cycles_->cycles(c.cell)[c.cycle].yaw_change_rad * 57.3 : 0.0);
    }
  }
  restart_cycle(to_cell, to_cycle, measured, from_reference, yaw_offset);
}

void Controller::restart_cycle(int cell, int cycle, const MeasuredBase& measured,
                               bool from_reference, double yaw_offset_rad) {
  SrbdState e = cycles_->cycles(cell)[cycle].start;
  Eigen::Vector3d p_world;
  double yaw_world;
  if (from_reference && reference_->running()) {
    const SrbdState& cur = reference_->current_state();
    p_world = reference_->to_world(cur.p_world);
    yaw_world = heading_yaw(reference_->to_world(cur.R_world_body));
  } else {
    p_world = measured.pos_world + measured.rot_world * srbd_.com_body;
    yaw_world = heading_yaw(measured.rot_world);
  }
  if (yaw_offset_rad != 0 && params_.drive.resync != DriveParams::Resync::robot_feet) {
    // Steer only the trunk: the stance feet and the velocity stay where they are in the world
    // (turning them with the trunk would make the feet drag the trunk the other way).
    const Eigen::Matrix3d back = rz(-yaw_offset_rad);
    for (int i = 0; i < e.num_feet; ++i) {
      FootState& f = e.feet[i];
      if (!f.stance && f.phase % cycles_->cycle_steps() != 0) continue;  // in the air
      f.position_world = e.p_world + back * (f.position_world - e.p_world);
    }
    e.v_world = back * e.v_world;
  }
  yaw_world += yaw_offset_rad;  // the heading hold steering the yaw
  const double anchor_yaw = wrap_angle(yaw_world - heading_yaw(e.R_world_body));
  const Eigen::Matrix3d Ra = rz(anchor_yaw);
  const Eigen::Vector3d anchor = Eigen::Vector3d(p_world.x(), p_world.y(), 0) -
                                 Ra * Eigen::Vector3d(e.p_world.x(), e.p_world.y(), 0);
  if (!from_reference && params_.drive.resync == DriveParams::Resync::robot_feet) {
    for (int i = 0; i < e.num_feet; ++i) {
      FootState& f = e.feet[i];
      if (!f.stance && f.phase % cycles_->cycle_steps() != 0) continue;  // in the air
      const Eigen::Vector3d foot = Ra.transpose() * (measured.foot_pos_world[i] - anchor);
      f.position_world.x() = foot.x();
      f.position_world.y() = foot.y();
    }
  }
  walk_entry_ = cycle;  // before the starts: it decides closed loop (drive.closed_loop_gaits)
  // The plan's clock restarts with the cycle; what keeps time across cycles (the flight
  // compensation's lift-off and touch-down) reads it with the cycles before added.
  if (reference_->running()) plan_clock_offset_s_ += reference_->time_s();
  const std::span<const float> params(archive_->cells[cell].params);
  reference_->start_from(params, e, anchor.x(), anchor.y(), anchor_yaw,
                         resynchronising() ? params_.closed_loop_gain : 0.0,
                         params_.closed_loop_channels);
  if (resynchronising()) {
    nominal_->start_from(params, e, anchor.x(), anchor.y(), anchor_yaw, 0.0);
  }
  status_.active_cell = cell;
  reference_msg_.cell = cell;
}

void Controller::fill_reference_message(const ReferenceSample& r, int64_t utime) {
  reference_msg_.utime = utime;
  ++reference_msg_.seq;
  reference_msg_.t_s = r.t_s;
  const Eigen::Quaterniond q(r.base_rot_world);
  reference_msg_.base_quat_world[0] = q.w();
  reference_msg_.base_quat_world[1] = q.x();
  reference_msg_.base_quat_world[2] = q.y();
  reference_msg_.base_quat_world[3] = q.z();
  const Eigen::Vector3d w_body = r.base_rot_world.transpose() * r.base_angvel_world;
  for (int k = 0; k < 3; ++k) {
    reference_msg_.base_pos_world[k] = r.base_pos_world[k];
    reference_msg_.base_linvel_world[k] = r.base_linvel_world[k];
    reference_msg_.base_angvel_body[k] = w_body[k];
  }
  for (int i = 0; i < legs_; ++i) {
    for (int k = 0; k < 3; ++k) {
      reference_msg_.foot_pos_world[i][k] = r.foot_pos_world[i][k];
      reference_msg_.foot_vel_world[i][k] = r.foot_vel_world[i][k];
      reference_msg_.foot_force_world[i][k] = r.foot_force_world[i][k];
    }
    reference_msg_.foot_stance[i] = r.stance[i];
    reference_msg_.foot_phase[i] = r.phase[i];
  }
}

}  // namespace evoloco
