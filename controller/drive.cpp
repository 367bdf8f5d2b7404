#include "controller/drive.h"

#include <limits>
#include <sstream>

#include "core/srbd/descriptor.h"

namespace evoloco {

bool gait_listed(const std::string& gaits, const std::string& gait) {
  std::istringstream words(gaits);
  std::string w;
  while (words >> w)
    if (w == gait) return true;
  return false;
}

void PathWindow::add(double t_s, double x, double y) {
  ring_[head_] = {t_s, x, y};
  head_ = (head_ + 1) % kCapacity;
  n_ = std::min(n_ + 1, kCapacity);
}

bool PathWindow::direction(double window_s, double since_s, double min_m, double& dir_rad) const {
  if (n_ < 2) return false;
  const Sample& newest = ring_[(head_ - 1 + kCapacity) % kCapacity];
  const double from_t = newest.t_s - window_s;
  if (from_t < since_s - 1e-9) return false;
  // Walk back to the oldest sample not before from_t.
  for (int i = 1; i < n_; ++i) {
    const Sample& s = ring_[(head_ - 1 - i + 2 * kCapacity) % kCapacity];
    if (s.t_s <= from_t + 1e-9) {
      const double dx = newest.x - s.x, dy = newest.y - s.y;
      if (std::hypot(dx, dy) < min_m) return false;
      dir_rad = std::atan2(dy, dx);
      return true;
    }
  }
  return false;
}

SrbdState measured_state(const SrbdState& reference_world, const Eigen::Vector3d& com_world,
                         const Eigen::Matrix3d& rot_world, const Eigen::Vector3d& linvel_world,
                         const Eigen::Vector3d& angvel_body,
                         const std::array<Eigen::Vector3d, kMaxFeet>& foot_pos_world,
                         int cycle_steps) {
  SrbdState s = reference_world;
  s.p_world = com_world;
  s.R_world_body = rot_world;
  s.v_world = linvel_world;
  s.omega_body = angvel_body;
  for (int i = 0; i < s.num_feet; ++i) {
    FootState& f = s.feet[i];
    if (!f.stance && f.phase % cycle_steps != 0) continue;  // in the air: its lift-off point
    f.position_world = foot_pos_world[i];
  }
  return s;
}

int best_entry(const CycleLibrary& library, int cell, const SrbdState& current, double max_mismatch,
               double* mismatch_out) {
  const auto& cycles = library.cycles(cell);
  int best = -1;
  double best_m = max_mismatch;
  for (int j = library.first_entry(); j < static_cast<int>(cycles.size()); ++j) {
    const double m = CycleLibrary::mismatch(current, cycles[j].start);
    if (m <= best_m) best_m = m, best = j;
  }
  if (mismatch_out) *mismatch_out = best_m;
  return best;
}

CycleChoice choose_cycle(const CycleLibrary& library, const SrbdState& current, int own_cell,
                         int own_next, double yaw_world, double target_dir_rad, double goal_yaw,
                         double hold_yaw, const DriveParams& p) {
  CycleChoice best;
  best.cost = std::numeric_limits<double>::infinity();
  const auto consider = [&](int cell, int j, double mismatch, double penalty) {
    const GaitCycle& g = library.cycles(cell)[j];
    if (!g.valid || g.distance_m < p.min_cycle_distance_m) return;
    const double dir = wrap_angle(yaw_world + g.walk_dir_rad);
    // Where it walks over the cycle and where it is heading at its end (a turn from a fast walk
    // goes through cycles that turn the velocity, as far as the start states allow).
    const double vdir = wrap_angle(yaw_world + g.end_velocity_dir_rad);
    double cost = 0.5 * std::abs(wrap_angle(dir - target_dir_rad)) +
                  0.5 * std::abs(wrap_angle(vdir - target_dir_rad)) +
                  p.mismatch_weight_rad * mismatch + penalty;
    if (p.speed_cap_mps > 0) {
      cost += p.speed_weight_rad * std::max(0.0, g.end_speed_mps - p.speed_cap_mps);
    }
    cost += p.yaw_change_weight_rad * std::abs(g.yaw_change_rad);
    if (std::isfinite(goal_yaw)) {
      cost += p.goto_yaw_weight * std::abs(wrap_angle(yaw_world + g.yaw_change_rad - goal_yaw));
    } else if (std::isfinite(hold_yaw)) {
      cost += p.yaw_hold_weight_rad * std::abs(wrap_angle(yaw_world + g.yaw_change_rad - hold_yaw));
    }
    if (cost < best.cost) best = {cell, j, dir, cost};
  };
  if (own_cell >= 0 && own_next >= 0) {
    consider(own_cell, own_next,
             CycleLibrary::mismatch(current, library.cycles(own_cell)[own_next].start), 0.0);
  }
  for (int c = 0; c < library.num_cells(); ++c) {
    if (c == own_cell || library.cycles(c).empty()) continue;
    double m = 0;
    const int j = best_entry(library, c, current, p.max_mismatch, &m);
    if (j >= 0) consider(c, j, m, p.switch_penalty_rad);
  }
  return best;
}

}  // namespace evoloco
