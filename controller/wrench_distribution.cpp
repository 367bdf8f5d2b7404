#include "controller/wrench_distribution.h"

#include <algorithm>

#include "controller/bounded_least_squares.h"

namespace evoloco {

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d s;
  s << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return s;
}
}  // namespace

WrenchDistributionResult distribute_wrench(
    const Eigen::Vector3d& wrench_force_world, const Eigen::Vector3d& wrench_moment_world,
    const std::array<Eigen::Vector3d, kMaxWbikLegs>& foot_minus_com_world,
    const std::array<bool, kMaxWbikLegs>& stance, int num_feet, const WrenchDistributionOptions& o,
    std::array<Eigen::Vector3d, kMaxWbikLegs>& force_world) {
  WrenchDistributionResult result;
  std::array<int, kMaxWbikLegs> feet{};
  int ns = 0;
  for (int i = 0; i < std::min(num_feet, kMaxWbikLegs); ++i)
    if (stance[i]) feet[ns++] = i;
  result.feet = ns;
  if (ns == 0) return result;
  const int n = 3 * ns;
  // Rows: force (3), moment about the COM (3); columns: the corrections, 3 per stance foot.
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3 * kMaxWbikLegs> A(6, n);
  for (int k = 0; k < ns; ++k) {
    A.block<3, 3>(0, 3 * k).setIdentity();
    A.block<3, 3>(3, 3 * k) = skew(foot_minus_com_world[feet[k]]);
  }
  Eigen::Matrix<double, 6, 1> w, weight;
  w << wrench_force_world, wrench_moment_world;
  weight << 1, 1, 1, o.moment_weight_per_m2, o.moment_weight_per_m2, o.moment_weight_per_m2;
  QpMatrix G = A.transpose() * weight.asDiagonal() * A;
  G.diagonal().array() += o.regularisation;
  const QpVector g = -(A.transpose() * weight.asDiagonal() * w);
  QpVector lo(n), hi(n), x(n);
  for (int k = 0; k < ns; ++k) {
    const Eigen::Vector3d& f0 = force_world[feet[k]];
    const double fz0 = std::clamp(f0.z(), o.normal_force_min_n, o.normal_force_max_n);
    // Normal: the total stays in the band. Tangential: within the pyramid of the plan's own
    // normal force (the final normal force is known only after the solve: clamped below).
    lo[3 * k + 2] = o.normal_force_min_n - f0.z();
    hi[3 * k + 2] = std::max(lo[3 * k + 2], o.normal_force_max_n - f0.z());
    for (int a = 0; a < 2; ++a) {
      const double limit = o.friction_mu * fz0;
      const double l = -limit - f0[a], h = limit - f0[a];
      lo[3 * k + a] = std::min(l, 0.0);  // a plan force outside the cone may stay as it is
      hi[3 * k + a] = std::max(h, 0.0);
    }
  }
  x.setZero();
  solve_box_qp(G, g, lo, hi, x);
  for (int k = 0; k < ns; ++k) {
    Eigen::Vector3d& f = force_world[feet[k]];
    const Eigen::Vector3d before = f;
    f += x.segment<3>(3 * k);
    f.z() = std::clamp(f.z(), o.normal_force_min_n,
                       std::max(o.normal_force_min_n, o.normal_force_max_n));
    const double limit = o.friction_mu * f.z();
    f.x() = std::clamp(f.x(), -limit, limit);
    f.y() = std::clamp(f.y(), -limit, limit);
    const Eigen::Vector3d df = f - before;
    result.force_world += df;
    result.moment_world += foot_minus_com_world[feet[k]].cross(df);
  }
  return result;
}

}  // namespace evoloco
