#pragma once
// The controller without I/O: one tick takes the newest robot state and returns the joint
// command. The process (controller/main.cpp) and the in-process batch tracker (evoloco-track)
// both drive this class, so what runs over LCM is what the tracking figures measure.
//
// Modes: IDLE (damping, waiting) -> STAND_UP (joint-space move to the nominal stance) -> STAND
// (hold) -> WALK (track the selected policy's SRBD reference with WBIK + impedance) -> STOP
// (swing feet finish their step, the base settles over the feet) -> STAND. Faults (stale state,
// tilt, base too low, robot fault) -> DAMP, latched until the next stand request.
#include <evoloco/archive_t.hpp>
#include <evoloco/controller_status_t.hpp>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>
#include <evoloco/srbd_reference_t.hpp>

#include <memory>
#include <optional>
#include <string>

#include "controller/cycle_library.h"
#include "controller/drive.h"
#include "controller/flight_compensation.h"
#include "controller/impedance.h"
#include "controller/plan_tracking.h"
#include "controller/srbd_reference.h"
#include "controller/wbik.h"
#include "core/srbd/srbd_config.h"

namespace evoloco {

struct ControllerParams {
  std::string robot_file;  // robot description INI (the robot being controlled)
  double dt_s = 0.001;     // control period
  Eigen::VectorXd kp, kd;  // impedance gains per joint
  // kd for jump archives (empty: kd). The hops load the joint springs through every stance,
  // and an unknown payload rings them at kd (docs/results.md, "Joint damping for the jump").
  Eigen::VectorXd jump_kd;
  /// The walking kd for an archive of this gait (as PlanTrackingParams::for_gait).
  const Eigen::VectorXd& kd_for_gait(const std::string& gait) const {
    return gait == "jump" && jump_kd.size() > 0 ? jump_kd : kd;
  }
  bool gravity_compensation = false;
  bool feedforward_acceleration = true;  // M(q) qdd_d in tau_ff
  // While walking, -J^T f of the SRBD's contact forces in tau_ff: the legs push the ground as
  // the reference does instead of waiting for a tracking error to build up.
  enum class ContactFeedforward { off, horizontal, full };
  ContactFeedforward contact_feedforward = ContactFeedforward::horizontal;
  double torque_limit_scale = 1.0;
  double stand_up_s = 1.5;     // duration of the stand-up move
  double stop_settle_s = 0.5;  // base settling time when stopping
  // A policy is evolved for one episode (archive config episode.steps): nothing held it up
  // beyond, so the walk stops there.
  bool stop_at_episode_end = true;
  double swing_clearance_m = 0.15;
  bool closed_loop = false;       // re-synchronise the SRBD with the measured base
  double closed_loop_gain = 1.0;  // fraction of the way to the measured state, per SRBD step
  ClosedLoopChannels closed_loop_channels;
  // Closed loop feeds back the robot as it was this many control ticks ago (0: the newest
  // state). A lag makes the joint springs pull the robot towards where the SRBD, started from
  // the lagged state, says it should be now: a deflection that grows with the velocity error,
  // the damping that the targets-at-the-robot closed loop otherwise lacks (docs/controller.md).
  int closed_loop_lag_ticks = 0;
  /// How closed loop closes the loop: resync (the SRBD state is re-synchronised with the
  /// measured robot and the policy acts from there) or track (the policy's open-loop episode
  /// is the plan; a PD wrench, corrected footholds and stance targets hold the robot on it).
  enum class ClosedLoopScheme { resync, track };
  ClosedLoopScheme closed_loop_scheme = ClosedLoopScheme::track;
  PlanTrackingParams tracking;  ///< the track scheme's gains
  /// The track scheme, gaits with a flight: the trunk lifts off turning so as to cancel the
  /// rotation the legs' swing turns it by in flight (flight_compensation.h).
  FlightCompensationParams flight;
  double max_tilt_rad = 0.8;       // fault beyond this trunk tilt
  double min_base_height_m = 0.2;  // fault below this trunk height
  double damping_kd = 2.0;         // N m s/rad, own damping command (when not relying on the robot)
  WbikOptions wbik;
  DriveParams drive;  // continuous walks, heading hold, goto
};

class Controller {
 public:
  Controller(const RobotModel& robot, const ControllerParams& params);
  ~Controller();

