#pragma once
// Closed loop, scheme `track` (docs/controller.md, "Closed loop that tracks the plan"): the
// policy's open-loop SRBD episode is the plan, and the controller closes the loop on the
// measured base around it, as model-based legged stacks do (MIT Cheetah style):
//  - a corrective wrench from a PD law on the plan-minus-measured COM position and velocity and
//    the orientation and angular velocity, distributed over the feet in stance (the plan's and
//    the robot's) and added to the plan's contact forces (fed forward as -J^T f);
//  - swing footholds moved by the velocity error (Raibert) and, optionally, expressed from the
//    measured trunk so that the foot lands where it is asked to in the world;
//  - stance-foot targets blended, after touch-down, from the swing target (no jump of the joint
//    targets) to the plan's foothold or to where the foot really stands.
// Fixed-size state per foot; nothing is allocated per tick.
#include <Eigen/Dense>

#include <array>
#include <string>

#include "controller/srbd_reference.h"
#include "controller/wbik.h"
#include "controller/wrench_distribution.h"

namespace evoloco {

struct PlanTrackingParams {
  /// Corrective wrench: force = mass (kp e_pos + kd e_vel), moment = I_world (kp e_rot +
  /// kd e_angvel); the errors are plan minus measured, world axes, about the COM.
  double kp_position_per_s2 = 0;
  double kd_position_per_s = 0;
  /// The vertical (world z) part of that force is scaled by this (1: the same gains on all
  /// three axes). The controller's default is 0: the joint springs alone hold the height, as
  /// in open loop; a vertical PD asks legs at their torque limits (a payload, a take-off) for
  /// force they cannot give, and the trunk sagged further (docs/results.md, "No vertical
  /// position force").
  double vertical_gain_scale = 1.0;
  double kp_orientation_per_s2 = 0;
  double kd_orientation_per_s = 0;
  /// The orientation damping for jump archives, which the controller sets instead (< 0: the
  /// same as kd_orientation_per_s). Measured: the hops' landings need about three times the
  /// trot's (docs/results.md, "Flight compensation").
  double jump_kd_orientation_per_s = -1;
  /// The damping of the roll and pitch rate errors (about the world x and y axes) alone;
  /// < 0: kd_orientation_per_s. Not for jump archives (jump_kd_orientation_per_s damps
  /// every axis). Measured: a pushed trot needs about twice the tilt damping, while more
  /// yaw damping fights the heading hold of continuous walks (docs/results.md, "Tilt
  /// damping").
  double kd_tilt_per_s = -1;
  /// Integral of the vertical COM position error, for the weight the model does not know (a
  /// payload): the vertical force gains mass ki_height_per_s3 (integral of e_z dt), integrated
  /// while a foot is loaded, bounded to max_integral_accel_m_s2 (its force over the mass);
  /// reset at each walk. 0: off (the controller's default: with position gains 100 / 20, at
  /// 10 the trot carried payloads better but the square mission's goto stalled; the softer
  /// default gains carry them without it). Vertical only: measured, integrals of the
  /// horizontal errors trade the payload's falls for others (docs/results.md, "Height
  /// integral").
  double ki_height_per_s3 = 0;
  double max_integral_accel_m_s2 = 2.0;
  /// The height integral's gain for jump archives, which the controller sets instead (< 0:
  /// the same as ki_height_per_s3). Measured: with 10 the shipped jump tracks fewer cells.
  double jump_ki_height_per_s3 = -1;
  WrenchDistributionOptions distribution;
  /// Swing footholds move by gain_v (v_meas - v_plan) + gain_p (p_meas - p_plan) (COM, x y),
  /// bounded by max_foothold_shift_m; blended in over the swing (nothing moves at lift-off).
  double foothold_velocity_gain_s = 0;
  double foothold_position_gain = 0;
  double max_foothold_shift_m = 0.15;
  /// Swing targets expressed from the measured trunk: the IK places the leg from the plan's
  /// trunk, so the foot lands off by the trunk's error unless its target is moved by it.
  /// none: not moved; position: by the trunk's position error; yaw: position and yaw error;
  /// full: by the whole pose error (roll and pitch too).
  enum class SwingFrame { none, position, yaw, full };
  SwingFrame swing_from_measured = SwingFrame::none;
  /// The controller chooses swing_from_measured by the archive's gait: full for jump, none for
  /// the others (track.swing_from_measured auto; the measured best, docs/results.md).
  bool swing_frame_by_gait = false;
  double swing_from_measured_gain = 1.0;  ///< fraction of that move (0: none, 1: all)
  /// What a stance foot's target becomes after touch-down: plan (the plan's foothold, as open
  /// loop), measured_feet (where the foot stands: the joint springs then pull the trunk to the
  /// plan's pose over the real footholds), measured_base (the legs' targets from the measured
  /// trunk: the springs only damp, the wrench alone corrects).
  enum class StanceTargets { plan, measured_feet, measured_base };
  StanceTargets stance_targets = StanceTargets::plan;
  double stance_blend_s = 0.1;  ///< s, blend from the touch-down target to the stance target
  /// Mass the robot carries beyond the model's (a payload): the plan's contact forces and the
  /// wrench's mass are scaled by (m + extra) / m. The estimate starts at extra_mass_kg (a
  /// declared payload) at every walk start and, with mass_estimate_rate_per_m > 0, adapts
  /// online while a foot is loaded (an adaptive law on the vertical tracking error):
  ///   d extra / dt = rate m s (Y / g),  s = e_vz + lambda e_z,  Y = sum of the loaded plan's
  ///   normal forces / m  (plan minus measured COM; Y vanishes in flight),
  /// bounded to +-max_extra_mass_fraction m.
  double extra_mass_kg = 0;
  double mass_estimate_rate_per_m = 0;  ///< 1/m; 0: off (also the controller's default)
  double mass_estimate_lambda_per_s = 5;
  double max_extra_mass_fraction = 0.5;

