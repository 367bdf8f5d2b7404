#include "controller/wrench_distribution.h"

#include <gtest/gtest.h>

#include <random>

namespace evoloco {
namespace {

// A quadruped's feet about its COM (m), world axes: 0.35 m ahead/behind, 0.2 m aside, 0.45 m
// below.
std::array<Eigen::Vector3d, kMaxWbikLegs> quadruped_levers() {
  std::array<Eigen::Vector3d, kMaxWbikLegs> r;
  r.fill(Eigen::Vector3d::Zero());
  r[0] = {0.35, 0.2, -0.45};
  r[1] = {0.35, -0.2, -0.45};
  r[2] = {-0.35, 0.2, -0.45};
  r[3] = {-0.35, -0.2, -0.45};
  return r;
}

std::array<Eigen::Vector3d, kMaxWbikLegs> standing_forces(double fz) {
  std::array<Eigen::Vector3d, kMaxWbikLegs> f;
  f.fill(Eigen::Vector3d::Zero());
  for (int i = 0; i < 4; ++i) f[i] = {0, 0, fz};
  return f;
}

WrenchDistributionOptions exact() {
  WrenchDistributionOptions o;
  o.friction_mu = 0.8;
  o.normal_force_max_n = 1000;
  o.regularisation = 1e-9;
  return o;
}

TEST(WrenchDistribution, SumsToTheAskedWrenchWhenFeasible) {
  const auto r = quadruped_levers();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::array<std::array<bool, kMaxWbikLegs>, 3> stance_sets = {
      {{true, true, true, true, false, false},
       {true, false, false, true, false, false},   // trot diagonal
       {true, true, true, false, false, false}}};  // three feet
  for (const auto& stance : stance_sets) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector3d F(20 * u(rng), 20 * u(rng), 40 * u(rng));
      // A diagonal pair cannot make a moment about its own line: ask only what it can.
      Eigen::Vector3d M(5 * u(rng), 5 * u(rng), 5 * u(rng));
      if (!stance[1]) {
        const Eigen::Vector3d line = (r[0] - r[3]).normalized();
        M -= M.dot(line) * line;
        M += line * line.dot(r[0].cross(F));  // the moment F itself makes about the line
      }
      auto f = standing_forces(150);
      const auto before = f;
      const WrenchDistributionResult res = distribute_wrench(F, M, r, stance, 4, exact(), f);
      Eigen::Vector3d sum_f = Eigen::Vector3d::Zero(), sum_m = Eigen::Vector3d::Zero();
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d df = f[i] - before[i];
        if (!stance[i]) {
          EXPECT_EQ(df.norm(), 0.0) << "a swing foot got a force";
          continue;
        }
        sum_f += df;
        sum_m += r[i].cross(df);
      }
      EXPECT_LT((sum_f - F).norm(), 1e-4) << trial;
      EXPECT_LT((sum_m - M).norm(), 1e-4) << trial;
      EXPECT_LT((res.force_world - F).norm(), 1e-4);
      EXPECT_LT((res.moment_world - M).norm(), 1e-4);
    }
  }
}

TEST(WrenchDistribution, KeepsTheNormalForceUnilateralAndInsideTheFrictionPyramid) {
  const auto r = quadruped_levers();
  const std::array<bool, kMaxWbikLegs> stance = {true, true, true, true, false, false};
  WrenchDistributionOptions o;
  o.friction_mu = 0.5;
  o.normal_force_min_n = 5;
  o.normal_force_max_n = 300;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int bound_bit = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // Large wrenches: pulling the robot down, sideways, twisting it: far beyond the bounds.
    const Eigen::Vector3d F(400 * u(rng), 400 * u(rng), 800 * u(rng));
    const Eigen::Vector3d M(200 * u(rng), 200 * u(rng), 100 * u(rng));
    auto f = standing_forces(80);
    const WrenchDistributionResult res = distribute_wrench(F, M, r, stance, 4, o, f);
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(f[i].z(), o.normal_force_min_n - 1e-9);
      EXPECT_LE(f[i].z(), o.normal_force_max_n + 1e-9);
      EXPECT_LE(std::abs(f[i].x()), o.friction_mu * f[i].z() + 1e-9);
      EXPECT_LE(std::abs(f[i].y()), o.friction_mu * f[i].z() + 1e-9);
    }
    // What it reports is what the forces make.
    Eigen::Vector3d sum_f = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) sum_f += f[i] - standing_forces(80)[i];
    EXPECT_LT((sum_f - res.force_world).norm(), 1e-9);
    if ((res.force_world - F).norm() > 1) ++bound_bit;
  }
  EXPECT_GT(bound_bit, 100) << "the test's wrenches should mostly be infeasible";
}

TEST(WrenchDistribution, PullingDownUnloadsTheFeetToTheMinimumButNoFurther) {
  const auto r = quadruped_levers();
  const std::array<bool, kMaxWbikLegs> stance = {true, true, true, true, false, false};
  WrenchDistributionOptions o = exact();
  auto f = standing_forces(100);
  const WrenchDistributionResult res =
      distribute_wrench(Eigen::Vector3d(0, 0, -1000), Eigen::Vector3d::Zero(), r, stance, 4, o, f);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f[i].z(), 0.0, 1e-9);
  EXPECT_NEAR(res.force_world.z(), -400, 1e-6);
}

TEST(WrenchDistribution, NoStanceFootChangesNothing) {
  const auto r = quadruped_levers();
  const std::array<bool, kMaxWbikLegs> stance{};
  auto f = standing_forces(100);
  const WrenchDistributionResult res = distribute_wrench(
      Eigen::Vector3d(10, 0, 0), Eigen::Vector3d(0, 0, 1), r, stance, 4, exact(), f);
  EXPECT_EQ(res.feet, 0);
  EXPECT_EQ(res.force_world.norm(), 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f[i], Eigen::Vector3d(0, 0, 100));
}

}  // namespace
}  // namespace evoloco
