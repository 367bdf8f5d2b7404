#pragma once
// Swing-foot trajectory from lift-off to the planned foothold: x and y follow a quintic
// smooth step (zero velocity and acceleration at both ends); z adds a clearance bump
// 64 h s^3 (1 - s)^3, which peaks at h at mid-swing and has zero velocity at both ends.
#include <Eigen/Core>

namespace evoloco {

struct SwingSample {
  Eigen::Vector3d pos_world;
  Eigen::Vector3d vel_world;  ///< m/s
  Eigen::Vector3d acc_world;  ///< m/s^2
};

class SwingSpline {
 public:
  SwingSpline() = default;
  /// duration_s > 0; clearance_m is the height of the apex above the straight line.
  SwingSpline(const Eigen::Vector3d& liftoff_world, const Eigen::Vector3d& touchdown_world,
              double duration_s, double clearance_m);

  /// t_s from lift-off; clamped to [0, duration].
  SwingSample sample(double t_s) const;
  double duration_s() const { return duration_s_; }
  const Eigen::Vector3d& touchdown_world() const { return p1_; }

 private:
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p1_ = Eigen::Vector3d::Zero();
  double duration_s_ = 1;
  double clearance_m_ = 0;
};

}  // namespace evoloco
