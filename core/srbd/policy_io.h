#pragma once
/// @file
/// The SRBD/policy contract in one place: the layout of the network's inputs and outputs and the
/// fixed constants of the force mapping. The scalar runner (core/srbd/policy_runner.cpp), the
/// batched SIMD kernel (evolver/batched_evaluator.cpp) and the controller (controller/) read
/// these names, so a change here changes all of them (docs/evolver.md, "Policy inputs and
/// outputs").
///
/// Inputs (policy_num_inputs(n) = 10 + 4 n values, all double):
///   [0]                      z - z_start (m)
///   [1, 4)                   v_world (m/s)
///   [4, 7)                   Euler XYZ of R_world_body (rad)
///   [7, 10)                  omega_body (rad/s)
///   [10 + 3 i, 13 + 3 i)     foot i's offset from its nominal point, body axes (m)
///   [10 + 3 n + i]           foot i's gait phase (phase_i mod T) / T in [0, 1)
/// The first policy_num_measured_inputs(n) = 10 + 3 n inputs are measured from the state (the
/// ones [robust] noise and delay act on); the phases are the controller's own clock.
/// Outputs (policy_num_outputs(n) = 3 n values, foot-major): (o_x, o_y, o_z) of foot i at
/// [3 i, 3 i + 3).
#include "core/robot/gravity.h"  // kStandardGravity, the model's default gravity

namespace evoloco {

// --- Input and output layout.
inline constexpr int kPolicyInputHeight = 0;       ///< z - z_start
inline constexpr int kPolicyInputVelocity = 1;     ///< v_world, 3 values
inline constexpr int kPolicyInputEuler = 4;        ///< Euler XYZ, 3 values
inline constexpr int kPolicyInputOmega = 7;        ///< omega_body, 3 values
inline constexpr int kPolicyInputFootOffset = 10;  ///< first foot offset; foot i at 10 + 3 i
inline constexpr int kPolicyBodyInputs = 10;       ///< inputs before the per-foot ones
inline constexpr int kPolicyInputsPerFoot = 4;     ///< 3 offset values and 1 phase
inline constexpr int kPolicyOutputsPerFoot = 3;    ///< (o_x, o_y, o_z)

/// Number of network inputs for n feet: 10 + 4 n.
constexpr int policy_num_inputs(int num_feet) {
  return kPolicyBodyInputs + kPolicyInputsPerFoot * num_feet;
}
/// Number of network outputs for n feet: 3 n.
constexpr int policy_num_outputs(int num_feet) {
  return kPolicyOutputsPerFoot * num_feet;
}
/// Inputs measured from the state (all but the phases): 10 + 3 n.
constexpr int policy_num_measured_inputs(int num_feet) {
  return kPolicyBodyInputs + 3 * num_feet;
}
/// Index of the first offset component of foot i.
constexpr int policy_input_foot_offset(int foot) {
  return kPolicyInputFootOffset + 3 * foot;
}
/// Index of foot i's phase input among n feet.
constexpr int policy_input_phase(int num_feet, int foot) {
  return policy_num_measured_inputs(num_feet) + foot;
}
/// Index of output component k (0: x, 1: y, 2: z) of foot i.
constexpr int policy_output(int foot, int k) {
  return kPolicyOutputsPerFoot * foot + k;
}

// --- Fixed constants of the force mapping (PolicyRunner::forces_from_outputs).
/// Tikhonov term of the vertical attitude share: df = A^T (A A^T + this I)^-1 b.
inline constexpr double kAttitudeVerticalRegularisation = 0.01;
/// m, lower bound of the lever h (COM height above a stance foot) of the tangential attitude
/// share f = tau / (n_stance h).
inline constexpr double kAttitudeMinLever_m = 0.1;
/// m^2, the yaw damper acts only when the stance feet's sum of |r_xy|^2 exceeds this.
inline constexpr double kYawDamperMinLever2_m2 = 1e-6;

}  // namespace evoloco
