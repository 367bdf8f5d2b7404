#include "controller/flight_compensation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "controller/wbik.h"

namespace evoloco {
namespace {

constexpr double kDt = 0.001;  // the controller's tick
constexpr int kStanceTicks = 400, kFlightTicks = 200;
constexpr double kStanceS = kStanceTicks * kDt, kFlightS = kFlightTicks * kDt;

// Hops with a level plan. An ideal stance: the measured trunk follows the leaned plan, and lifts
// off with the lean's rate. In flight the legs turn the trunk by `legs_turn` (world rotation
// vector, spread over the flight) and the lift-off rate turns it on. Returns, per hop, the lean's
// largest size in the stance, the lean at the last stance tick, and the measured trunk at
// touch-down.
struct Hops {
  std::vector<double> largest_lean;
  std::vector<Eigen::Vector3d> lean_at_liftoff, measured_at_touchdown;
};

// `rate_errors[h]`: hop h lifts off with that rate (rad/s, world) beyond the one asked.
Hops hop(FlightCompensation& fc, const Eigen::Vector3d& legs_turn, int hops,
         const std::vector<Eigen::Vector3d>& rate_errors = {}) {
  fc.reset(kStanceS, kFlightS);
  Hops out;
  double t = 0;
  const Eigen::Matrix3d plan = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d measured = plan;
  for (int h = 0; h < hops; ++h) {
    double largest = 0;
    Eigen::Vector3d rate = Eigen::Vector3d::Zero();
    for (int k = 0; k < kStanceTicks; ++k, t += kDt) {
      fc.update(t, false, plan, measured, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      measured = rotation_exp(fc.lean_world()) * plan;  // the stance follows the lean
      rate = fc.lean_rate_world();
      largest = std::max(largest, fc.lean_world().norm());
    }
    out.largest_lean.push_back(largest);
    out.lean_at_liftoff.push_back(fc.lean_world());
    if (static_cast<size_t>(h) < rate_errors.size()) rate += rate_errors[h];
    const Eigen::Matrix3d liftoff = measured;
    for (int k = 0; k < kFlightTicks; ++k, t += kDt) {
      fc.update(t, true, plan, measured, Eigen::Vector3d::Zero(), measured.transpose() * rate);
      EXPECT_EQ(fc.lean_world().norm(), 0.0) << "no lean in flight";
      const double flown_s = (k + 1) * kDt;
      measured = rotation_exp(legs_turn * flown_s / kFlightS + rate * flown_s) * liftoff;
    }
    out.measured_at_touchdown.push_back(rotation_log(measured));
  }
  return out;
}

TEST(FlightCompensation, OffByDefaultLeansNothing) {
  FlightCompensation fc{FlightCompensationParams{}};
  EXPECT_FALSE(fc.enabled());
  const Hops h = hop(fc, Eigen::Vector3d(0.2, 0, 0), 4);
  for (double lean : h.largest_lean) EXPECT_EQ(lean, 0.0);
  // Without it the robot lands turned by the legs, every hop.
  EXPECT_NEAR(h.measured_at_touchdown.back().x(), 0.2, 1e-9);
}

TEST(FlightCompensation, LearnsTheLiftOffRateThatLandsOnThePlan) {
  FlightCompensationParams p;
  p.gain = 0.5;
  p.max_rad = 1.0;
  p.lean_s = 0.25;
  FlightCompensation fc(p);
  const Eigen::Vector3d legs_turn(-0.25, 0.05, 0.02);
  const Hops h = hop(fc, legs_turn, 12);
  // The first flight is not known yet: the robot lands turned by the legs.
  EXPECT_NEAR((h.measured_at_touchdown[0] - legs_turn).norm(), 0, 1e-9);
  // The integral law halves what is left each hop: the landings converge on the plan.
  for (size_t k = 1; k < h.measured_at_touchdown.size(); ++k) {
    EXPECT_LT(h.measured_at_touchdown[k].norm(), h.measured_at_touchdown[k - 1].norm() + 1e-12);
  }
  EXPECT_LT(h.measured_at_touchdown.back().norm(), 0.01);
  EXPECT_NEAR((fc.learnt_world() + legs_turn).norm(), 0, 0.05 * legs_turn.norm());
  // The trunk lifts off on the plan's orientation (the lean ends at lift-off) after a small
  // lean: tau g(1/3) of the rate, g(s) = s (1 - s)^2.
  const double rate = fc.learnt_world().norm() / kFlightS;
  EXPECT_LT(h.lean_at_liftoff.back().norm(), 0.01 * rate * p.lean_s);
  EXPECT_NEAR(h.largest_lean.back(), rate * p.lean_s * 4.0 / 27.0, 0.02 * rate * p.lean_s);
}

TEST(FlightCompensation, FromTheLiftOffRateTheStancesRateErrorsAreNotLearnt) {
  // Each hop lifts off with another error in its rate, as the robot's stance does. Learning
  // from what the legs turned, the compensation settles on the legs' rotation all the same;
  // the integral law on the landing learns each error too.
  const Eigen::Vector3d legs_turn(0.05, -0.3, 0.01);
  std::vector<Eigen::Vector3d> errors;
  for (int h = 0; h < 16; ++h) errors.emplace_back(0.0, (h % 3 - 1) * 0.6, (h % 2) * 0.2);
  FlightCompensationParams p;
  p.gain = 0.5;
  p.from_liftoff_rate = true;
  FlightCompensation from_rate(p);
  hop(from_rate, legs_turn, 16, errors);
  EXPECT_LT((from_rate.learnt_world() + legs_turn).norm(), 1e-3);
  p.from_liftoff_rate = false;
  FlightCompensation integral(p);
  hop(integral, legs_turn, 16, errors);
  EXPECT_GT((integral.learnt_world() + legs_turn).norm(), 0.02);
}

TEST(FlightCompensation, TheCompensationIsBoundedAndResets) {
  FlightCompensationParams p;
  p.gain = 1.0;
  p.max_rad = 0.1;
  FlightCompensation fc(p);
  hop(fc, Eigen::Vector3d(0.3, 0, 0), 8);
  EXPECT_NEAR(fc.learnt_world().norm(), 0.1, 1e-12);
  fc.reset(kStanceS, kFlightS);
  EXPECT_EQ(fc.learnt_world().norm(), 0.0);
}

TEST(FlightCompensation, LeanTurnsTheTrunkAboutTheCom) {
  ReferenceSample plan;
  plan.num_feet = 4;
  plan.base_pos_world = {1, 2, 0.5};
  plan.com_pos_world = {1.05, 2, 0.5};
  plan.base_linvel_world = {0.5, 0, 0};
  plan.foot_pos_world[0] = {1.4, 2.2, 0};
  ReferenceSample leaned;
  lean_plan(plan, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), leaned);
  EXPECT_EQ(leaned.base_pos_world, plan.base_pos_world);  // no lean: exactly the plan
  const Eigen::Vector3d lean(0, 0, M_PI / 2), rate(0, 0, 1);
  lean_plan(plan, lean, rate, leaned);
  EXPECT_NEAR((leaned.base_pos_world - Eigen::Vector3d(1.05, 1.95, 0.5)).norm(), 0, 1e-12);
  EXPECT_EQ(leaned.com_pos_world, plan.com_pos_world);
  EXPECT_EQ(leaned.foot_pos_world[0], plan.foot_pos_world[0]);
  EXPECT_NEAR((leaned.base_angvel_world - rate).norm(), 0, 1e-12);
  // The COM's velocity is the plan's: origin velocity + omega x (com - origin) unchanged.
  const Eigen::Vector3d com_vel =
      leaned.base_linvel_world +
      leaned.base_angvel_world.cross(leaned.com_pos_world - leaned.base_pos_world);
  EXPECT_NEAR((com_vel - plan.base_linvel_world).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace evoloco
