#include "simulator/simulator.h"

#include "core/robot/joint_impedance.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace evoloco {

namespace {

bool all_finite(const std::vector<double>& v) {
  for (const double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

bool all_non_negative(const std::vector<double>& v) {
  for (const double x : v) {
    if (x < 0) return false;
  }
  return true;
}

void copy_into(const std::vector<double>& from, Eigen::VectorXd& to) {
  for (Eigen::Index i = 0; i < to.size(); ++i) to[i] = from[static_cast<size_t>(i)];
}

}  // namespace

const char* to_string(CommandVerdict verdict) {
  switch (verdict) {
    case CommandVerdict::kAccepted:
      return "accepted";
    case CommandVerdict::kWrongSize:
      return "wrong joint count or mode";
    case CommandVerdict::kNonFinite:
      return "non-finite value";
    case CommandVerdict::kBadGain:
      return "negative kp or kd";
    case CommandVerdict::kOutOfOrder:
      return "seq not increasing";
    case CommandVerdict::kStale:
      return "answers a state too old or not yet published";
    case CommandVerdict::kLost:
      return "lost on the link";
  }
  return "?";
}

Simulator::Simulator(RobotModel robot, const SimulatorParams& params)
    : robot_(std::move(robot)),
      params_(params),
      world_(robot_, params.world),
      n_(robot_.num_joints()),
      sensor_rng_(params.sensor.seed),
      link_rng_(params.link.seed) {
  state_ = robot_state_t{};  // LCM structs do not initialise their members
  state_.flags = 0;
  state_.rejected_stale = state_.rejected_out_of_order = state_.rejected_nonfinite = 0;
  state_.rejected_size = state_.rejected_gains = 0;
  for (auto* v : {&tau_ff_, &q_des_, &qd_des_, &kp_, &kd_, &q_, &qd_, &tau_}) {
    *v = Eigen::VectorXd::Zero(n_);
  }
  state_.seq = 0;
  state_.last_command_seq = -1;
  state_.num_joints = n_;
  state_.joint_names = robot_.joint_names();
  state_.q.assign(n_, 0.0);
  state_.qd.assign(n_, 0.0);
  state_.tau.assign(n_, 0.0);
  state_.num_feet = world_.num_feet();
  state_.foot_names = robot_.foot_names();
  state_.foot_contact.assign(state_.num_feet, false);
  state_.foot_force_world.assign(state_.num_feet, std::vector<double>(3, 0.0));
  if (params_.sensor.any() || params_.link.state_delay_steps > 0) {
    ring_.resize(static_cast<size_t>(std::max(0, params_.link.state_delay_steps)) + 1);
  }
  reset();
  state_.seq = 0;  // the first state
  measure(true);
}

void Simulator::reset() {
  const SrbdParameters p = robot_.srbd_parameters();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() << 0, 0, p.base_height + params_.start_clearance_m;
  reset(base, robot_.nominal_q());
}

void Simulator::reset(const Eigen::Isometry3d& base_pose_world, const Eigen::VectorXd& q) {
  world_.reset(base_pose_world, q);
  ++state_.seq;
  have_command_ = false;
  last_seq_ = -1;
  state_.last_command_seq = -1;
  push_until_s_ = 0;
  push_force_world_.setZero();
  fallen_ = false;
  sat_down_ = false;
  tau_.setZero();
  torque_clamped_ = false;
  update_state();
  measure(true);
}

void Simulator::measure(bool restart) {
  if (ring_.empty()) return;
  const int n = static_cast<int>(ring_.size());
  ring_head_ = (ring_head_ + 1) % n;
  robot_state_t& m = ring_[ring_head_];
  m = state_;  // same sizes after the first: the vectors keep their storage
  const SensorNoise& sn = params_.sensor;
  if (sn.any()) {
    std::normal_distribution<double> normal(0.0, 1.0);
    const auto noise = [&](double std_dev) {
      return std_dev > 0 ? std_dev * normal(sensor_rng_) : 0;
    };
    for (int j = 0; j < n_; ++j) {
      m.q[j] += noise(sn.joint_pos_std_rad);
      m.qd[j] += noise(sn.joint_vel_std_rad_s);
    }
    for (int a = 0; a < 3; ++a) {
      m.base_pos_world[a] += noise(sn.base_pos_std_m);
      m.base_linvel_world[a] += noise(sn.base_vel_std_m_s);
      m.base_angvel_body[a] += noise(sn.base_angvel_std_rad_s);
    }
    if (sn.base_rot_std_rad > 0) {
      const Eigen::Vector3d w(noise(sn.base_rot_std_rad), noise(sn.base_rot_std_rad),
                              noise(sn.base_rot_std_rad));
      const Eigen::Quaterniond q_true(m.base_quat_world[0], m.base_quat_world[1],
                                      m.base_quat_world[2], m.base_quat_world[3]);
      const double angle = w.norm();
      const Eigen::Quaterniond dq = angle > 1e-12
                                        ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle))
                                        : Eigen::Quaterniond::Identity();
      const Eigen::Quaterniond q = (q_true * dq).normalized();  // error in the body frame
      m.base_quat_world[0] = q.w();
      m.base_quat_world[1] = q.x();
      m.base_quat_world[2] = q.y();
      m.base_quat_world[3] = q.z();
    }
  }
  if (restart) {
    // After a reset nothing older exists: every slot holds the new state.
    for (int i = 0; i < n; ++i)
      if (i != ring_head_) ring_[i] = m;
  }
  published_ = (ring_head_ + 1) % n;  // the oldest: state_delay_steps behind the newest
}

