#include "controller/plan_tracking.h"

#include <gtest/gtest.h>

#include <cmath>

namespace evoloco {
namespace {

constexpr double kModelMassKg = 30.0;
constexpr double kGravity = 9.81;

// A plan that stands still: COM at 0.5 m (com_body zero), four feet in stance carrying the
// model's weight.
ReferenceSample standing_plan() {
  ReferenceSample p;
  p.num_feet = 4;
  p.base_pos_world = {0, 0, 0.5};
  p.com_pos_world = p.base_pos_world;
  const double x[4] = {0.35, 0.35, -0.35, -0.35}, y[4] = {0.2, -0.2, 0.2, -0.2};
  for (int i = 0; i < 4; ++i) {
    p.foot_pos_world[i] = {x[i], y[i], 0};
    p.foot_force_world[i] = {0, 0, kModelMassKg * kGravity / 4};
    p.stance[i] = true;
  }
  return p;
}

MeasuredBase measured_at(const ReferenceSample& plan, double z, double vz) {
  MeasuredBase m;
  m.pos_world = {0, 0, z};
  m.rot_world.setIdentity();
  m.linvel_world = {0, 0, vz};
  m.angvel_body.setZero();
  for (int i = 0; i < 4; ++i) m.foot_pos_world[i] = plan.foot_pos_world[i];
  return m;
}

PlanTrackingParams tracking_params(double rate_per_m) {
  PlanTrackingParams p;
  p.kp_position_per_s2 = 100;
  p.kd_position_per_s = 20;
  p.kp_orientation_per_s2 = 100;
  p.kd_orientation_per_s = 20;
  p.mass_estimate_rate_per_m = rate_per_m;
  return p;
}

PlanTracker make_tracker(const PlanTrackingParams& p) {
  return PlanTracker(p, kModelMassKg, Eigen::Vector3d(0.3, 0.6, 0.6).asDiagonal(),
                     Eigen::Vector3d::Zero(), 4);
}

double total_normal_force(const PlanTracker& t) {
  double fz = 0;
  for (int i = 0; i < 4; ++i) fz += t.foot_force_world()[i].z();
  return fz;
}

const std::array<bool, kMaxWbikLegs> kAllContact = {true, true, true, true, false, false};
const std::array<double, kMaxWbikLegs> kNoSwing{};

// The unknown payload of the robustness suite: a body 6 kg heavier than the model, held up only
// by the tracker's foot forces (a vertical point mass). The estimate finds the payload and the
// height error vanishes; without it the PD wrench leaves a steady sag.
TEST(PlanTracker, ExtraMassEstimateConvergesOnAnUnknownPayload) {
  const double payload_kg = 6.0, dt = 1e-3;
  const ReferenceSample plan = standing_plan();
  for (const double rate : {0.0, 1.0}) {
    PlanTracker tracker = make_tracker(tracking_params(rate));
    tracker.reset(0);
    double z = 0.5, vz = 0;
    for (int k = 1; k <= 20000; ++k) {
      tracker.update(k * dt, plan, measured_at(plan, z, vz), kAllContact, kNoSwing);
      vz += dt * (total_normal_force(tracker) / (kModelMassKg + payload_kg) - kGravity);
      z += dt * vz;
    }
    if (rate == 0) {
      EXPECT_EQ(tracker.extra_mass_kg(), 0.0);
      // The PD alone: m kp e = payload g, a 2 cm sag.
      EXPECT_NEAR(0.5 - z, payload_kg * kGravity / (kModelMassKg * 100), 1e-3);
    } else {
      EXPECT_NEAR(tracker.extra_mass_kg(), payload_kg, 0.05);
      EXPECT_NEAR(z, 0.5, 1e-4);
    }
  }
}

// A declared payload scales the plan's forces by (m + extra) / m from the first tick.
TEST(PlanTracker, DeclaredExtraMassScalesThePlanForces) {
  PlanTrackingParams p = tracking_params(0.0);
  p.extra_mass_kg = 6.0;
  PlanTracker tracker = make_tracker(p);
  tracker.reset(0);
  const ReferenceSample plan = standing_plan();
  tracker.update(1e-3, plan, measured_at(plan, 0.5, 0), kAllContact, kNoSwing);
  EXPECT_NEAR(total_normal_force(tracker), (kModelMassKg + 6.0) * kGravity, 1e-6);
  EXPECT_EQ(tracker.extra_mass_kg(), 6.0);
}

// The orientation damping the controller sets per gait (jump: track.jump_kd_orientation_per_s)
// is the one the corrective moment uses: M = I kd e_omega for a pure angular velocity error.
TEST(PlanTracker, SetOrientationDampingScalesTheMoment) {
  PlanTracker tracker = make_tracker(tracking_params(0.0));
  tracker.reset(0);
  const ReferenceSample plan = standing_plan();
  MeasuredBase rolling = measured_at(plan, 0.5, 0);
  rolling.angvel_body = {0.5, 0, 0};  // rad/s about x; the plan does not turn
  tracker.update(1e-3, plan, rolling, kAllContact, kNoSwing);
  EXPECT_NEAR(tracker.asked_moment_world().x(), 0.3 * 20 * -0.5, 1e-9);
  PlanTrackingParams jump = tracking_params(0.0);
  jump.jump_kd_orientation_per_s = 60;
  tracker.set_params(jump.for_gait("jump"));
  tracker.update(2e-3, plan, rolling, kAllContact, kNoSwing);
  EXPECT_NEAR(tracker.asked_moment_world().x(), 0.3 * 60 * -0.5, 1e-9);
  EXPECT_EQ(tracker.params().kd_orientation_per_s, 60);
}

// track.kd_tilt_per_s damps the roll and pitch rate errors alone; the yaw rate error keeps
// kd_orientation_per_s (more yaw damping fights the heading hold of continuous walks).
TEST(PlanTracker, TiltDampingLeavesTheYawDamping) {
  PlanTrackingParams p = tracking_params(0.0);
  p.kd_tilt_per_s = 40;
  p.jump_kd_orientation_per_s = 60;  // not for a trot
  PlanTracker tracker = make_tracker(p.for_gait("trot"));
  tracker.reset(0);
  const ReferenceSample plan = standing_plan();
  MeasuredBase turning = measured_at(plan, 0.5, 0);
  turning.angvel_body = {0.5, -0.25, 0.5};  // rad/s; the plan does not turn, the trunk is level
  tracker.update(1e-3, plan, turning, kAllContact, kNoSwing);
  EXPECT_NEAR(tracker.asked_moment_world().x(), 0.3 * 40 * -0.5, 1e-9);
  EXPECT_NEAR(tracker.asked_moment_world().y(), 0.6 * 40 * 0.25, 1e-9);  // I = diag(0.3, 0.6, 0.6)
  EXPECT_NEAR(tracker.asked_moment_world().z(), 0.6 * 20 * -0.5, 1e-9);
}

// track.vertical_gain_scale scales the vertical part of the position PD alone: a robot 0.1 m
// below and 0.1 m beside its plan, moving down at 0.2 m/s.
TEST(PlanTracker, VerticalGainScaleLeavesTheHorizontalForce) {
  const ReferenceSample plan = standing_plan();
  MeasuredBase off = measured_at(plan, 0.4, -0.2);
  off.pos_world.x() = 0.1;
  for (const double scale : {1.0, 0.25, 0.0}) {
    PlanTrackingParams p = tracking_params(0.0);
    p.vertical_gain_scale = scale;
    PlanTracker tracker = make_tracker(p);
    tracker.reset(0);
    tracker.update(1e-3, plan, off, kAllContact, kNoSwing);
    EXPECT_NEAR(tracker.asked_force_world().x(), kModelMassKg * 100 * -0.1, 1e-9) << scale;
    EXPECT_NEAR(tracker.asked_force_world().z(), scale * kModelMassKg * (100 * 0.1 + 20 * 0.2),
                1e-9)
        << scale;
  }
}

// track.ki_height_per_s3: a robot held 0.1 m below its plan, and 0.1 m beside it, gets the
// height integral's force on top of the PD's in z only, growing with the time it stays there,
// up to the bound; not in flight; reset at a walk start.
TEST(PlanTracker, HeightIntegralGrowsToItsBoundAndResetsAtWalkStart) {
  PlanTrackingParams p = tracking_params(0.0);
  p.ki_height_per_s3 = 10;
  p.max_integral_accel_m_s2 = 2.0;
  p.jump_ki_height_per_s3 = 0;
  const ReferenceSample plan = standing_plan();
  MeasuredBase low = measured_at(plan, 0.4, 0);
  low.pos_world.y() = 0.1;
  // Ticks first .. last (ms) of `r` against `low`.
  const auto hold = [&](PlanTracker& t, const ReferenceSample& r, int first, int last) {
    for (int k = first; k <= last; ++k) t.update(k * 1e-3, r, low, kAllContact, kNoSwing);
  };
  PlanTracker tracker = make_tracker(p);
  tracker.reset(0);
  const double pd_n = kModelMassKg * 100 * 0.1;
  hold(tracker, plan, 1, 1000);
  // 1 s at 0.1 m: integral 0.1 m s, its force m ki 0.1 = 30 N (1 m/s^2, under the bound).
  EXPECT_NEAR(tracker.height_integral_m_s(), 0.1, 1e-9);
  EXPECT_NEAR(tracker.asked_force_world().z(), pd_n + kModelMassKg * 10 * 0.1, 1e-6);
  EXPECT_NEAR(tracker.asked_force_world().y(), -pd_n, 1e-6);  // the PD alone sideways
  hold(tracker, plan, 1001, 5000);
  EXPECT_NEAR(tracker.asked_force_world().z(), pd_n + kModelMassKg * 2.0, 1e-6);  // the bound
  // In flight (no loaded foot) it holds.
  ReferenceSample flight = plan;
  for (int i = 0; i < 4; ++i) flight.stance[i] = false;
  const double held = tracker.height_integral_m_s();
  hold(tracker, flight, 5001, 5100);
  EXPECT_EQ(tracker.height_integral_m_s(), held);
  tracker.reset(6.0);
  EXPECT_EQ(tracker.height_integral_m_s(), 0.0);
  // Off (ki 0): the PD alone.
  PlanTracker off = make_tracker(tracking_params(0.0));
  off.reset(0);
  hold(off, plan, 1, 1000);
  EXPECT_NEAR(off.asked_force_world().z(), pd_n, 1e-6);
  // A jump archive takes track.jump_ki_height_per_s3 (0 here): off too.
  PlanTracker jump = make_tracker(p.for_gait("jump"));
  jump.reset(0);
  hold(jump, plan, 1, 1000);
  EXPECT_EQ(jump.height_integral_m_s(), 0.0);
  EXPECT_NEAR(jump.asked_force_world().z(), pd_n, 1e-6);
}

// A robot that never rises (stuck 0.2 m below its plan) winds the estimate up to its bound and
// no further; a walk start puts it back to the declared value.
TEST(PlanTracker, ExtraMassEstimateIsBoundedAndResetAtWalkStart) {
  PlanTrackingParams p = tracking_params(1.0);
  p.extra_mass_kg = 2.0;
  p.max_extra_mass_fraction = 0.5;
  PlanTracker tracker = make_tracker(p);
  tracker.reset(0);
  EXPECT_EQ(tracker.extra_mass_kg(), 2.0);
  const ReferenceSample plan = standing_plan();
  for (int k = 1; k <= 10000; ++k)
    tracker.update(k * 1e-3, plan, measured_at(plan, 0.3, 0), kAllContact, kNoSwing);
  EXPECT_DOUBLE_EQ(tracker.extra_mass_kg(), 0.5 * kModelMassKg);
  // Stuck 0.2 m above: down to the lower bound.
  for (int k = 10001; k <= 20000; ++k)
    tracker.update(k * 1e-3, plan, measured_at(plan, 0.7, 0), kAllContact, kNoSwing);
  EXPECT_DOUBLE_EQ(tracker.extra_mass_kg(), -0.5 * kModelMassKg);
  tracker.reset(20.0);
  EXPECT_EQ(tracker.extra_mass_kg(), 2.0);
}

// No foot carries the plan's forces (flight, or the robot's feet in the air): nothing adapts.
TEST(PlanTracker, ExtraMassEstimateHoldsWithoutLoadedFeet) {
  PlanTracker tracker = make_tracker(tracking_params(1.0));
  tracker.reset(0);
  ReferenceSample flight = standing_plan();
  for (int i = 0; i < 4; ++i) {
    flight.stance[i] = false;
    flight.foot_force_world[i].setZero();
  }
  const ReferenceSample stance = standing_plan();
  for (int k = 1; k <= 1000; ++k) {
    tracker.update(k * 1e-3, flight, measured_at(flight, 0.4, -0.5), kAllContact, kNoSwing);
  }
  EXPECT_EQ(tracker.extra_mass_kg(), 0.0);
  const std::array<bool, kMaxWbikLegs> no_contact{};
  for (int k = 1001; k <= 2000; ++k) {
    tracker.update(k * 1e-3, stance, measured_at(stance, 0.4, -0.5), no_contact, kNoSwing);
  }
  EXPECT_EQ(tracker.extra_mass_kg(), 0.0);
}

}  // namespace
}  // namespace evoloco
