#pragma once
// Single rigid body dynamics (SRBD) of a legged robot with massless legs: Newton-Euler with a
// constant inertia, semi-implicit Euler with R <- R exp(omega dt), contact forces limited by
// a friction pyramid, a normal force range and each foot's kinematic box, and Raibert-like
// foot placement at lift-off. The evolver and the controller run this same code.
//
//   SrbdModel model(SrbdModelParameters::from_robot(robot.srbd_parameters(), options), gait);
//   SrbdState s = model.initial_state();
//   FootForces f{};              // world frame, one per foot
//   model.step(s, f, &applied);  // applied: the forces actually exerted
//
// Frames: world (z up, flat ground at z = 0) and body (the SRBD body = whole-body COM, axes of
// the trunk). The body origin is the COM.
#include <Eigen/Dense>

#include <array>
#include <vector>

#include "core/robot/gravity.h"
#include "core/srbd/gait.h"
#include "core/srbd/leg_model.h"

namespace evoloco {

struct SrbdParameters;  // core/robot/robot_model.h

using FootForces = std::array<Eigen::Vector3d, kMaxFeet>;  // N, world frame

/// All zero. `std::array<Eigen::Vector3d, N> a{}` is NOT: Eigen's default constructor leaves
/// the coefficients uninitialised.
inline std::array<Eigen::Vector3d, kMaxFeet> zero_per_foot() {
  std::array<Eigen::Vector3d, kMaxFeet> a;
  a.fill(Eigen::Vector3d::Zero());
  return a;
}

/// Choices of the model that are not the robot's geometry (config section [model]).
struct SrbdOptions {
  double dt_s = 0.01;
  double gravity = kStandardGravity;  // m/s^2, along -z
  double mu = 1.0;                    // friction coefficient (pyramid)
  double normal_force_min = 0.0;      // N, per stance foot
  double normal_force_max = 250.0;    // N, per stance foot (what 40 N m joints can push)
  double k_foot_s = 0.4;              // s, Raibert gain
  Eigen::Vector3d box_half_extent{0.15, 0.10, 0.10};  // m, foot box around nominal, body axes
  bool unload_outside_box = true;      // a stance foot outside its box exerts no force
  double start_height_offset_m = 0.0;  // start the COM this much above the nominal height
  /// model.legs = urdf: SrbdWorld fills SrbdModelParameters::legs from the robot's URDF.
  bool legs_from_urdf = false;
  /// model.leg_torque_fraction: the share of the URDF effort limits the SRBD's legs may use
  /// (legs_from_urdf only). Under 1 the plans leave the robot's joints torque headroom.
  double leg_torque_fraction = 1.0;
};

struct SrbdModelParameters {
  double mass = 0;               // kg
  Eigen::Matrix3d inertia_body;  // kg m^2, about the COM, body axes
  int num_feet = 0;
  std::array<Eigen::Vector3d, kMaxFeet> nominal_foot_body = zero_per_foot();  // m, rel. COM, body
  double start_height = 0;  // m, COM height at the nominal stance
  SrbdOptions options;
  /// model.legs = urdf: the legs' reach and torque limits (LegLimits::enabled false: the box only).
  LegLimits legs;
  /// Model error of a perturbed episode (core/srbd/perturbation.h): the point the contact forces'
  /// lever arms are taken about lies this far from the state's COM (body axes); 0 nominally.
  Eigen::Vector3d com_offset_body = Eigen::Vector3d::Zero();

  /// From RobotModel::srbd_parameters(): nominal feet = feet_body - com_body, start height =
  /// base_height + com_body.z.
  static SrbdModelParameters from_robot(const SrbdParameters& robot, const SrbdOptions& options);
};

struct FootState {
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();       // m; in swing: the lift-off point
  Eigen::Vector3d next_foothold_world = Eigen::Vector3d::Zero();  // m, planned at lift-off
  int phase = 0;  // steps since the start (+ offset)
  bool stance = true;
};

struct SrbdState {
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();  // m, COM
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();  // m/s
  Eigen::Matrix3d R_world_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  // rad/s, body frame
  int num_feet = 0;
  int step = 0;  // steps taken
  std::array<FootState, kMaxFeet> feet{};
};

class SrbdModel {
 public:
  SrbdModel(const SrbdModelParameters& parameters, const Gait& gait);

  const SrbdModelParameters& parameters() const { return p_; }
  const Gait& gait() const { return gait_; }
  int num_feet() const { return p_.num_feet; }

  /// At rest at the start height (+ start_height_offset_m), level, feet at their nominal points on
  /// the ground, phases from the gait; every foot's planned foothold is its nominal point.
  /// phase_shift (steps) is added to every foot's initial phase.
  SrbdState initial_state(int phase_shift = 0) const;

  /// The force a stance foot can exert for a wanted one: normal (z) clamped to
  /// [normal_force_min, normal_force_max], tangential (x, y) clamped to +-mu * normal.
  Eigen::Vector3d project_force(const Eigen::Vector3d& wanted_world) const;

  /// Stance foot offset from its box, body axes: R^T (p_i - p_b) - nominal_i.
  Eigen::Vector3d foot_offset_body(const SrbdState& s, int foot) const;
  /// How far (m, Euclidean) a foot offset lies outside the box; 0 inside.
  double box_excess(const Eigen::Vector3d& offset_body) const;

  /// Raibert-like foothold: p_b + R (r_ref + k_foot R^T v_b), z = 0 (flat terrain).
  Eigen::Vector3d foothold(const SrbdState& s, int foot) const;

  /// The force a stance foot exerts for a wanted one: zero outside its box (unload_outside_box)
  /// or beyond its leg's reach (legs enabled), else project_force, then scaled down to the leg's
  /// joint torque limits (legs enabled).
  Eigen::Vector3d exert(const SrbdState& s, int foot, const Eigen::Vector3d& wanted_world) const;

  /// One step (see docs/evolver.md for the exact order): forces of swing feet are zero, those of
  /// stance feet as exert(); Newton-Euler; semi-implicit Euler; phases advance, lift-offs plan
  /// footholds, touch-downs place feet. `applied` (may be null) receives the forces exerted;
  /// `push_world` (may be null) is an external force on the COM (N, world).
  void step(SrbdState& s, const FootForces& wanted_world, FootForces* applied = nullptr,
            const Eigen::Vector3d* push_world = nullptr) const;

 private:
  SrbdModelParameters p_;
  Gait gait_;
  Eigen::Matrix3d inertia_inv_;
};

/// SO(3) exponential of a rotation vector (Rodrigues).
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w);
/// Euler angles XYZ (R = Rx(a) Ry(b) Rz(c)), returns (a, b, c) in rad.
Eigen::Vector3d euler_xyz(const Eigen::Matrix3d& R);
/// Heading yaw of the body x axis projected on the ground: atan2(R(1,0), R(0,0)).
double heading_yaw(const Eigen::Matrix3d& R);
bool all_finite(const SrbdState& s);

}  // namespace evoloco