int64_t Simulator::sim_clock_us() const {
  return std::llround(world_.time_s() * 1e6);
}

CommandVerdict Simulator::validate(const joint_command_t& c) const {
  const auto sized = [&](const std::vector<double>& v) { return static_cast<int>(v.size()) == n_; };
  if (c.num_joints != n_ || !sized(c.tau_ff) || !sized(c.q_des) || !sized(c.qd_des) ||
      !sized(c.kp) || !sized(c.kd) ||
      (c.mode != joint_command_t::MODE_DAMPING && c.mode != joint_command_t::MODE_IMPEDANCE)) {
    return CommandVerdict::kWrongSize;
  }
  if (!all_finite(c.tau_ff) || !all_finite(c.q_des) || !all_finite(c.qd_des) || !all_finite(c.kp) ||
      !all_finite(c.kd)) {
    return CommandVerdict::kNonFinite;
  }
  if (!all_non_negative(c.kp) || !all_non_negative(c.kd)) return CommandVerdict::kBadGain;
  if (c.seq <= last_seq_) return CommandVerdict::kOutOfOrder;
  if (c.state_seq > state_.seq || state_.seq - c.state_seq > params_.max_state_age) {
    return CommandVerdict::kStale;
  }
  return CommandVerdict::kAccepted;
}

void Simulator::reject(CommandVerdict verdict, const joint_command_t& c) {
  switch (verdict) {
    case CommandVerdict::kWrongSize:
      ++state_.rejected_size;
      break;
    case CommandVerdict::kNonFinite:
      ++state_.rejected_nonfinite;
      break;
    case CommandVerdict::kBadGain:
      ++state_.rejected_gains;
      break;
    case CommandVerdict::kOutOfOrder:
      ++state_.rejected_out_of_order;
      break;
    case CommandVerdict::kStale:
      ++state_.rejected_stale;
      break;
    case CommandVerdict::kAccepted:
    case CommandVerdict::kLost:
      return;
  }
  state_.flags |= robot_state_t::FLAG_CMD_REJECTED;
  state_.reject_text = "command seq " + std::to_string(c.seq) + " (state_seq " +
                       std::to_string(c.state_seq) + ", " + std::to_string(c.num_joints) +
                       " joints): " + to_string(verdict);
}

CommandVerdict Simulator::set_command(const joint_command_t& command) {
  return set_command(command, sim_clock_us());
}

CommandVerdict Simulator::set_command(const joint_command_t& c, int64_t clock_us) {
  if (params_.link.command_loss > 0 &&
      std::uniform_real_distribution<double>(0.0, 1.0)(link_rng_) < params_.link.command_loss) {
    return CommandVerdict::kLost;
  }
  const CommandVerdict verdict = validate(c);
  if (verdict != CommandVerdict::kAccepted) {
    reject(verdict, c);
    return verdict;
  }
  state_.flags &= ~robot_state_t::FLAG_CMD_REJECTED;
  have_command_ = true;
  command_mode_ = c.mode;
  command_clock_us_ = clock_us;
  last_seq_ = c.seq;
  state_.last_command_seq = c.seq;
  copy_into(c.tau_ff, tau_ff_);
  copy_into(c.q_des, q_des_);
  copy_into(c.qd_des, qd_des_);
  copy_into(c.kp, kp_);
  copy_into(c.kd, kd_);
  return verdict;
}

void Simulator::push(const Eigen::Vector3d& force_world, double duration_s) {
  push_force_world_ = force_world;
  push_until_s_ = world_.time_s() + duration_s;
}

