#pragma once
// A deterministic command law for verify that needs no controller: a joint PD towards a fixed
// posture with the whole torque in tau_ff (kp = kd = 0 in the message),
// answering state seq k with command seq k. Tests and the logger's test publisher use it to
// make logs whose commands verify can reproduce.
#include <evoloco/joint_command_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <vector>

namespace evoloco {

struct PdHoldParams {
  std::vector<double> q_hold;  ///< rad, per joint; the robot's nominal stance
  double kp = 80.0;            ///< N m/rad
  double kd = 2.0;             ///< N m s/rad
};

/// tau_ff = kp (q_hold - q) - kd qd, q_des = q_hold, qd_des = 0. Joints beyond q_hold's size
/// hold 0.
joint_command_t pd_hold_command(const robot_state_t& state, const PdHoldParams& params);

}  // namespace evoloco
