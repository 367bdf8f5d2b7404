#pragma once
// Driving the robot with the repertoire (docs/controller.md "Driving"): which gait cycle a walk
// plays next. At every gait-cycle boundary the walk goes on with a cycle of the cycle library
// (controller/cycle_library.h): the next one of its cell, or, holding a heading, the cycle of
// any cell whose start matches the current state and whose walked direction, from the robot's
// yaw, best corrects the direction the robot measurably walked (a repertoire-level loop in the
// spirit of Intelligent Trial and Error: the map's prior per cycle, corrected by measurement).
#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <string>

#include "controller/cycle_library.h"

namespace evoloco {

struct DriveParams {
  /// Walks go on cycle after cycle until stopped (false: one episode of the policy, as evolved).
  bool continuous = true;
  /// At each boundary the next cycle is placed at: the reference itself (none), the measured
  /// robot's COM and yaw (robot), and also with its stance feet where the robot's feet are
  /// (robot_feet).
  enum class Resync { none, robot, robot_feet };
  Resync resync = Resync::robot;
  double hold_window_s = 1.2;            ///< s, window of the measured walked direction
  double hold_gain = 0.5;                ///< correction += gain * error, per boundary
  double hold_max_correction_rad = 0.8;  ///< bound of the accumulated correction
  double max_mismatch = 0.6;             ///< a cycle whose start differs more is never entered
  double mismatch_weight_rad = 0.5;      ///< cost of a unit of mismatch, as a heading error
  double switch_penalty_rad = 0.02;      ///< staying with the cell is preferred by this much
  double min_cycle_distance_m = 0.03;    ///< cycles walking less have no direction worth holding
  double goto_stop_radius_m = 0.12;      ///< goto: stop when the trunk is this close
  double goto_tolerance_m = 0.25;        ///< goto: reached when it stands this close
  double goto_no_progress_s = 8.0;       ///< goto: unreachable after this long without progress
  double goto_yaw_weight = 10.0;         ///< goto with a final yaw: cost per rad of yaw error
  double skip_start_s = 1.0;             ///< a walk's start transient: no switch before
  double speed_cap_mps = 0.5;  ///< cycles ending faster cost speed_weight per m/s over it (0: none)
  double speed_weight_rad = 2.0;
  double max_play_s = 0;  ///< cycles of a policy past this are not played (0: all)
  /// The state the next cycle's start must match: the reference's SRBD state at the boundary
  /// (reference) or the measured robot's (robot: its velocity, yaw rate, tilt and feet).
  enum class Match { reference, robot };
  Match match = Match::robot;
  double match_robot_after_s = 7.0;  ///< match robot: only this long after a new heading
  /// Archive gaits (space-separated) the long-walk mode (match robot and the speed cap, after
  /// match_robot_after_s, and the turn settle) is used for; others always match the reference,
  /// without cap or settle.
  std::string long_walk_gaits = "trot";
  /// Archive gaits (space-separated) whose continuous walks run closed loop when
  /// reference.closed_loop is on; the others walk their cycles open loop (a jump archive fell
  /// 4.6 s into a closed-loop cycle walk, while its single episodes track closed loop).
  std::string closed_loop_gaits = "trot";
  /// After a new heading, the hold measures windows from this late (long_walk_gaits only).
  double turn_settle_s = 0.8;
  double yaw_change_weight_rad = 0;
  /// Cost per rad the yaw after a cycle is off the yaw the walk started with: a steady yaw keeps
  /// the robot's velocity in its own frame steady, so the same cycles go on matching it.
  double yaw_hold_weight_rad = 0;
  /// Holding a heading, each cycle is placed up to this much turned towards the yaw to hold
  /// (a goto's final yaw, else the walk's start yaw): the robot tracks the turned reference.
  double yaw_steer_rad = 0;  ///< cost per rad a cycle turns the yaw (keeps it steady)
};

/// The measured robot as an SRBD state in the world frame, for CycleLibrary::mismatch:
/// `reference_world` (the reference's state at the boundary, in the world frame) with the
/// measured COM, attitude, velocities and the measured contact points of its stance feet.
SrbdState measured_state(const SrbdState& reference_world, const Eigen::Vector3d& com_world,
                         const Eigen::Matrix3d& rot_world, const Eigen::Vector3d& linvel_world,
                         const Eigen::Vector3d& angvel_body,
                         const std::array<Eigen::Vector3d, kMaxFeet>& foot_pos_world,
                         int cycle_steps);

/// Whether `gait` is one of the space-separated names in `gaits`.
bool gait_listed(const std::string& gaits, const std::string& gait);

/// The robot's trunk path, sampled at a fixed rate, in a fixed ring (no allocation).
class PathWindow {
 public:
  static constexpr int kCapacity = 1024;
  void clear() { n_ = 0; }
  void add(double t_s, double x, double y);
  /// Direction (rad, world) of the displacement over the last `window_s`, from samples taken
  /// at or after `since_s`; false when that covers less than the window or less than min_m.
  bool direction(double window_s, double since_s, double min_m, double& dir_rad) const;

 private:
  struct Sample {
    double t_s, x, y;
  };
  std::array<Sample, kCapacity> ring_{};
  int head_ = 0, n_ = 0;
};

/// A cycle to play next and why.
struct CycleChoice {
  int cell = -1;
  int cycle = -1;
  double predicted_dir_rad = 0;  ///< world direction the cycle walks from the given yaw
  double cost = 0;
};

/// The cycle of `library` that best walks towards target_dir_rad (world) from `current` (the
/// SRBD state at the boundary) with the robot's yaw `yaw_world`: the cell's own next cycle
/// (`own_cell`, `own_next`; -1: none) or the best-matching cycle of another cell. With a finite
/// goal_yaw, cycles turning towards it are preferred (goto_yaw_weight); else, with a finite
/// hold_yaw, cycles turning towards that (yaw_hold_weight). cell -1 when nothing can be entered.
CycleChoice choose_cycle(const CycleLibrary& library, const SrbdState& current, int own_cell,
                         int own_next, double yaw_world, double target_dir_rad, double goal_yaw,
                         double hold_yaw, const DriveParams& params);

/// Best-matching entry (cycle index) of `cell` for `current`, -1 when none within max_mismatch.
int best_entry(const CycleLibrary& library, int cell, const SrbdState& current, double max_mismatch,
               double* mismatch_out = nullptr);

}  // namespace evoloco