  // Loads an archive (checked by the caller with decode_archive); builds the SRBD world from the
  // archive's recorded configuration with this controller's robot. Throws on a mismatch (joint
  // count, foot count, unparsable configuration). While walking, the new archive takes effect
  // at the next walk.
  void set_archive(const archive_t& archive);
  bool has_archive() const { return archive_ != nullptr; }
  const archive_t* archive() const { return archive_.get(); }

  // A user request; returns false (and sets status fault_text) when it cannot be obeyed, e.g.
  // a walk without an archive or to an empty cell.
  bool request(const policy_select_t& request);

  // One control tick with the newest state; the controller's clock advances dt_s per tick.
  const joint_command_t& tick(const robot_state_t& state);
  // The last command again with a new seq (lockstep: the robot re-sent the state it answers).
  const joint_command_t& resend();
  // The loop saw no fresh state for too long: damping and a latched fault.
  const joint_command_t& tick_stale(const std::string& why);

  const ControllerParams& params() const { return params_; }
  int8_t mode() const { return status_.mode; }
  int active_cell() const { return status_.active_cell; }
  const joint_command_t& command() const { return command_; }
  const srbd_reference_t& reference_message() const { return reference_msg_; }
  // Status fields this class owns (mode, cell, archive id, WBIK, faults); timing is the loop's.
  controller_status_t& status() { return status_; }
  const controller_status_t& status() const { return status_; }
  const SrbdReference* reference() const { return reference_.get(); }
  /// The open-loop plan of the walk (the policy's own SRBD episode from the walk's anchor):
  /// in closed loop a shadow reference that is never re-synchronised, else reference().
  /// What a walk is measured against: the cell's promise, not the re-synchronised reference.
  const SrbdReference* nominal_reference() const {
    return resynchronising() ? nominal_.get() : reference_.get();
  }
  /// Closed loop with the track scheme: the tracker's error, forces and targets of this tick.
  const PlanTracker* tracker() const { return tracking() ? &tracker_ : nullptr; }
  // Nearest filled cell to a heading, -1 without an archive or cells.
  int cell_for_heading(double heading_rad) const;
  /// The gait cycles of the loaded archive (null without one or with drive.continuous off).
  const CycleLibrary* cycle_library() const { return cycles_.get(); }
  /// Gait cycle of the active cell being played (continuous walks), -1 otherwise.
  int active_cycle() const { return walk_entry_; }

 private:
  /// Closed loop on in this walk: cycle walks only for drive.closed_loop_gaits.
  bool closed_loop_now() const {
    return params_.closed_loop && (walk_entry_ < 0 || closed_loop_cycles_);
  }
  /// Closed loop that re-synchronises the SRBD (scheme resync).
  bool resynchronising() const {
    return closed_loop_now() &&
           params_.closed_loop_scheme == ControllerParams::ClosedLoopScheme::resync;
  }
  /// Closed loop that tracks the open-loop plan (scheme track).
  bool tracking() const {
    return closed_loop_now() &&
           params_.closed_loop_scheme == ControllerParams::ClosedLoopScheme::track;
  }
  void enter(int8_t mode);
  void fault(int32_t bit, const std::string& text);
  void fill_damping(const robot_state_t& state);
  // Impedance command around (q_d, qd_d) with tau_ff = M(q_meas) qdd_d [+ g].
  void fill_impedance(const Eigen::VectorXd& q_d, const Eigen::VectorXd& qd_d,
                      const Eigen::VectorXd& qdd_d);
  void start_walk(const robot_state_t& state, int cell);
  void walk_tick(const robot_state_t& state);
  void stop_tick();
  void track(const WbikTargets& targets, const Eigen::Vector3d& base_vel_world,
             const Eigen::Vector3d& base_angvel_world,
             const std::array<Eigen::Vector3d, kMaxWbikLegs>& foot_vel_world);
  void fill_reference_message(const ReferenceSample& s, int64_t utime);
  bool check_safety(const robot_state_t& state);
  bool refuse(const std::string& why);
  // A walk request (by cell, by heading or to a goal) once the target is known.
  bool request_walk(int cell);
  // The cell to start a walk with towards a world heading, from the robot's yaw.
  int start_cell_for(double heading_world_rad) const;
  // Continuous walks: the next gait cycle at a boundary, placed per drive.resync.
  void on_cycle_boundary(const robot_state_t& state, const MeasuredBase& measured);
  void restart_cycle(int cell, int cycle, const MeasuredBase& measured, bool from_reference,
                     double yaw_offset_rad = 0);
  void drive_tick(const robot_state_t& state);
  void finish_goal(int8_t goal_state, const std::string& text);

