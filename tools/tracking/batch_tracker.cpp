#include "tools/tracking/batch_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace evoloco {

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}
Eigen::Vector3d roll_pitch_yaw(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
          std::atan2(R(1, 0), R(0, 0))};
}
}  // namespace

CellTracking track_cell(const RobotModel& robot, const SimulatorParams& sim_params,
                        const ControllerParams& ctrl_params, const archive_t& archive, int cell,
                        const TrackOptions& options) {
  Simulator sim(robot, sim_params);
  sim.reset();
  // One episode of the cell against its own plan: no gait-cycle chaining.
  ControllerParams params = ctrl_params;
  params.drive.continuous = false;
  Controller ctrl(robot, params);
  ctrl.set_archive(archive);
  CellTracking out;
  out.cell = cell;

  policy_select_t req{};
  req.command = policy_select_t::COMMAND_STAND;
  ctrl.request(req);
  req.command = policy_select_t::COMMAND_WALK;
  req.cell = cell;
  bool walk_requested = false, walking = false, pushed = false;
  Eigen::Vector3d robot_start = Eigen::Vector3d::Zero(), ref_start = Eigen::Vector3d::Zero();
  std::vector<double> compute_us;
  compute_us.reserve(static_cast<size_t>((options.walk_s + options.stand_s) / ctrl_params.dt_s) +
                     16);
  double residual_sum = 0;
  int residual_n = 0;
  // Up to walk_s of walking after the stand (the controller may stop at its episode end).
  const int ticks = static_cast<int>((options.stand_s + options.walk_s + 1.0) / ctrl_params.dt_s);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * ctrl_params.dt_s;
    if (!walk_requested && t >= options.stand_s - 0.2 &&
        ctrl.mode() == controller_status_t::MODE_STAND) {
      ctrl.request(req);
      walk_requested = true;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const joint_command_t& cmd = ctrl.tick(sim.state());
    compute_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (!walking && ctrl.mode() == controller_status_t::MODE_WALK) {
      walking = true;
      robot_start = base_pose_of(sim.true_state()).pos_world;
      ref_start = ctrl.nominal_reference()->sample().base_pos_world;
    }
    if (walking && !pushed && options.push_at_walk_s >= 0 &&
        out.walked_s >= options.push_at_walk_s - 0.5 * ctrl_params.dt_s) {
      sim.push_heading(options.push_force_heading, options.push_duration_s);
      pushed = true;
    }
    sim.set_command(cmd);
    for (int s = 0; s < options.physics_per_tick; ++s) sim.step();
    if (walking) {
      if (options.trace_every > 0 && residual_n % options.trace_every == 0) {
        const ReferenceSample& ref = ctrl.reference()->sample();
        const BasePose robot_base = base_pose_of(sim.true_state());
        out.trace.push_back({out.walked_s, ref.base_pos_world, roll_pitch_yaw(ref.base_rot_world),
                             robot_base.pos_world, roll_pitch_yaw(robot_base.rot_world),
                             ctrl.reference()->last_difference()});
      }
      out.walked_s += ctrl_params.dt_s;
      residual_sum += ctrl.status().wbik_residual;
      ++residual_n;
    }
    if (sim.fallen() || ctrl.mode() == controller_status_t::MODE_DAMP) {
      out.fell = true;
      out.fault = sim.fallen() ? "the robot fell" : ctrl.status().fault_text;
      break;
    }
    if (walking && ctrl.mode() != controller_status_t::MODE_WALK) {
      // Without a fault text the controller reached the end of the policy's episode.
      out.fault = ctrl.status().fault_text;
      break;
    }
    if (walking && out.walked_s >= options.walk_s - 0.5 * ctrl_params.dt_s) break;
  }
  if (!walking && !out.fell) out.fault = "never started walking: " + ctrl.status().fault_text;
  const Eigen::Vector3d robot_end = base_pose_of(sim.true_state()).pos_world;
  out.robot_x = robot_end.x() - robot_start.x();
  out.robot_y = robot_end.y() - robot_start.y();
  if (walking && ctrl.nominal_reference()) {
    // The planned trunk moved from the robot's start pose (the walk's anchor).
    const Eigen::Vector3d ref_end = ctrl.nominal_reference()->sample().base_pos_world;
    out.srbd_x = ref_end.x() - ref_start.x();
    out.srbd_y = ref_end.y() - ref_start.y();
  }
  const double srbd_dist = std::hypot(out.srbd_x, out.srbd_y);
  out.position_error_ratio =
      std::hypot(out.robot_x - out.srbd_x, out.robot_y - out.srbd_y) / std::max(srbd_dist, 1e-6);
  const double robot_dist = std::hypot(out.robot_x, out.robot_y);
  out.heading_error_deg = robot_dist > 1e-6 && srbd_dist > 1e-6
                              ? std::abs(std::remainder(std::atan2(out.robot_y, out.robot_x) -
                                                            std::atan2(out.srbd_y, out.srbd_x),
                                                        2 * M_PI)) *
                                    180.0 / M_PI
                              : 180.0;
  out.mean_wbik_residual_m = residual_n ? residual_sum / residual_n : 0;
  out.compute_p50_us = percentile(compute_us, 0.5);
  out.compute_p99_us = percentile(compute_us, 0.99);
  return out;
}

TrackingSummary summarise(const std::vector<CellTracking>& cells) {
  TrackingSummary s;
  std::vector<double> ratio, heading, p50, p99;
  for (const auto& c : cells) {
    ++s.cells;
    if (!c.fell) ++s.tracked;
    ratio.push_back(c.position_error_ratio);
    heading.push_back(c.heading_error_deg);
    p50.push_back(c.compute_p50_us);
    p99.push_back(c.compute_p99_us);
  }
  s.median_position_error_ratio = median(ratio);
  s.median_heading_error_deg = median(heading);
  s.compute_p50_us = median(p50);
  s.compute_p99_us = median(p99);
  return s;
}

}  // namespace evoloco
