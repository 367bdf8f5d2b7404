#pragma once
// The real leg in the SRBD (config key model.legs = urdf): each leg as the URDF's HAA-HFE-KFE
// chain, with an analytic inverse kinematics, its joint limits and its joint torque limits.
// A stance foot pushes only while its leg reaches it within the joint limits, and its force is
// scaled down so that the quasi-static joint torques J^T f stay within the effort limits at
// that leg's configuration (docs/evolver.md, "Legs"). Both evaluators use these numbers; the
// batched kernel runs the same formulas in float.
//
// Geometry (all legs of ANYmal): HAA rotates about the trunk's x axis through `hip`; HFE about
// the y axis of the rotated hip frame, at `hfe` from HAA; KFE about the same y axis, at `thigh`
// from HFE; the foot (sphere centre) at `shank` from KFE. The leg moves in a plane at the
// constant lateral offset `lateral` = hfe.y + thigh.y + shank.y from the HAA axis. The loader
// checks these assumptions and compares the model's kinematics with KDL's.
#include <Eigen/Dense>

#include <array>

#include "core/srbd/gait.h"

namespace evoloco {

class RobotModel;

struct LegGeometry {
  Eigen::Vector3d hip = Eigen::Vector3d::Zero();    // m, HAA origin rel. the whole-body COM, body
  Eigen::Vector3d hfe = Eigen::Vector3d::Zero();    // m, HFE origin in the HAA frame
  Eigen::Vector3d thigh = Eigen::Vector3d::Zero();  // m, KFE origin in the HFE frame
  Eigen::Vector3d shank = Eigen::Vector3d::Zero();  // m, foot centre in the KFE frame
  double foot_radius = 0;                           // m, contact point = centre - radius z_world
  std::array<double, 3> q_lower{}, q_upper{};       // rad, HAA HFE KFE
  std::array<double, 3> torque_max{};               // N m, URDF effort limits
  double knee_sign = 1;  // the knee branch of the nominal stance (+1 or -1)
  /// Derived by finish(): lateral offset and the law-of-cosines constants of the knee.
  double lateral = 0;
  double knee_a = 0, knee_b = 0, knee_c = 0, thigh2 = 0, shank2 = 0;
  /// Derived by finish(): each joint's limits as directions (cos, sin), for the limit test
  /// without atan2 (solve_leg_reach); arc_ok: lower < upper, within (-pi, pi), under pi wide.
  std::array<double, 3> lower_c{}, lower_s{}, upper_c{}, upper_s{};
  std::array<bool, 3> arc_ok{};
  void finish();
};

struct LegLimits {
  bool enabled = false;
  int num_legs = 0;
  std::array<LegGeometry, kMaxFeet> legs{};
  /// From the robot's KDL chains; com_body is the whole-body COM rel. the trunk origin (the SRBD
  /// body origin). Throws std::invalid_argument naming the leg and joint when a chain is not an
  /// HAA(x)-HFE(y)-KFE(y) leg with unrotated joint frames.
  static LegLimits from_robot(const RobotModel& robot, const Eigen::Vector3d& com_body);
};

/// The leg's configuration for a foot centre (rel. the COM, body axes).
struct LegSolution {
  bool reachable = false;  // inside the workspace and every joint within its limits
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  // rad, HAA HFE KFE (meaningful when reachable
                                                /// or only the limits are violated)
  double cos_haa = 1, sin_haa = 0;
  Eigen::Vector2d knee_xz = Eigen::Vector2d::Zero();  // m, KFE origin in the HAA frame (x, z)
};

/// The stance branch: the foot below the HAA axis (in the HAA frame), the nominal knee branch.
LegSolution solve_leg(const LegGeometry& leg, const Eigen::Vector3d& foot_centre_body);
/// solve_leg for the force model (SrbdModel::exert): the same `reachable`, `cos_haa`,
/// `sin_haa` and `knee_xz`, but `q` is not filled (zero). A joint whose direction is more
/// than 1e-9 rad inside its range passes without atan2 (a cross product with each limit's
/// direction); any other joint gets solve_leg's atan2 and comparison, so `reachable` is
/// always solve_leg's (test LegModel.ReachTestIsSolveLegs). Why: the three atan2 were a
/// third of the verifier's time.
LegSolution solve_leg_reach(const LegGeometry& leg, const Eigen::Vector3d& foot_centre_body);
/// Joint torques J^T f (HAA HFE KFE) for a force f_body (body axes) at the contact point
/// contact_body (rel. the COM), at the configuration `sol`.
Eigen::Vector3d leg_torques(const LegGeometry& leg, const LegSolution& sol,
                            const Eigen::Vector3d& contact_body, const Eigen::Vector3d& f_body);
/// The largest factor in (0, 1] by which f can be multiplied so that |tau_j| <= torque_max_j.
double torque_scale(const LegGeometry& leg, const Eigen::Vector3d& tau);
/// Foot centre of the model's kinematics at q (rel. the COM, body axes): for checks.
Eigen::Vector3d leg_forward(const LegGeometry& leg, const Eigen::Vector3d& q);

}  // namespace evoloco
