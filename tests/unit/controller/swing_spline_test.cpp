#include "controller/swing_spline.h"

#include <gtest/gtest.h>

namespace evoloco {
namespace {

const Eigen::Vector3d kLift(0.1, 0.2, 0.0), kTouch(0.4, 0.1, 0.05);

TEST(SwingSpline, StartsAndEndsAtRestOnTheFootholds) {
  const SwingSpline s(kLift, kTouch, 0.25, 0.15);
  EXPECT_LT((s.sample(0).pos_world - kLift).norm(), 1e-12);
  EXPECT_LT((s.sample(0.25).pos_world - kTouch).norm(), 1e-12);
  // Velocity vanishes at both ends (checked just inside, where the formula is used).
  EXPECT_LT(s.sample(1e-6).vel_world.norm(), 1e-6);
  EXPECT_LT(s.sample(0.25 - 1e-6).vel_world.norm(), 1e-6);
  EXPECT_LT((s.sample(10).pos_world - kTouch).norm(), 1e-12);  // clamped after touch-down
}

TEST(SwingSpline, ApexHasTheClearanceAboveTheStraightLine) {
  const SwingSpline s(kLift, kTouch, 0.25, 0.15);
  const auto mid = s.sample(0.125);
  EXPECT_NEAR(mid.pos_world.z(), 0.5 * (kLift.z() + kTouch.z()) + 0.15, 1e-12);
  double highest = -1;
  for (int k = 0; k <= 1000; ++k)
    highest = std::max(highest, s.sample(0.25 * k / 1000).pos_world.z());
  EXPECT_LT(highest, 0.15 + kTouch.z() + 1e-9);
}

TEST(SwingSpline, VelocityAndAccelerationAreTheDerivatives) {
  const SwingSpline s(kLift, kTouch, 0.3, 0.15);
  const double h = 1e-6;
  for (double t : {0.03, 0.1, 0.15, 0.22, 0.29}) {
    const Eigen::Vector3d v_fd = (s.sample(t + h).pos_world - s.sample(t - h).pos_world) / (2 * h);
    const Eigen::Vector3d a_fd = (s.sample(t + h).vel_world - s.sample(t - h).vel_world) / (2 * h);
    EXPECT_LT((s.sample(t).vel_world - v_fd).norm(), 1e-6) << t;
    EXPECT_LT((s.sample(t).acc_world - a_fd).norm(), 1e-4) << t;
  }
}

}  // namespace
}  // namespace evoloco
