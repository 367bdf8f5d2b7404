#pragma once
/// @file
/// The joint impedance law of the hardware contract (docs/lcm-interface.md, joint_command_t),
/// written once for the controller (controller/impedance.cpp), the simulator
/// (simulator/simulator.cpp) and the conformance checker (tools/robot_check/robot_checker.cpp):
///
///   tau = tau_ff + kp (q_des - q) + kd (qd_des - qd),  then clamped to [-limit, limit].
///
/// The one rule for the limit: it is a magnitude in N m; a limit of 0 (or below, or NaN) allows
/// no torque at all, and "no limit" is +infinity (kNoTorqueLimit). A robot read by RobotModel
/// always has positive limits (it refuses a joint without one).
#include <algorithm>
#include <cmath>
#include <limits>

namespace evoloco {

/// The limit of a joint that has none.
inline constexpr double kNoTorqueLimit = std::numeric_limits<double>::infinity();

/// The spring-damper law with feed-forward, unclamped (N m).
constexpr double joint_impedance_torque(double tau_ff, double kp, double q_des, double q, double kd,
                                        double qd_des, double qd) {
  return tau_ff + kp * (q_des - q) + kd * (qd_des - qd);
}

/// tau clamped to [-limit, limit] by the rule above; `clamped` (optional) tells whether the
/// clamp changed it.
inline double clamp_joint_torque(double tau, double limit_nm, bool* clamped = nullptr) {
  const double limit = limit_nm > 0 ? limit_nm : 0.0;  // also NaN -> 0
  const double out = std::clamp(tau, -limit, limit);
  if (clamped != nullptr) *clamped = out != tau && !std::isnan(tau);
  return out;
}

}  // namespace evoloco
