#pragma once
// Distribution of a corrective wrench over the feet in stance (closed loop, scheme `track`):
// the feedback law asks for a force and a moment about the COM; this finds the foot forces
// that add up to it, on top of the plan's own contact forces, within a unilateral normal-force
// band and a friction pyramid. A small fixed-size least-squares problem (at most 3 x 6
// variables), solved with the bounded least-squares of the WBIK; nothing is allocated.
#include <Eigen/Dense>

#include <array>

#include "controller/wbik.h"

namespace evoloco {

struct WrenchDistributionOptions {
  double friction_mu = 0.6;         ///< friction pyramid |f_x|, |f_y| <= mu f_z (per foot)
  double normal_force_min_n = 0.0;  ///< per stance foot, total (plan + correction)
  double normal_force_max_n = 400.0;
  /// Weight of the moment rows against the force rows (1/m^2: a moment error of 1 N m costs
  /// like a force error of sqrt(weight) N).
  double moment_weight_per_m2 = 10.0;
  double regularisation = 1e-4;  ///< Tikhonov term on the corrections (N^-0, relative)
};

struct WrenchDistributionResult {
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();   ///< N, sum of the corrections
  Eigen::Vector3d moment_world = Eigen::Vector3d::Zero();  ///< N m about the COM, of them
  int feet = 0;                                            ///< stance feet used
};

/// Adds to `force_world` (in: the plan's forces per foot, out: plan + correction) corrections
/// on the feet with `stance` set, such that their sum is `wrench_force_world` and their moment
/// about the COM (lever `foot_minus_com_world`) is `wrench_moment_world`, in least squares.
/// The total force of every stance foot then has its normal component within
/// [normal_force_min_n, normal_force_max_n] and its tangential ones within the friction pyramid
/// (clamped after the solve, so the achieved wrench may fall short when a bound binds). Feet
/// without `stance` are left unchanged. The returned wrench is the one the corrections make
/// after the clamping.
WrenchDistributionResult distribute_wrench(
    const Eigen::Vector3d& wrench_force_world, const Eigen::Vector3d& wrench_moment_world,
    const std::array<Eigen::Vector3d, kMaxWbikLegs>& foot_minus_com_world,
    const std::array<bool, kMaxWbikLegs>& stance, int num_feet,
    const WrenchDistributionOptions& options,
    std::array<Eigen::Vector3d, kMaxWbikLegs>& force_world);

}  // namespace evoloco
