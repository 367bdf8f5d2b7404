#pragma once
// Mission plans for the driven robot (docs/controller.md "Driving"): a plan such as
// "walk 0 5; walk 90 5; goto 0 0; stop" runs on a robot, in-process (controller and ODE
// simulator coupled tick by tick, as evoloco-track couples them: deterministic) or live over
// LCM, and is measured: per segment the asked and walked heading, the worst 2 s window of the
// walked direction after its first second, the distance, the duration and whether it fell.
#include <evoloco/archive_t.hpp>
#include <evoloco/policy_select_t.hpp>

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

namespace evoloco {

struct PlanStep {
  enum class Kind { walk, go_to, stop };
  Kind kind = Kind::stop;
  double heading_deg = 0;         // walk
  double duration_s = 0;          // walk
  double x = 0, y = 0;            // goto, m world
  std::optional<double> yaw_deg;  // goto: final yaw
  std::string text;               // as written, normalised
};

/// Parses "walk H S; goto X Y [YAW]; stop" (';'-separated); throws std::invalid_argument naming
/// the step and what is wrong.
std::vector<PlanStep> parse_plan(const std::string& plan);

/// What a mission runs on. time_s is the robot's clock.
class MissionRobot {
 public:
  virtual ~MissionRobot() = default;
  virtual void request(const policy_select_t& request) = 0;
  /// Advances about `dt_s` of robot time; false when the robot is gone (error_text says why).
  virtual bool advance(double dt_s) = 0;
  virtual double time_s() const = 0;
  virtual Eigen::Vector3d trunk_world() const = 0;
  virtual double trunk_yaw_rad() const = 0;     ///< heading of the trunk, world
  virtual int8_t mode() const = 0;              ///< controller_status_t::MODE_*
  virtual int8_t goal_state() const = 0;        ///< controller_status_t::GOAL_*
  virtual bool fallen() const = 0;              ///< the robot fell (not a damped sit-down)
  virtual std::string status_text() const = 0;  ///< fault or refusal text
  /// Back to the nominal stance (simulator reset); false when this robot cannot.
  virtual bool reset() = 0;
  std::string error_text;
};

struct PathPoint {
  double t_s, x, y;
  int segment;
};

struct SegmentResult {
  std::string command;
  std::optional<double> asked_heading_deg, walked_heading_deg, worst_window_error_deg;
  double distance_m = 0, duration_s = 0;
  std::optional<double> final_yaw_deg, goal_yaw_error_deg;  // goto: the yaw it stopped with
  bool fell = false;
  std::string note;  // why it ended early, the goto's status
};

struct MissionResult {
  bool fell = false;
  std::optional<double> goal_error_m;
  std::vector<SegmentResult> segments;
  std::vector<PathPoint> path;
  std::vector<Eigen::Vector2d> goals;
};

struct MissionOptions {
  double window_s = 2.0;         ///< heading windows
  double skip_s = 1.0;           ///< first part of a walk not judged
  double goto_timeout_s = 90.0;  ///< a goto segment ends after this at the latest
  bool reset_on_fall = false;    ///< reset, stand and go on with the next segment
  double sample_s = 0.01;        ///< path sampling
  bool progress = true;          ///< a line per segment on stderr
};

/// Stands the robot up, runs the plan, stops at the end.
MissionResult run_mission(MissionRobot& robot, const std::vector<PlanStep>& plan,
                          const MissionOptions& options);

/// Worst |walked - asked| (deg) over windows of window_s starting at or after from_s, stepped by
/// step_s, within [from_s, to_s] of `path` (one segment's points); nullopt when none fits.
std::optional<double> worst_window_error_deg(const std::vector<PathPoint>& path, double asked_deg,
                                             double from_s, double to_s, double window_s,
                                             double step_s = 0.1);

/// DIR/mission.json (nlohmann-json) and DIR/mission.svg (the path, asked headings, goals).
void write_mission(const std::string& dir, const MissionResult& result, const std::string& plan,
                   const std::string& archive_id, const std::string& mode);

}  // namespace evoloco