  const RobotModel& robot_;
  ControllerParams params_;
  const int n_;
  const int legs_;
  Wbik wbik_;
  Impedance impedance_;
  Eigen::VectorXd kd_;  // N m s/rad, the walking kd of the loaded archive's gait
  SrbdParameters srbd_;
  std::unique_ptr<archive_t> archive_;
  std::unique_ptr<SrbdWorld> world_;
  std::unique_ptr<SrbdReference> reference_;
  std::unique_ptr<SrbdReference> nominal_;  // closed loop: the open-loop plan (shadow)
  PlanTracker tracker_;                     // closed loop, scheme track
  FlightCompensation flight_;               // closed loop, scheme track, flight gaits
  bool flight_gait_ = false;  // the archive's gait has a flight: every foot in swing at once
  // Closed loop: the last measured states (ring), for closed_loop_lag_ticks.
  static constexpr int kMaxClosedLoopLag = 64;
  std::array<MeasuredBase, kMaxClosedLoopLag + 1> measured_ring_;
  int64_t walk_ticks_ = 0;
  std::unique_ptr<CycleLibrary> cycles_;  // continuous walks

  // Driving: what the walk is for. cell: one cell (looped); heading: hold asked_heading_;
  // go_to: walk to goal_, then stop.
  enum class Drive { cell, heading, go_to };
  Drive drive_ = Drive::cell;
  int walk_entry_ = -1;                // cycle the reference (re)started from
  std::optional<int> switch_to_cell_;  // walk --cell while walking: at the next boundary
  double asked_heading_rad_ = 0;
  double hold_correction_rad_ = 0;                             // accumulated heading correction
  double last_predicted_dir_rad_ = 0, last_target_rad_ = 1e9;  // the last choice
  bool long_walk_gait_ = false;     // the archive's gait is in drive.long_walk_gaits
  bool closed_loop_cycles_ = true;  // the archive's gait is in drive.closed_loop_gaits
  double hold_yaw_rad_ = 0;         // the yaw the walk started with (drive.yaw_hold_weight)
  double heading_since_s_ = 0;      // walk time when the asked heading last changed much
  double walk_time_s_ = 0;          // s since the walk started
  double plan_clock_offset_s_ = 0;  // s, the plan times of the cycles before this one
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();
  bool has_goal_yaw_ = false;
  double goal_yaw_rad_ = 0;
  double goal_best_m_ = 0, goal_best_at_s_ = 0;  // progress watch
  bool goal_stopping_ = false;                   // the goto asked for the stop
  PathWindow path_;
  int path_decimation_ = 0;
  BasePose last_base_;  // newest measured trunk pose
  double last_tilt_rad_ = 0;
  joint_command_t command_{};  // {}: LCM types do not initialise their fields
  srbd_reference_t reference_msg_{};
  controller_status_t status_{};
  int64_t command_seq_ = 0;
  double mode_time_s_ = 0;            // time in the current mode
  std::optional<int> pending_walk_;   // walk requested while stopping/standing up
  bool robot_fallen_before_ = false;  // the robot's fall flag at the previous tick

  // Joint-space targets and the WBIK warm start.
  Eigen::VectorXd q_start_, q_stand_, q_d_, qd_d_, qd_prev_, qdd_d_, q_meas_, qd_meas_, tau_ff_,
      tau_contact_, zero_;
  BasePose ik_base_;
  // Stop: frozen base and feet, swing feet finish their splines.
  ReferenceSample stop_from_;
  ReferenceSample leaned_;  // this tick's plan with the flight compensation's lean
  BasePose stop_base_goal_;
};

// Reads a robot_state_t's trunk pose.
BasePose base_pose_of(const robot_state_t& state);

/// What closed loop takes from a robot_state_t (docs/lcm-interface.md, "Closed loop"): the
/// trunk origin's pose and velocity (world), the angular velocity (body axes) and the feet's
/// contact points, by forward kinematics of the measured joint angles q (state.q, given as a
/// vector so that the control loop does not allocate) from the measured trunk.
MeasuredBase measured_base_of(const robot_state_t& state, const Eigen::VectorXd& q,
                              const RobotModel& robot, Wbik& wbik);

}  // namespace evoloco
