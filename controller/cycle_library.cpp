#include "controller/cycle_library.h"

#include <cmath>
#include <limits>

#include "core/srbd/descriptor.h"

namespace evoloco {

namespace {
Eigen::Matrix3d rz(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
}
}  // namespace

CycleLibrary::CycleLibrary(const PolicyRunner& runner, const archive_t& archive, int episode_steps,
                           const CycleLibraryOptions& options) {
  const SrbdModel& model = runner.model();
  const double dt = model.parameters().options.dt_s;
  cycle_steps_ = model.gait().cycle_steps;
  cycle_s_ = cycle_steps_ * dt;
  first_entry_ = std::max(1, static_cast<int>(std::ceil(options.skip_start_s / cycle_s_ - 1e-9)));
  cells_.resize(archive.num_cells);
  const double z_min = 0.5 * model.initial_state().p_world.z();
  for (int c = 0; c < archive.num_cells; ++c) {
    const archive_cell_t& ac = archive.cells[c];
    if (!ac.filled) continue;
    Cell& cell = cells_[c];
    SrbdState s = model.initial_state();
    std::vector<SrbdState> boundaries{s};
    bool ok = true;
    for (int k = 1; k <= episode_steps && ok; ++k) {
      runner.step(s, ac.params, nullptr);
      ok = all_finite(s) && s.p_world.z() > z_min;
      if (ok && k % cycle_steps_ == 0) boundaries.push_back(s);
    }
    // boundaries[j] starts cycle j; the last one only ends the one before.
    size_t playable = boundaries.size();
    if (options.max_play_s > 0) {
      playable = std::min(playable, static_cast<size_t>(options.max_play_s / cycle_s_ + 1e-9) + 1);
    }
    for (size_t j = 0; j + 1 < playable; ++j) {
      const SrbdState& a = boundaries[j];
      const SrbdState& b = boundaries[j + 1];
      GaitCycle g;
      g.start = a;
      const double yaw = heading_yaw(a.R_world_body);
      const Eigen::Vector3d d = rz(-yaw) * (b.p_world - a.p_world);
      g.walk_dir_rad = std::atan2(d.y(), d.x());
      g.distance_m = std::hypot(d.x(), d.y());
      g.yaw_change_rad = wrap_angle(heading_yaw(b.R_world_body) - yaw);
      const Eigen::Vector3d v = rz(-yaw) * b.v_world;
      g.end_velocity_dir_rad = std::atan2(v.y(), v.x());
      g.end_speed_mps = std::hypot(v.x(), v.y());
      g.valid = true;
      cell.cycles.push_back(g);
    }
    // The loop: from the end of the last cycle back to the boundary most like it.
    const int last = static_cast<int>(cell.cycles.size()) - 1;
    if (last < first_entry_) {
      cell.cycles.clear();  // too short to loop
      continue;
    }
    const SrbdState& end = boundaries[last + 1];
    double best = std::numeric_limits<double>::infinity();
    for (int j = first_entry_; j <= last; ++j) {
      const double m = mismatch(end, cell.cycles[j].start);
      if (m < best) best = m, cell.loop_start = j;
    }
  }
}

int CycleLibrary::next_of(int cell, int j) const {
  return j + 1 <= last(cell) ? j + 1 : cells_[cell].loop_start;
}

double CycleLibrary::mismatch(const SrbdState& a, const SrbdState& b) {
  const auto features = [](const SrbdState& s, Eigen::Matrix<double, 9, 1>& f,
                           std::array<Eigen::Vector2d, kMaxFeet>& feet) {
    const double yaw = heading_yaw(s.R_world_body);
    const Eigen::Matrix3d H = rz(-yaw);
    const Eigen::Vector3d v = H * s.v_world;
    const Eigen::Vector3d w = H * (s.R_world_body * s.omega_body);
    const Eigen::Matrix3d tilt = H * s.R_world_body;  // roll/pitch part
    // Fixed-size segments, not the comma initializer (GCC 12 -Warray-bounds false positive in
    // Eigen's AVX-512 path for a dynamic block).
    f.segment<3>(0) = v;
    f.segment<3>(3) = 0.2 * w;
    f(6) = 2.0 * s.p_world.z();
    f(7) = tilt(0, 2);
    f(8) = tilt(1, 2);
    for (int i = 0; i < s.num_feet; ++i) {
      const Eigen::Vector3d r = H * (s.feet[i].position_world - s.p_world);
      feet[i] = r.head<2>();
    }
  };
  Eigen::Matrix<double, 9, 1> fa, fb;
  std::array<Eigen::Vector2d, kMaxFeet> pa, pb;
  features(a, fa, pa);
  features(b, fb, pb);
  double feet = 0;
  for (int i = 0; i < a.num_feet && i < b.num_feet; ++i) feet += (pa[i] - pb[i]).squaredNorm();
  return std::sqrt((fa - fb).squaredNorm() + feet);
}

}  // namespace evoloco
