#pragma once
// Tracking of archive cells on the full-body robot, in one process: the controller library and
// the ODE simulator library coupled tick by tick (no LCM), for every filled cell: stand up,
// walk the cell's policy for the episode length, compare the robot with its SRBD reference.
#include <evoloco/archive_t.hpp>

#include <functional>
#include <vector>

#include "controller/controller.h"
#include "simulator/simulator.h"

namespace evoloco {

struct TrackOptions {
  double walk_s = 10.0;      // s of walking per cell (the episode length)
  double stand_s = 0.6;      // s standing (stand-up included) before the walk
  int physics_per_tick = 1;  // simulator steps per controller tick (dt_control / dt_physics)
  int trace_every = 0;       // > 0: record a TraceRow every this many ticks while walking
  /// A push on the trunk at this time into the walk (s; < 0: none), in the heading frame of the
  /// trunk at that moment (x forward, y left, z up), for push_duration_s.
  double push_at_walk_s = -1;
  Eigen::Vector3d push_force_heading = Eigen::Vector3d::Zero();  // N
  double push_duration_s = 0.1;
};

/// Reference and robot trunk while walking (world; yaw/roll/pitch as Euler ZYX, rad).
struct TraceRow {
  double t_s = 0;
  Eigen::Vector3d ref_pos = Eigen::Vector3d::Zero(), ref_rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d robot_pos = Eigen::Vector3d::Zero(), robot_rpy = Eigen::Vector3d::Zero();
  /// The controller's measured state minus its SRBD at the latest SRBD step (before feedback).
  ResyncDifference difference;
};

struct CellTracking {
  int cell = -1;
  bool fell = false;
  std::string fault;    // why it stopped early, "" when it walked the whole time
  double walked_s = 0;  // s of walking before a fall/fault
  /// m, displacement over the walk of the policy's open-loop SRBD plan (the reference trunk in
  /// open loop; in closed loop the never re-synchronised shadow plan), world.
  double srbd_x = 0, srbd_y = 0;
  double robot_x = 0, robot_y = 0;  // m, robot trunk displacement over the walk, world
  double position_error_ratio = 0;  // |robot - srbd| / |srbd|
  double heading_error_deg = 0;     // angle between the two displacements
  double mean_wbik_residual_m = 0;  // mean WBIK task error while walking (m)
  double compute_p50_us = 0, compute_p99_us = 0;  // controller tick compute time
  std::vector<TraceRow> trace;                    // with TrackOptions::trace_every > 0
};

/// Tracks one cell. `robot` and the parameters are shared; the archive is already loaded.
/// The robot's pose is the simulator's truth (not the published, possibly noisy or late state).
CellTracking track_cell(const RobotModel& robot, const SimulatorParams& sim_params,
                        const ControllerParams& ctrl_params, const archive_t& archive, int cell,
                        const TrackOptions& options);

struct TrackingSummary {
  int cells = 0;
  int tracked = 0;  // did not fall
  double median_position_error_ratio = 0;
  double median_heading_error_deg = 0;
  double compute_p50_us = 0, compute_p99_us = 0;
};
TrackingSummary summarise(const std::vector<CellTracking>& cells);

}  // namespace evoloco
