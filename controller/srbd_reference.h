#pragma once
// The reference the controller tracks: the selected policy run in the same SRBD model as the
// evolver (core/srbd), one SRBD step (dt, e.g. 10 ms) ahead of the control clock, interpolated
// to the control rate: the base pose linearly (position) and by the SO(3) geodesic
// (orientation); stance feet stay on their footholds; swing feet follow a SwingSpline from
// lift-off to the foothold planned at lift-off.
//
// The SRBD body is the whole-body COM; the reference reports the trunk frame (what the WBIK and
// the robot use): trunk = COM - R com_body. Everything is expressed in the robot's world via an
// anchor (x, y, yaw) fixed when the walk starts, so a walk can start wherever the robot stands.
//
// Closed loop (beyond the paper): before each SRBD step the body state is pulled towards the
// measured one (by a gain; 1 replaces it), channel by channel: COM x, y and their velocities,
// yaw and yaw rate, height and vertical velocity, roll and pitch, the full angular velocity, and
// the stance feet placed where the robot's feet are. The policy then reacts to where the robot
// really is and plans its footholds from it.
#include <algorithm>
#include <span>
#include <vector>

#include "controller/swing_spline.h"
#include "core/srbd/policy_runner.h"

namespace evoloco {

struct ReferenceSample {
  double t_s = 0;
  Eigen::Vector3d base_pos_world = Eigen::Vector3d::Zero();  // trunk origin
  Eigen::Matrix3d base_rot_world = Eigen::Matrix3d::Identity();
  Eigen::Vector3d base_linvel_world = Eigen::Vector3d::Zero();  // trunk origin velocity
  Eigen::Vector3d base_angvel_world = Eigen::Vector3d::Zero();
  int num_feet = 0;
  std::array<Eigen::Vector3d, kMaxFeet> foot_pos_world =
      zero_per_foot();  // contact points (sphere bottoms)
  std::array<Eigen::Vector3d, kMaxFeet> foot_vel_world = zero_per_foot();
  std::array<Eigen::Vector3d, kMaxFeet> foot_force_world = zero_per_foot();
  std::array<bool, kMaxFeet> stance{};
  std::array<int, kMaxFeet> phase{};
  Eigen::Vector3d com_pos_world = Eigen::Vector3d::Zero();
};

/// Which parts of the state the closed loop feeds back.
/// Default {}: the horizontal state (the controller's default is all(), controller_options.cpp).
struct ClosedLoopChannels {
  bool position = true;  ///< COM x, y
  bool velocity = true;  ///< COM vx, vy
  bool yaw = true;
  bool yaw_rate = true;
  bool height = false;            ///< COM z and vz
  bool attitude = false;          ///< roll and pitch
  bool angular_velocity = false;  ///< the whole angular velocity (implies yaw_rate)
  bool feet = false;              ///< stance feet at the robot's feet (x, y; the ground is z = 0)
  static ClosedLoopChannels all() { return {true, true, true, true, true, true, true, true}; }
};

/// Measured robot for closed-loop re-synchronisation (trunk frame, as in robot_state_t).
struct MeasuredBase {
  Eigen::Vector3d pos_world;
  Eigen::Matrix3d rot_world;
  Eigen::Vector3d linvel_world;
  Eigen::Vector3d angvel_body;
  /// Foot contact points (bottom of the foot spheres, world), from the joint encoders by
  /// forward kinematics; only read with ClosedLoopChannels::feet.
  std::array<Eigen::Vector3d, kMaxFeet> foot_pos_world = zero_per_foot();
};

/// The measured robot against the SRBD at one SRBD step, before re-synchronisation (measured
/// minus SRBD, the SRBD's frame): what closed loop changes, channel by channel. Recorded at
/// every SRBD step that has a measurement, in open loop too (nothing is changed there).
struct ResyncDifference {
  double t_s = -1;                                     ///< < 0: none recorded yet
  Eigen::Vector3d com_pos = Eigen::Vector3d::Zero();   ///< m
  Eigen::Vector3d com_vel = Eigen::Vector3d::Zero();   ///< m/s
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();  ///< rad, log(R_srbd^T R_meas), body axes
  Eigen::Vector3d angvel = Eigen::Vector3d::Zero();    ///< rad/s, world axes
  double stance_foot_xy_max = 0;                       ///< m, largest stance-foot distance (x, y)
  double stance_foot_z_max = 0;                        ///< m, largest |z| of a stance foot
};

class SrbdReference {
 public:
  // com_body: whole-body COM relative to the trunk origin (RobotModel::srbd_parameters()).
  SrbdReference(const PolicyRunner& runner, const Eigen::Vector3d& com_body, double clearance_m);

