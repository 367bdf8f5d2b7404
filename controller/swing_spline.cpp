#include "controller/swing_spline.h"

#include <algorithm>

namespace evoloco {

SwingSpline::SwingSpline(const Eigen::Vector3d& liftoff_world,
                         const Eigen::Vector3d& touchdown_world, double duration_s,
                         double clearance_m)
    : p0_(liftoff_world),
      p1_(touchdown_world),
      duration_s_(duration_s > 0 ? duration_s : 1e-3),
      clearance_m_(clearance_m) {}

SwingSample SwingSpline::sample(double t_s) const {
  const double T = duration_s_;
  const double s = std::clamp(t_s / T, 0.0, 1.0);
  // Quintic smooth step and its derivatives with respect to s.
  const double s2 = s * s, s3 = s2 * s;
  const double blend = s3 * (10 - 15 * s + 6 * s2);
  const double dblend = 30 * s2 * (1 - s) * (1 - s);
  const double ddblend = 60 * s * (1 - s) * (1 - 2 * s);
  // Clearance bump b(s) = 64 s^3 (1-s)^3 and its derivatives.
  const double u = 1 - s;
  const double bump = 64 * s3 * u * u * u;
  const double dbump = 64 * 3 * s2 * u * u * (u - s);
  const double ddbump = 64 * 6 * s * u * (u * u - 3 * s * u + s * s);

  const Eigen::Vector3d delta = p1_ - p0_;
  SwingSample out;
  out.pos_world = p0_ + blend * delta;
  out.vel_world = dblend / T * delta;
  out.acc_world = ddblend / (T * T) * delta;
  out.pos_world.z() += clearance_m_ * bump;
  out.vel_world.z() += clearance_m_ * dbump / T;
  out.acc_world.z() += clearance_m_ * ddbump / (T * T);
  if (t_s <= 0 || t_s >= T) {  // at rest outside the swing
    out.vel_world.setZero();
    out.acc_world.setZero();
  }
  return out;
}

}  // namespace evoloco
