#include "controller/srbd_reference.h"

#include <algorithm>
#include <cmath>

#include "core/srbd/descriptor.h"

namespace evoloco {

namespace {
Eigen::Matrix3d rz(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}
}  // namespace

SrbdReference::SrbdReference(const PolicyRunner& runner, const Eigen::Vector3d& com_body,
                             double clearance_m)
    : runner_(runner), com_body_(com_body), clearance_m_(clearance_m) {}

Eigen::Vector3d SrbdReference::to_world(const Eigen::Vector3d& p_srbd) const {
  return anchor_R_ * p_srbd + anchor_p_;
}
Eigen::Matrix3d SrbdReference::to_world(const Eigen::Matrix3d& R_srbd) const {
  return anchor_R_ * R_srbd;
}

void SrbdReference::start(std::span<const float> params, double anchor_x, double anchor_y,
                          double anchor_yaw, double closed_loop_gain,
                          const ClosedLoopChannels& feedback) {
  start_from(params, runner_.model().initial_state(), anchor_x, anchor_y, anchor_yaw,
             closed_loop_gain, feedback);
}

void SrbdReference::start_from(std::span<const float> params, const SrbdState& initial,
                               double anchor_x, double anchor_y, double anchor_yaw,
                               double closed_loop_gain, const ClosedLoopChannels& feedback) {
  params_.assign(params.begin(), params.end());
  anchor_R_ = rz(anchor_yaw);
  anchor_p_ = Eigen::Vector3d(anchor_x, anchor_y, 0);
  closed_loop_gain_ = std::clamp(closed_loop_gain, 0.0, 1.0);
  feedback_ = feedback;
  running_ = true;
  valid_ = true;
  t_s_ = 0;
  k_ = 0;
  const SrbdModel& model = runner_.model();
  const Gait& gait = model.gait();
  const double dt = model.parameters().options.dt_s;
  next_ = initial;
  for (int i = 0; i < next_.num_feet; ++i) {
    const FootState& f = next_.feet[i];
    if (!f.stance) {
      liftoff_t_[i] = -(f.phase % gait.cycle_steps) * dt;
      swing_[i] =
          SwingSpline(f.position_world, f.next_foothold_world, gait.swing_steps * dt, clearance_m_);
    }
  }
  k_ = -1;  // srbd_step makes prev_ the initial state (index 0) and computes index 1
  srbd_step(nullptr);
  fill_sample();
}

void SrbdReference::srbd_step(const MeasuredBase* measured) {
  const SrbdModel& model = runner_.model();
  const double dt = model.parameters().options.dt_s;
  prev_ = next_;
  ++k_;
  if (measured && k_ > 0) record_difference(*measured);
  if (closed_loop_gain_ > 0 && measured && k_ > 0) resynchronise(*measured);
  if (!valid_) return;  // hold the last valid state
  next_ = prev_;
  runner_.step(next_, params_, &forces_);
  if (!all_finite(next_)) {
    valid_ = false;
    next_ = prev_;
    return;
  }
  const Gait& gait = model.gait();
  for (int i = 0; i < next_.num_feet; ++i) {
    const FootState& f = next_.feet[i];
    if (!f.stance && prev_.feet[i].stance) {  // lift-off at index k_ + 1
      liftoff_t_[i] = (k_ + 1) * dt;
      swing_[i] =
          SwingSpline(f.position_world, f.next_foothold_world, gait.swing_steps * dt, clearance_m_);
    }
  }
}

void SrbdReference::record_difference(const MeasuredBase& measured) {
  const Eigen::Matrix3d R_meas = anchor_R_.transpose() * measured.rot_world;
  const Eigen::Vector3d com_offset_world = measured.rot_world * com_body_;
  const Eigen::Vector3d omega_world = measured.rot_world * measured.angvel_body;
  ResyncDifference& d = difference_;
  d.t_s = k_ * runner_.model().parameters().options.dt_s;
  d.com_pos =
      anchor_R_.transpose() * (measured.pos_world + com_offset_world - anchor_p_) - prev_.p_world;
  d.com_vel =
      anchor_R_.transpose() * (measured.linvel_world + omega_world.cross(com_offset_world)) -
      prev_.v_world;
  d.rotation = so3_log(prev_.R_world_body.transpose() * R_meas);
  d.angvel = anchor_R_.transpose() * omega_world - prev_.R_world_body * prev_.omega_body;
  d.stance_foot_xy_max = d.stance_foot_z_max = 0;
  for (int i = 0; i < prev_.num_feet; ++i) {
    if (!prev_.feet[i].stance) continue;
    const Eigen::Vector3d foot = anchor_R_.transpose() * (measured.foot_pos_world[i] - anchor_p_);
    d.stance_foot_xy_max =
        std::max(d.stance_foot_xy_max, (foot - prev_.feet[i].position_world).head<2>().norm());
    d.stance_foot_z_max = std::max(d.stance_foot_z_max, std::abs(foot.z()));
  }
}

void SrbdReference::resynchronise(const MeasuredBase& measured) {
  // The measured robot in the SRBD's frame: COM = trunk + R com_body.
  const Eigen::Matrix3d R_meas = anchor_R_.transpose() * measured.rot_world;
  const Eigen::Vector3d com_offset_world = measured.rot_world * com_body_;
  const Eigen::Vector3d omega_world = measured.rot_world * measured.angvel_body;
  const Eigen::Vector3d p_meas =
      anchor_R_.transpose() * (measured.pos_world + com_offset_world - anchor_p_);
  const Eigen::Vector3d v_meas =
      anchor_R_.transpose() * (measured.linvel_world + omega_world.cross(com_offset_world));
  const Eigen::Vector3d omega_meas = anchor_R_.transpose() * omega_world;  // SRBD frame
  const double g = closed_loop_gain_;
  const ClosedLoopChannels& ch = feedback_;
  const auto mix = [g](double& x, double target, bool on) {
    if (on) x += g * (target - x);
  };
  for (int a = 0; a < 2; ++a) {
    mix(prev_.p_world[a], p_meas[a], ch.position);
    mix(prev_.v_world[a], v_meas[a], ch.velocity);
  }
  mix(prev_.p_world.z(), p_meas.z(), ch.height);
  mix(prev_.v_world.z(), v_meas.z(), ch.height);
  // Orientation: the target keeps the SRBD's yaw or its roll/pitch where they are not fed back,
  // and the state moves a fraction g along the geodesic towards it.
  const double yaw_meas = heading_yaw(R_meas);
  const double yaw_srbd = heading_yaw(prev_.R_world_body);
  const Eigen::Matrix3d tilt_meas = rz(yaw_meas).transpose() * R_meas;  // roll/pitch part
  const Eigen::Matrix3d tilt_srbd = rz(yaw_srbd).transpose() * prev_.R_world_body;
  const Eigen::Matrix3d R_target =
      rz(ch.yaw ? yaw_meas : yaw_srbd) * (ch.attitude ? tilt_meas : tilt_srbd);
  const Eigen::Matrix3d R_old = prev_.R_world_body;
  prev_.R_world_body = R_old * so3_exp(g * so3_log(R_old.transpose() * R_target));
  Eigen::Vector3d omega_srbd = R_old * prev_.omega_body;  // world (SRBD frame)
  if (ch.angular_velocity) {
    omega_srbd += g * (omega_meas - omega_srbd);
  } else {
    mix(omega_srbd.z(), omega_meas.z(), ch.yaw_rate);
  }
  prev_.omega_body = prev_.R_world_body.transpose() * omega_srbd;
  if (ch.feet) {
    for (int i = 0; i < prev_.num_feet; ++i) {
      FootState& f = prev_.feet[i];
      if (!f.stance) continue;
      const Eigen::Vector3d foot = anchor_R_.transpose() * (measured.foot_pos_world[i] - anchor_p_);
      f.position_world.x() += g * (foot.x() - f.position_world.x());
      f.position_world.y() += g * (foot.y() - f.position_world.y());
    }
  }
}

const ReferenceSample& SrbdReference::advance(double dt_s, const MeasuredBase* measured) {
  if (!running_) return sample_;
  t_s_ += dt_s;
  const double dt = runner_.model().parameters().options.dt_s;
  while (t_s_ >= (k_ + 1) * dt - 1e-9) srbd_step(measured);
  fill_sample();
  return sample_;
}

void SrbdReference::fill_sample() {
  const double dt = runner_.model().parameters().options.dt_s;
  const double alpha = std::clamp((t_s_ - k_ * dt) / dt, 0.0, 1.0);
  ReferenceSample& out = sample_;
  out.t_s = t_s_;
  const Eigen::Vector3d com = (1 - alpha) * prev_.p_world + alpha * next_.p_world;
  const Eigen::Matrix3d R =
      prev_.R_world_body *
      so3_exp(alpha * so3_log(prev_.R_world_body.transpose() * next_.R_world_body));
  const Eigen::Matrix3d R_world = to_world(R);
  const Eigen::Vector3d omega_world = R_world * next_.omega_body;
  const Eigen::Vector3d com_offset_world = R_world * com_body_;
  out.com_pos_world = to_world(com);
  out.base_rot_world = R_world;
  out.base_pos_world = out.com_pos_world - com_offset_world;
  out.base_angvel_world = omega_world;
  out.base_linvel_world = anchor_R_ * next_.v_world - omega_world.cross(com_offset_world);
  out.num_feet = prev_.num_feet;
  for (int i = 0; i < prev_.num_feet; ++i) {
    const FootState& f = prev_.feet[i];
    out.stance[i] = f.stance;
    out.phase[i] = f.phase;
    out.foot_force_world[i] = anchor_R_ * forces_[i];
    if (f.stance) {
      out.foot_pos_world[i] = to_world(f.position_world);
      out.foot_vel_world[i].setZero();
    } else {
      const SwingSample s = swing_[i].sample(t_s_ - liftoff_t_[i]);
      out.foot_pos_world[i] = to_world(s.pos_world);
      out.foot_vel_world[i] = anchor_R_ * s.vel_world;
    }
  }
}

}  // namespace evoloco
