#include "core/srbd/policy_runner.h"

#include <cmath>
#include <stdexcept>

namespace evoloco {

PolicyRunner::PolicyRunner(const SrbdModel& model, const ForceMapping& mapping, int num_hidden)
    : model_(model), mapping_(mapping), shape_(PolicyShape::for_feet(model.num_feet(), num_hidden)) {
  if (num_hidden < 1 || num_hidden > kMaxPolicyHidden) {
    throw std::invalid_argument("policy: hidden neurons must be within [1, " +
                                std::to_string(kMaxPolicyHidden) + "]");
  }
  const auto& p = model.parameters();
  const Gait& g = model.gait();
  f0_ = p.mass * p.options.gravity / (p.num_feet * g.stance_fraction());
}

void PolicyRunner::inputs(const SrbdState& s, std::span<double> in) const {
  const int n = model_.num_feet();
  const Eigen::Vector3d e = euler_xyz(s.R_world_body);
  in[0] = s.p_world.z() - model_.parameters().start_height;
  for (int k = 0; k < 3; ++k) {
    in[1 + k] = s.v_world[k];
    in[4 + k] = e[k];
    in[7 + k] = s.omega_body[k];
  }
  const int T = model_.gait().cycle_steps;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = model_.foot_offset_body(s, i);
    for (int k = 0; k < 3; ++k) in[10 + 3 * i + k] = r[k];
    in[10 + 3 * n + i] = static_cast<double>(s.feet[i].phase % T) / T;
  }
}

void PolicyRunner::forces_from_outputs(const SrbdState& s, std::span<const double> out,
                                       FootForces& wanted) const {
  const double yaw = heading_yaw(s.R_world_body);
  const double c = std::cos(yaw), sn = std::sin(yaw);
  const double ft_scale = mapping_.tangential_ratio * model_.parameters().options.mu;
  for (int i = 0; i < model_.num_feet(); ++i) {
    const double fz = f0_ * (1.0 + mapping_.residual * out[3 * i + 2]);
    const double fx_h = ft_scale * fz * out[3 * i + 0];
    const double fy_h = ft_scale * fz * out[3 * i + 1];
    wanted[i] = Eigen::Vector3d(c * fx_h - sn * fy_h, sn * fx_h + c * fy_h, fz);
  }
}

void PolicyRunner::step(SrbdState& s, std::span<const float> params, FootForces* applied) const {
  std::array<double, kMaxPolicyInputs> in;
  std::array<double, kMaxPolicyOutputs> out;
  inputs(s, in);
  policy_forward(shape_, params, std::span<const double>(in.data(), shape_.num_inputs),
                 std::span<double>(out.data(), shape_.num_outputs));
  FootForces wanted;
  forces_from_outputs(s, out, wanted);
  model_.step(s, wanted, applied);
}

}  // namespace evoloco
