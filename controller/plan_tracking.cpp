#include "controller/plan_tracking.h"

#include <algorithm>
#include <cmath>

namespace evoloco {

namespace {
double smooth_step(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 - 15 * x + 6 * x * x);
}
}  // namespace

PlanTrackingParams PlanTrackingParams::for_gait(const std::string& gait) const {
  PlanTrackingParams p = *this;
  const bool jump = gait == "jump";
  if (swing_frame_by_gait) p.swing_from_measured = jump ? SwingFrame::full : SwingFrame::none;
  if (jump && jump_kd_orientation_per_s >= 0) {
    p.kd_orientation_per_s = jump_kd_orientation_per_s;
    p.kd_tilt_per_s = -1;
  }
  if (jump && jump_ki_height_per_s3 >= 0) p.ki_height_per_s3 = jump_ki_height_per_s3;
  return p;
}

PlanTracker::PlanTracker(const PlanTrackingParams& params, double mass_kg,
                         const Eigen::Matrix3d& inertia_com_body, const Eigen::Vector3d& com_body,
                         int num_feet)
    : params_(params),
      mass_kg_(mass_kg),
      inertia_com_body_(inertia_com_body),
      com_body_(com_body),
      num_feet_(std::min(num_feet, kMaxWbikLegs)) {
  reset(0);
}

void PlanTracker::reset(double t_s) {
  for (auto* a : {&force_, &target_, &offset_, &touchdown_offset_, &liftoff_offset_})
    a->fill(Eigen::Vector3d::Zero());
  loaded_.fill(false);
  was_stance_.fill(true);  // a walk starts from a stand: every plan stance foot just landed
  touchdown_t_.fill(t_s);
  error_ = {};
  const double bound = params_.max_extra_mass_fraction * mass_kg_;
  extra_mass_kg_ = std::clamp(params_.extra_mass_kg, -bound, bound);
  height_integral_m_s_ = 0;
  last_t_s_ = t_s;
}

