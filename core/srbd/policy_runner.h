#pragma once
// Runs a policy network in the SRBD model step by step: builds the network input from the
// state, turns the network outputs into wanted foot forces and steps the model. The evolver's
// episodes and the controller's reference both go through this class.
//
// Input s (10 + 4 n values, layout and constants in core/srbd/policy_io.h): z - z_start, v_world
// (3), Euler XYZ (3), omega_body (3), then per foot the offset of the foot from its nominal point
// in body axes R^T (p_i - p_b) - r_nom_i (3), then per foot the gait phase (phase_i mod T) / T in
// [0, 1). Outputs o (3 per foot, each in (-1, 1)): normal force f_z = F0 (1 + residual o_z) with
// the gravity-compensating baseline F0 = m g T / (n (T - T_swing)); tangential forces
// tangential_ratio * mu * f_z * (o_x, o_y) in the heading frame (body yaw about world z),
// rotated to world. An optional fixed attitude stabiliser (attitude_kp/kd > 0, a choice beyond
// the paper, see docs/evolver.md) adds to every stance foot the tangential force that makes
// the roll/pitch torque tau = -kp (e_z x z_body) - kd omega_world,xy, shared equally
// (f_x = -tau_y / (n_stance h), f_y = tau_x / (n_stance h), h = COM height above the foot),
// a yaw-rate damper (yaw_kd > 0) adds tau_z = -yaw_kd omega_world,z through tangential forces
// tau_z (-r_y, r_x) / sum |r_xy|^2 (r = foot - COM),
// and an optional height stabiliser (height_kp/kd > 0) adds m (-kp (z - z_start) - kd v_z) /
// n_stance to every stance foot's normal force.
// The model then applies its own limits (SrbdModel::project_force).
#include <span>

#include "core/policy/policy.h"
#include "core/srbd/srbd_model.h"

namespace evoloco {

struct ForceMapping {
  double residual = 0.5;           // normal force range F0 (1 +- residual)
  double tangential_ratio = 0.3;   // tangential up to this times mu times normal
  double attitude_kp = 0.0;        // N m / rad, roll/pitch stabiliser (0: off)
  double attitude_kd = 0.0;        // N m s / rad
  bool attitude_vertical = false;  // first by shifting normal force between stance feet
  double yaw_kd = 0.0;             // N m s / rad, yaw-rate damper (0: off)
  double height_kp = 0.0;          // 1/s^2, height stabiliser (0: off)
  double height_kd = 0.0;          // 1/s
};

/// What the policy input, the force mapping and the episode accounting all compute from one
/// state: computed once per state by the episode loop (run_episode) instead of three times, with
/// the same functions, so every number is the same as computing it where it is used.
struct DerivedState {
  Eigen::Vector3d euler;  ///< euler_xyz(R)
  double yaw = 0;         ///< heading_yaw(R)
  double cos_yaw = 1, sin_yaw = 0;
  std::array<Eigen::Vector3d, kMaxFeet> foot_offset_body;  ///< SrbdModel::foot_offset_body
  static DerivedState of(const SrbdModel& model, const SrbdState& s);
};

class PolicyRunner {
 public:
  PolicyRunner(const SrbdModel& model, const ForceMapping& mapping, int num_hidden = 5);

  const SrbdModel& model() const { return model_; }
  const PolicyShape& shape() const { return shape_; }
  const ForceMapping& mapping() const { return mapping_; }
  double baseline_normal_force() const { return f0_; }  // N, per stance foot

  /// Fills input[0 .. shape().num_inputs).
  void inputs(const SrbdState& s, std::span<double> input) const;
  /// Wanted (not yet projected) world forces from network outputs.
  void forces_from_outputs(const SrbdState& s, std::span<const double> outputs,
                           FootForces& wanted) const;
  /// One policy step: inputs -> network -> forces -> model.step. `applied` may be null.
  void step(SrbdState& s, std::span<const float> params, FootForces* applied = nullptr) const;
  /// The same with `derived` = DerivedState::of(model(), s) given (the same numbers).
  void step(SrbdState& s, std::span<const float> params, FootForces* applied,
            const DerivedState& derived) const;
  /// inputs() and forces_from_outputs() from a state's DerivedState (the same numbers).
  void inputs(const SrbdState& s, const DerivedState& d, std::span<double> input) const;
  void forces_from_outputs(const SrbdState& s, const DerivedState& d,
                           std::span<const double> outputs, FootForces& wanted) const;

 private:
  const SrbdModel& model_;
  ForceMapping mapping_;
  PolicyShape shape_;
  double f0_;
};

}  // namespace evoloco
