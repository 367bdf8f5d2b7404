#include "core/srbd/srbd_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/robot/robot_model.h"

namespace evoloco {

SrbdModelParameters SrbdModelParameters::from_robot(const SrbdParameters& robot,
                                                    const SrbdOptions& options) {
  SrbdModelParameters p;
  p.mass = robot.mass;
  p.inertia_body = robot.inertia_com;
  p.num_feet = static_cast<int>(robot.feet_body.size());
  if (p.num_feet < 1 || p.num_feet > kMaxFeet) {
    throw std::invalid_argument("SRBD: the robot has " + std::to_string(p.num_feet) +
                                " feet; supported are 1.." + std::to_string(kMaxFeet));
  }
  for (int i = 0; i < p.num_feet; ++i) p.nominal_foot_body[i] = robot.feet_body[i] - robot.com_body;
  p.start_height = robot.base_height + robot.com_body.z();
  p.options = options;
  return p;
}

SrbdModel::SrbdModel(const SrbdModelParameters& parameters, const Gait& gait)
    : p_(parameters), gait_(gait) {
  gait_.validate();
  if (gait_.num_feet != p_.num_feet) {
    throw std::invalid_argument("SRBD: gait '" + gait_.name + "' has " +
                                std::to_string(gait_.num_feet) + " phases, the robot " +
                                std::to_string(p_.num_feet) + " feet");
  }
  if (!(p_.mass > 0)) throw std::invalid_argument("SRBD: mass must be > 0");
  if (!(p_.options.dt_s > 0)) throw std::invalid_argument("SRBD: dt must be > 0");
  inertia_inv_ = p_.inertia_body.inverse();
  if (!inertia_inv_.allFinite()) throw std::invalid_argument("SRBD: inertia is singular");
}

SrbdState SrbdModel::initial_state(int phase_shift) const {
  SrbdState s;
  s.p_world = Eigen::Vector3d(0, 0, p_.start_height + p_.options.start_height_offset_m);
  s.num_feet = p_.num_feet;
  for (int i = 0; i < p_.num_feet; ++i) {
    FootState& f = s.feet[i];
    f.position_world = s.p_world + p_.nominal_foot_body[i];
    f.position_world.z() = 0;
    f.next_foothold_world = f.position_world;
    f.phase = gait_.initial_phase[i] + phase_shift;
    f.stance = !gait_.in_swing(f.phase);
  }
  return s;
}

Eigen::Vector3d SrbdModel::project_force(const Eigen::Vector3d& wanted) const {
  const double fn =
      std::clamp(wanted.z(), p_.options.normal_force_min, p_.options.normal_force_max);
  const double ft = p_.options.mu * fn;
  return {std::clamp(wanted.x(), -ft, ft), std::clamp(wanted.y(), -ft, ft), fn};
}

Eigen::Vector3d SrbdModel::foot_offset_body(const SrbdState& s, int foot) const {
  return s.R_world_body.transpose() * (s.feet[foot].position_world - s.p_world) -
         p_.nominal_foot_body[foot];
}

double SrbdModel::box_excess(const Eigen::Vector3d& offset) const {
  const Eigen::Vector3d out =
      (offset.cwiseAbs() - p_.options.box_half_extent).cwiseMax(Eigen::Vector3d::Zero());
  return out.norm();
}

Eigen::Vector3d SrbdModel::foothold(const SrbdState& s, int foot) const {
  const Eigen::Matrix3d& R = s.R_world_body;
  Eigen::Vector3d p = s.p_world + R * (p_.nominal_foot_body[foot] +
                                       p_.options.k_foot_s * (R.transpose() * s.v_world));
  p.z() = 0;  // flat terrain h(x, y) = 0
  return p;
}

Eigen::Vector3d SrbdModel::exert(const SrbdState& s, int i, const Eigen::Vector3d& wanted) const {
  if (p_.options.unload_outside_box && box_excess(foot_offset_body(s, i)) > 0) {
    return Eigen::Vector3d::Zero();
  }
  if (!p_.legs.enabled) return project_force(wanted);
  const LegGeometry& leg = p_.legs.legs[i];
  const Eigen::Matrix3d Rt = s.R_world_body.transpose();
  const Eigen::Vector3d contact = Rt * (s.feet[i].position_world - s.p_world);
  const LegSolution sol = solve_leg_reach(leg, contact + leg.foot_radius * Rt.col(2));
  if (!sol.reachable) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d f = project_force(wanted);
  return f * torque_scale(leg, leg_torques(leg, sol, contact, Rt * f));
}

void SrbdModel::step(SrbdState& s, const FootForces& wanted, FootForces* applied,
                     const Eigen::Vector3d* push_world) const {
  const double m = p_.mass;
  const double dt = p_.options.dt_s;
  Eigen::Vector3d f_total(0, 0, -m * p_.options.gravity);
  if (push_world) f_total += *push_world;
  Eigen::Vector3d tau_world = Eigen::Vector3d::Zero();
  const Eigen::Vector3d lever_origin = s.p_world + s.R_world_body * p_.com_offset_body;
  for (int i = 0; i < p_.num_feet; ++i) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    const FootState& foot = s.feet[i];
    if (foot.stance) f = exert(s, i, wanted[i]);
    if (applied) (*applied)[i] = f;
    f_total += f;
    tau_world += (foot.position_world - lever_origin).cross(f);
  }
  const Eigen::Vector3d& w = s.omega_body;
  const Eigen::Vector3d omega_dot =
      inertia_inv_ * (s.R_world_body.transpose() * tau_world - w.cross(p_.inertia_body * w));
  s.v_world += (f_total / m) * dt;
  s.p_world += s.v_world * dt;
  s.omega_body += omega_dot * dt;
  s.R_world_body = s.R_world_body * so3_exp(s.omega_body * dt);
  ++s.step;

  for (int i = 0; i < p_.num_feet; ++i) {
    FootState& foot = s.feet[i];
    ++foot.phase;
    const int k = foot.phase % gait_.cycle_steps;
    if (k == 0 && gait_.swing_steps > 0) {  // lift-off: plan where this foot lands
      foot.next_foothold_world = foothold(s, i);
      foot.stance = false;
    } else if (k == gait_.swing_steps) {  // touch-down at the planned foothold
      foot.position_world = foot.next_foothold_world;
      foot.stance = true;
    }
  }
}

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  Eigen::Matrix3d K;
  K << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  double a, b;
  if (theta2 < 1e-12) {  // Taylor series: exact to double precision here
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

Eigen::Vector3d euler_xyz(const Eigen::Matrix3d& R) {
  const double b = std::asin(std::clamp(R(0, 2), -1.0, 1.0));
  const double a = std::atan2(-R(1, 2), R(2, 2));
  const double c = std::atan2(-R(0, 1), R(0, 0));
  return {a, b, c};
}

double heading_yaw(const Eigen::Matrix3d& R) {
  return std::atan2(R(1, 0), R(0, 0));
}

bool all_finite(const SrbdState& s) {
  return s.p_world.allFinite() && s.v_world.allFinite() && s.R_world_body.allFinite() &&
         s.omega_body.allFinite();
}

}  // namespace evoloco
