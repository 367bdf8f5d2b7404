#include "core/srbd/policy_runner.h"

#include "core/srbd/policy_io.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace evoloco {

PolicyRunner::PolicyRunner(const SrbdModel& model, const ForceMapping& mapping, int num_hidden)
    : model_(model),
      mapping_(mapping),
      shape_(PolicyShape::for_feet(model.num_feet(), num_hidden)) {
  if (num_hidden < 1 || num_hidden > kMaxPolicyHidden) {
    throw std::invalid_argument("policy: hidden neurons must be within [1, " +
                                std::to_string(kMaxPolicyHidden) + "]");
  }
  const auto& p = model.parameters();
  const Gait& g = model.gait();
  f0_ = p.mass * p.options.gravity / (p.num_feet * g.stance_fraction());
}

DerivedState DerivedState::of(const SrbdModel& model, const SrbdState& s) {
  DerivedState d;
  d.euler = euler_xyz(s.R_world_body);
  d.yaw = heading_yaw(s.R_world_body);
  d.cos_yaw = std::cos(d.yaw);
  d.sin_yaw = std::sin(d.yaw);
  for (int i = 0; i < model.num_feet(); ++i) d.foot_offset_body[i] = model.foot_offset_body(s, i);
  return d;
}

void PolicyRunner::inputs(const SrbdState& s, std::span<double> in) const {
  DerivedState d;  // the part inputs() reads
  d.euler = euler_xyz(s.R_world_body);
  for (int i = 0; i < model_.num_feet(); ++i) d.foot_offset_body[i] = model_.foot_offset_body(s, i);
  inputs(s, d, in);
}

void PolicyRunner::inputs(const SrbdState& s, const DerivedState& d, std::span<double> in) const {
  const int n = model_.num_feet();
  const Eigen::Vector3d& e = d.euler;
  in[kPolicyInputHeight] = s.p_world.z() - model_.parameters().start_height;
  for (int k = 0; k < 3; ++k) {
    in[kPolicyInputVelocity + k] = s.v_world[k];
    in[kPolicyInputEuler + k] = e[k];
    in[kPolicyInputOmega + k] = s.omega_body[k];
  }
  const int T = model_.gait().cycle_steps;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& r = d.foot_offset_body[i];
    for (int k = 0; k < 3; ++k) in[policy_input_foot_offset(i) + k] = r[k];
    in[policy_input_phase(n, i)] = static_cast<double>(s.feet[i].phase % T) / T;
  }
}

void PolicyRunner::forces_from_outputs(const SrbdState& s, std::span<const double> out,
                                       FootForces& wanted) const {
  DerivedState d;  // the part forces_from_outputs() reads
  d.yaw = heading_yaw(s.R_world_body);
  d.cos_yaw = std::cos(d.yaw);
  d.sin_yaw = std::sin(d.yaw);
  forces_from_outputs(s, d, out, wanted);
}