  /// These parameters as an archive of `gait` is tracked with: for "jump" the jump_* values
  /// that are set (>= 0) replace their general ones (jump_kd_orientation_per_s then damps every
  /// axis), and with swing_frame_by_gait the swing frame is full for jump, none otherwise.
  PlanTrackingParams for_gait(const std::string& gait) const;
};

/// Plan minus measured, world axes (COM; orientation as a rotation vector).
struct PlanError {
  Eigen::Vector3d com_pos = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
  Eigen::Vector3d angvel = Eigen::Vector3d::Zero();
};

class PlanTracker {
 public:
  PlanTracker(const PlanTrackingParams& params, double mass_kg,
              const Eigen::Matrix3d& inertia_com_body, const Eigen::Vector3d& com_body,
              int num_feet);

  /// At the start of a walk: no offsets, every stance foot counts as just landed.
  void reset(double t_s);

  /// One tick: the error, the contact forces (plan + correction, world) and the foot targets
  /// (contact points, world, for the WBIK from the plan's trunk, or from the measured trunk
  /// with StanceTargets::measured_base). `contact`: the robot's feet on the ground;
  /// `swing_progress`: per foot in swing, 0 at lift-off, 1 at the planned touch-down.
  void update(double t_s, const ReferenceSample& plan, const MeasuredBase& measured,
              const std::array<bool, kMaxWbikLegs>& contact,
              const std::array<double, kMaxWbikLegs>& swing_progress);

  const PlanError& error() const { return error_; }
  const std::array<Eigen::Vector3d, kMaxWbikLegs>& foot_force_world() const { return force_; }
  /// Feet whose force is fed forward (the plan's stance and the robot's contact).
  const std::array<bool, kMaxWbikLegs>& loaded() const { return loaded_; }
  const std::array<Eigen::Vector3d, kMaxWbikLegs>& foot_target_world() const { return target_; }
  const WrenchDistributionResult& wrench() const { return wrench_; }
  /// The corrective wrench asked for (before the distribution's bounds).
  const Eigen::Vector3d& asked_force_world() const { return asked_force_; }
  const Eigen::Vector3d& asked_moment_world() const { return asked_moment_; }
  const PlanTrackingParams& params() const { return params_; }
  /// kg, the current estimate of the mass beyond the model's.
  double extra_mass_kg() const { return extra_mass_kg_; }
  /// m s, the integral of the vertical COM error (zero with ki_height_per_s3 = 0).
  double height_integral_m_s() const { return height_integral_m_s_; }
  /// The parameters for the archive's gait (PlanTrackingParams::for_gait).
  void set_params(const PlanTrackingParams& params) { params_ = params; }

 private:
  PlanTrackingParams params_;
  double mass_kg_;
  Eigen::Matrix3d inertia_com_body_;
  Eigen::Vector3d com_body_;
  int num_feet_;
  PlanError error_;
  double extra_mass_kg_ = 0, last_t_s_ = 0;
  double height_integral_m_s_ = 0;  // of e_z
  Eigen::Vector3d asked_force_ = Eigen::Vector3d::Zero(), asked_moment_ = Eigen::Vector3d::Zero();
  WrenchDistributionResult wrench_;
  std::array<Eigen::Vector3d, kMaxWbikLegs> force_, target_, offset_, touchdown_offset_,
      liftoff_offset_;
  std::array<bool, kMaxWbikLegs> loaded_{}, was_stance_{};
  std::array<double, kMaxWbikLegs> touchdown_t_{};
};

}  // namespace evoloco