void PlanTracker::update(double t_s, const ReferenceSample& plan, const MeasuredBase& m,
                         const std::array<bool, kMaxWbikLegs>& contact,
                         const std::array<double, kMaxWbikLegs>& swing_progress) {
  const PlanTrackingParams& p = params_;
  // The measured and planned COM state (world).
  const Eigen::Matrix3d& R_m = m.rot_world;
  const Eigen::Matrix3d& R_p = plan.base_rot_world;
  const Eigen::Vector3d omega_m = R_m * m.angvel_body;
  const Eigen::Vector3d com_offset_m = R_m * com_body_;
  const Eigen::Vector3d com_m = m.pos_world + com_offset_m;
  const Eigen::Vector3d vcom_m = m.linvel_world + omega_m.cross(com_offset_m);
  const Eigen::Vector3d& omega_p = plan.base_angvel_world;
  const Eigen::Vector3d vcom_p = plan.base_linvel_world + omega_p.cross(R_p * com_body_);
  error_.com_pos = plan.com_pos_world - com_m;
  error_.com_vel = vcom_p - vcom_m;
  error_.rotation = R_m * rotation_log(R_m.transpose() * R_p);
  error_.angvel = omega_p - omega_m;

  // Extra mass: adapted from the vertical error while the plan's forces act on the robot.
  double plan_normal_n = 0;
  for (int i = 0; i < num_feet_; ++i) {
    loaded_[i] = plan.stance[i] && contact[i];
    if (loaded_[i]) plan_normal_n += std::max(0.0, plan.foot_force_world[i].z());
  }
  const double dt_s = std::clamp(t_s - last_t_s_, 0.0, 0.1);
  last_t_s_ = t_s;
  if (p.mass_estimate_rate_per_m > 0 && plan_normal_n > 0) {
    constexpr double kGravity = 9.81;
    const double s = error_.com_vel.z() + p.mass_estimate_lambda_per_s * error_.com_pos.z();
    const double bound = p.max_extra_mass_fraction * mass_kg_;
    extra_mass_kg_ = std::clamp(
        extra_mass_kg_ + dt_s * p.mass_estimate_rate_per_m * s * plan_normal_n / kGravity, -bound,
        bound);
  }
  const double mass_scale = (mass_kg_ + extra_mass_kg_) / mass_kg_;
  if (p.ki_height_per_s3 > 0 && plan_normal_n > 0) {
    const double bound = p.max_integral_accel_m_s2 / p.ki_height_per_s3;  // m s
    height_integral_m_s_ =
        std::clamp(height_integral_m_s_ + dt_s * error_.com_pos.z(), -bound, bound);
  }

  // Corrective wrench about the measured COM, distributed over the loaded feet.
  asked_force_ =
      mass_kg_ * (p.kp_position_per_s2 * error_.com_pos + p.kd_position_per_s * error_.com_vel);
  asked_force_.z() *= p.vertical_gain_scale;
  asked_force_.z() += mass_kg_ * p.ki_height_per_s3 * height_integral_m_s_;
  if (extra_mass_kg_ != 0) asked_force_ *= mass_scale;
  const double kd_tilt = p.kd_tilt_per_s >= 0 ? p.kd_tilt_per_s : p.kd_orientation_per_s;
  const Eigen::Vector3d damping(kd_tilt * error_.angvel.x(), kd_tilt * error_.angvel.y(),
                                p.kd_orientation_per_s * error_.angvel.z());
  asked_moment_ = R_m * inertia_com_body_ * R_m.transpose() *
                  (p.kp_orientation_per_s2 * error_.rotation + damping);
  std::array<Eigen::Vector3d, kMaxWbikLegs> lever;
  lever.fill(Eigen::Vector3d::Zero());
  for (int i = 0; i < num_feet_; ++i) {
    force_[i] = plan.foot_force_world[i];
    if (extra_mass_kg_ != 0) force_[i] *= mass_scale;
    lever[i] = m.foot_pos_world[i] - com_m;
  }
  wrench_ = distribute_wrench(asked_force_, asked_moment_, lever, loaded_, num_feet_,
                              p.distribution, force_);

  // Foot targets: plan + offset, the offset continuous through lift-off and touch-down.
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  shift.head<2>() = p.foothold_velocity_gain_s * (-error_.com_vel.head<2>()) +
                    p.foothold_position_gain * (-error_.com_pos.head<2>());
  if (shift.norm() > p.max_foothold_shift_m) shift *= p.max_foothold_shift_m / shift.norm();
  // World point -> where the IK (from the plan's trunk) must put the foot so that, on the
  // measured trunk, it is there.
  using SwingFrame = PlanTrackingParams::SwingFrame;
  Eigen::Matrix3d R_pm = Eigen::Matrix3d::Identity();
  if (p.swing_from_measured == SwingFrame::full) R_pm = R_p * R_m.transpose();
  if (p.swing_from_measured == SwingFrame::yaw) {
    const double dyaw = std::atan2(R_p(1, 0), R_p(0, 0)) - std::atan2(R_m(1, 0), R_m(0, 0));
    R_pm = Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  const bool from_measured_base =
      p.stance_targets == PlanTrackingParams::StanceTargets::measured_base;
  for (int i = 0; i < num_feet_; ++i) {
    const Eigen::Vector3d& foot = plan.foot_pos_world[i];
    if (!plan.stance[i]) {
      Eigen::Vector3d correction = shift;
      if (p.swing_from_measured != SwingFrame::none && !from_measured_base) {
        correction += p.swing_from_measured_gain *
                      (R_pm * (foot + shift - m.pos_world) + plan.base_pos_world - foot - shift);
      }
      const double b = smooth_step(swing_progress[i]);
      offset_[i] = (1 - b) * liftoff_offset_[i] + b * correction;
      was_stance_[i] = false;
    } else {
      if (!was_stance_[i]) {
        touchdown_offset_[i] = offset_[i];
        touchdown_t_[i] = t_s;
        was_stance_[i] = true;
      }
      Eigen::Vector3d goal = Eigen::Vector3d::Zero();
      if (p.stance_targets != PlanTrackingParams::StanceTargets::plan) {
        goal = Eigen::Vector3d(m.foot_pos_world[i].x(), m.foot_pos_world[i].y(), 0) - foot;
      }
      const double b =
          p.stance_blend_s > 0 ? smooth_step((t_s - touchdown_t_[i]) / p.stance_blend_s) : 1.0;
      offset_[i] = (1 - b) * touchdown_offset_[i] + b * goal;
      liftoff_offset_[i] = offset_[i];
    }
    target_[i] = foot + offset_[i];
  }
}

}  // namespace evoloco