  // Starts the policy: SRBD initial state placed at anchor (x, y, yaw) in the robot's world.
  // closed_loop_gain in [0, 1]: 0 open loop; g pulls the SRBD's horizontal state a fraction g
  // of the way to the measured one before each SRBD step (1: replace it).
  void start(std::span<const float> params, double anchor_x, double anchor_y, double anchor_yaw,
             double closed_loop_gain, const ClosedLoopChannels& feedback = {});
  /// Starts the policy from `initial` (a state of the policy's own episode, its frame) placed at
  /// the anchor: a walk that goes on from a gait-cycle boundary (controller/cycle_library.h).
  void start_from(std::span<const float> params, const SrbdState& initial, double anchor_x,
                  double anchor_y, double anchor_yaw, double closed_loop_gain,
                  const ClosedLoopChannels& feedback = {});
  bool running() const { return running_; }
  /// SRBD steps since the (re)start: the sample is at state step_index() (plus interpolation).
  int step_index() const { return k_; }
  /// The SRBD state at step_index(), in the SRBD's frame.
  const SrbdState& current_state() const { return prev_; }
  double time_s() const { return t_s_; }
  // Advances the control clock by dt_s (steps the SRBD when needed) and samples it.
  // `measured` is used in closed loop, may be null otherwise.
  const ReferenceSample& advance(double dt_s, const MeasuredBase* measured);
  const ReferenceSample& sample() const { return sample_; }
  // The SRBD state one step ahead (final position etc.), in the SRBD's own frame.
  const SrbdState& srbd_state() const { return next_; }
  // SRBD frame -> robot world.
  Eigen::Vector3d to_world(const Eigen::Vector3d& p_srbd) const;
  Eigen::Matrix3d to_world(const Eigen::Matrix3d& R_srbd) const;
  bool valid() const { return valid_; }
  /// Measured minus SRBD at the latest SRBD step with a measurement (before it was fed back).
  const ResyncDifference& last_difference() const { return difference_; }
  // For a foot in swing now: its touch-down point (world contact point) and the swing time left.
  Eigen::Vector3d touchdown_world(int foot) const {
    return to_world(swing_[foot].touchdown_world());
  }
  double swing_remaining_s(int foot) const {
    return std::max(0.0, liftoff_t_[foot] + swing_[foot].duration_s() - t_s_);
  }
  /// For a foot in swing now: 0 at lift-off, 1 at the planned touch-down.
  double swing_progress(int foot) const {
    const double d = swing_[foot].duration_s();
    return d > 0 ? std::clamp((t_s_ - liftoff_t_[foot]) / d, 0.0, 1.0) : 1.0;
  }

 private:
  void srbd_step(const MeasuredBase* measured);
  void resynchronise(const MeasuredBase& measured);  // prev_ towards the measured robot
  void record_difference(const MeasuredBase& measured);
  void fill_sample();

  const PolicyRunner& runner_;
  Eigen::Vector3d com_body_;
  double clearance_m_;
  std::vector<float> params_;
  bool running_ = false;
  double closed_loop_gain_ = 0;
  ClosedLoopChannels feedback_;
  bool valid_ = true;
  double t_s_ = 0;  // control time since start
  int k_ = 0;       // SRBD step index of prev_
  SrbdState prev_, next_;
  FootForces forces_{};  // applied during prev_ -> next_
  std::array<SwingSpline, kMaxFeet> swing_{};
  std::array<double, kMaxFeet> liftoff_t_{};
  Eigen::Matrix3d anchor_R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d anchor_p_ = Eigen::Vector3d::Zero();
  ReferenceSample sample_;
  ResyncDifference difference_;
};

}  // namespace evoloco