void PolicyRunner::forces_from_outputs(const SrbdState& s, const DerivedState& d,
                                       std::span<const double> out, FootForces& wanted) const {
  const double c = d.cos_yaw, sn = d.sin_yaw;
  const double ft_scale = mapping_.tangential_ratio * model_.parameters().options.mu;
  Eigen::Vector2d tau_xy = Eigen::Vector2d::Zero();  // N m, world, wanted roll/pitch torque
  int n_stance = 0;
  for (int i = 0; i < model_.num_feet(); ++i) n_stance += s.feet[i].stance ? 1 : 0;
  if ((mapping_.attitude_kp > 0 || mapping_.attitude_kd > 0) && n_stance > 0) {
    const Eigen::Vector3d z_body = s.R_world_body.col(2);
    const Eigen::Vector3d tilt = Eigen::Vector3d::UnitZ().cross(z_body);  // ~ (roll, pitch, 0)
    const Eigen::Vector3d omega_world = s.R_world_body * s.omega_body;
    tau_xy = -mapping_.attitude_kp * tilt.head<2>() - mapping_.attitude_kd * omega_world.head<2>();
  }
  // Vertical share: shift load between stance feet (sum zero) for as much of tau_xy as they can
  // give, regularised least squares; the rest goes through tangential forces below.
  std::array<double, kMaxFeet> dfz_att{};
  if (mapping_.attitude_vertical && n_stance > 0 && !tau_xy.isZero()) {
    Eigen::Matrix<double, 3, kMaxFeet> A = Eigen::Matrix<double, 3, kMaxFeet>::Zero();
    for (int i = 0; i < model_.num_feet(); ++i) {
      if (!s.feet[i].stance) continue;
      const Eigen::Vector3d r = s.feet[i].position_world - s.p_world;
      A.col(i) << r.y(), -r.x(), 1.0;  // torque (r_y f, -r_x f) and the sum of the forces
    }
    const Eigen::Matrix3d AAt =
        A * A.transpose() + kAttitudeVerticalRegularisation * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d b(tau_xy.x(), tau_xy.y(), 0.0);
    const Eigen::Matrix<double, kMaxFeet, 1> df = A.transpose() * AAt.ldlt().solve(b);
    Eigen::Vector2d given = Eigen::Vector2d::Zero();
    for (int i = 0; i < model_.num_feet(); ++i) {
      dfz_att[i] = df[i];
      given += df[i] * A.col(i).head<2>();
    }
    tau_xy -= given;
  }
  double tau_z = 0, r2_sum = 0;  // yaw-rate damper
  if (mapping_.yaw_kd > 0 && n_stance > 0) {
    tau_z = -mapping_.yaw_kd * (s.R_world_body * s.omega_body).z();
    for (int i = 0; i < model_.num_feet(); ++i) {
      if (s.feet[i].stance)
        r2_sum += (s.feet[i].position_world - s.p_world).head<2>().squaredNorm();
    }
  }
  double dfz = 0;  // N per stance foot, height stabiliser
  if (n_stance > 0) {
    const auto& p = model_.parameters();
    dfz = p.mass *
          (-mapping_.height_kp * (s.p_world.z() - p.start_height) -
           mapping_.height_kd * s.v_world.z()) /
          n_stance;
  }
  for (int i = 0; i < model_.num_feet(); ++i) {
    const double fz = f0_ * (1.0 + mapping_.residual * out[policy_output(i, 2)]);
    const double fx_h = ft_scale * fz * out[policy_output(i, 0)];
    const double fy_h = ft_scale * fz * out[policy_output(i, 1)];
    wanted[i] = Eigen::Vector3d(c * fx_h - sn * fy_h, sn * fx_h + c * fy_h, fz);
    if (n_stance > 0 && s.feet[i].stance) {
      // A tangential force f at a foot h below the COM gives the torque (h f_y, -h f_x).
      const double h = std::max(kAttitudeMinLever_m, s.p_world.z() - s.feet[i].position_world.z());
      wanted[i].x() += -tau_xy.y() / (n_stance * h);
      wanted[i].y() += tau_xy.x() / (n_stance * h);
      wanted[i].z() += dfz + dfz_att[i];
      if (r2_sum > kYawDamperMinLever2_m2) {
        const Eigen::Vector3d r = s.feet[i].position_world - s.p_world;
        wanted[i].x() += -tau_z * r.y() / r2_sum;
        wanted[i].y() += tau_z * r.x() / r2_sum;
      }
    }
  }
}

void PolicyRunner::step(SrbdState& s, std::span<const float> params, FootForces* applied) const {
  step(s, params, applied, DerivedState::of(model_, s));
}

void PolicyRunner::step(SrbdState& s, std::span<const float> params, FootForces* applied,
                        const DerivedState& d) const {
  std::array<double, kMaxPolicyInputs> in;
  std::array<double, kMaxPolicyOutputs> out;
  inputs(s, d, in);
  policy_forward(shape_, params, std::span<const double>(in.data(), shape_.num_inputs),
                 std::span<double>(out.data(), shape_.num_outputs));
  FootForces wanted;
  forces_from_outputs(s, d, out, wanted);
  model_.step(s, wanted, applied);
}

}  // namespace evoloco