void Simulator::push_heading(const Eigen::Vector3d& force_heading, double duration_s) {
  const Eigen::Matrix3d R = world_.base_pose_world().linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  push(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * force_heading, duration_s);
}

void Simulator::compute_torques(int64_t clock_us) {
  const bool tripped =
      !have_command_ || clock_us - command_clock_us_ > std::llround(params_.watchdog_s * 1e6);
  if (tripped) {
    state_.flags |= robot_state_t::FLAG_WATCHDOG;
  } else {
    state_.flags &= ~robot_state_t::FLAG_WATCHDOG;
  }
  if (tripped || command_mode_ == joint_command_t::MODE_DAMPING) {
    tau_ = -params_.damping_kd * qd_;
  } else {
    for (int i = 0; i < n_; ++i) {
      tau_[i] =
          joint_impedance_torque(tau_ff_[i], kp_[i], q_des_[i], q_[i], kd_[i], qd_des_[i], qd_[i]);
    }
  }
  torque_clamped_ = false;
  for (int i = 0; i < n_; ++i) {
    bool clamped = false;
    tau_[i] = clamp_joint_torque(tau_[i], robot_.joints()[i].effort_limit, &clamped);
    torque_clamped_ = torque_clamped_ || clamped;
  }
}

void Simulator::step() {
  step(sim_clock_us());
}

void Simulator::step(int64_t clock_us) {
  compute_torques(clock_us);
  world_.set_joint_torques(tau_);
  const bool pushing = world_.time_s() < push_until_s_ - 1e-12;
  if (pushing) world_.add_base_force_world(push_force_world_);
  world_.step();
  ++state_.seq;
  if (pushing) {
    state_.flags |= robot_state_t::FLAG_PUSHING;
  } else {
    state_.flags &= ~robot_state_t::FLAG_PUSHING;
  }
  update_state();
  measure(false);
}

void Simulator::update_state() {
  world_.joint_positions(q_);
  world_.joint_velocities(qd_);
  state_.utime = sim_clock_us();
  for (int i = 0; i < n_; ++i) {
    state_.q[i] = q_[i];
    state_.qd[i] = qd_[i];
    state_.tau[i] = tau_[i];
  }
  const Eigen::Isometry3d base = world_.base_pose_world();
  const Eigen::Quaterniond quat(base.linear());
  const Eigen::Vector3d v = world_.base_linvel_world();
  const Eigen::Vector3d w = world_.base_angvel_body();
  for (int a = 0; a < 3; ++a) {
    state_.base_pos_world[a] = base.translation()[a];
    state_.base_linvel_world[a] = v[a];
    state_.base_angvel_body[a] = w[a];
  }
  state_.base_quat_world[0] = quat.w();
  state_.base_quat_world[1] = quat.x();
  state_.base_quat_world[2] = quat.y();
  state_.base_quat_world[3] = quat.z();
  for (int f = 0; f < state_.num_feet; ++f) {
    state_.foot_contact[f] = world_.foot_contact(f);
    const Eigen::Vector3d& force = world_.foot_force_world(f);
    for (int a = 0; a < 3; ++a) state_.foot_force_world[f][a] = force[a];
  }
  // Fallen: trunk touched the ground or its z axis tilted beyond the limit (latched to reset).
  const double tilt = std::acos(std::clamp(base.linear()(2, 2), -1.0, 1.0));
  // A trunk that comes down nearly level while the robot is damped (the controller stopped or
  // asked for damping) sat down: not a fall.
  const bool damped = (state_.flags & robot_state_t::FLAG_WATCHDOG) != 0 ||
                      command_mode_ == joint_command_t::MODE_DAMPING;
  if (tilt > params_.fall_tilt_rad) {
    fallen_ = true;
  } else if (world_.trunk_contact()) {
    // Sitting stays sitting through the next stand-up until the trunk leaves the ground.
    if ((sat_down_ || damped) && tilt < 0.5 * params_.fall_tilt_rad && !fallen_) {
      sat_down_ = true;
    } else {
      fallen_ = true;
    }
  } else {
    sat_down_ = false;
  }
  const auto set_flag = [&](int32_t flag, bool on) {
    state_.flags = on ? (state_.flags | flag) : (state_.flags & ~flag);
  };
  set_flag(robot_state_t::FLAG_FALLEN, fallen_);
  set_flag(robot_state_t::FLAG_TORQUE_CLAMPED, torque_clamped_);
  if (!have_command_) state_.flags |= robot_state_t::FLAG_WATCHDOG;
}

}  // namespace evoloco
