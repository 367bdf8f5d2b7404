// The SRBD model: free fall, torque-free rotation, the friction pyramid, foot placement, the
// foot boxes and a standing policy.
#include "core/srbd/srbd_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/config/config.h"
#include "core/robot/robot_model.h"
#include "core/srbd/episode.h"

namespace evoloco {
namespace {

SrbdModelParameters anymal_parameters(const SrbdOptions& options = {}) {
  const auto robot = RobotModel::load(resolve_project_path("config/robots/anymal.ini"));
  return SrbdModelParameters::from_robot(robot.srbd_parameters(), options);
}

TEST(SrbdModel, ParametersFromTheRobot) {
  const auto p = anymal_parameters();
  EXPECT_NEAR(p.mass, 30.39, 1e-9);  // the URDF links' sum (robot_model_test)
  EXPECT_EQ(p.num_feet, 4);
  // Start height = trunk height + COM z; nominal feet on the ground at -start_height.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p.nominal_foot_body[i].z(), -p.start_height, 1e-9);
  EXPECT_GT(p.start_height, 0.3);
}

TEST(SrbdModel, FreeFallMatchesTheSemiImplicitEulerSolution) {
  auto p = anymal_parameters();
  SrbdModel model(p, Gait::make("hover", 60, 59, {0, 0, 0, 0}));  // all feet swing 59 steps
  SrbdState s = model.initial_state();
  s.v_world = Eigen::Vector3d(0.5, -0.2, 1.0);
  const Eigen::Vector3d p0 = s.p_world, v0 = s.v_world;
  const double dt = p.options.dt_s, g = p.options.gravity;
  FootForces f;
  for (auto& x : f) x = Eigen::Vector3d(100, 100, 500);  // swing feet: ignored
  const int n = 50;
  for (int k = 0; k < n; ++k) model.step(s, f);
  // Semi-implicit Euler: v_n = v0 - n g dt, p_n = p0 + n dt v0 - g dt^2 n (n + 1) / 2.
  EXPECT_NEAR(s.v_world.z(), v0.z() - n * g * dt, 1e-12);
  EXPECT_NEAR(s.p_world.z(), p0.z() + n * dt * v0.z() - g * dt * dt * n * (n + 1) / 2.0, 1e-12);
  EXPECT_NEAR(s.p_world.x(), p0.x() + n * dt * v0.x(), 1e-12);
  // ... and tends to the analytic solution as dt -> 0: the error is g dt t / 2.
  const double t = n * dt;
  const double analytic = p0.z() + v0.z() * t - 0.5 * g * t * t;
  EXPECT_NEAR(s.p_world.z(), analytic, 0.5 * g * dt * t + 1e-12);
  EXPECT_TRUE(s.omega_body.isZero());
}

TEST(SrbdModel, TorqueFreeRotationKeepsAngularMomentum) {
  SrbdOptions o;
  o.dt_s = 0.001;
  auto p = anymal_parameters(o);
  SrbdModel model(p, Gait::make("hover", 100000, 99999, {0, 0, 0, 0}));
  SrbdState s = model.initial_state();
  s.omega_body = Eigen::Vector3d(0.3, 2.0, 0.1);  // near the unstable intermediate axis
  const Eigen::Vector3d L0 = s.R_world_body * p.inertia_body * s.omega_body;
  const double E0 = 0.5 * s.omega_body.dot(p.inertia_body * s.omega_body);
  FootForces f{};
  for (int k = 0; k < 2000; ++k) model.step(s, f);  // 2 s
  const Eigen::Vector3d L = s.R_world_body * p.inertia_body * s.omega_body;
  EXPECT_LT((L - L0).norm() / L0.norm(), 0.02);  // first-order integrator error
  const double E = 0.5 * s.omega_body.dot(p.inertia_body * s.omega_body);
  EXPECT_LT(std::abs(E - E0) / E0, 0.02);
  // R stays a rotation.
  EXPECT_LT((s.R_world_body.transpose() * s.R_world_body - Eigen::Matrix3d::Identity()).norm(),
            1e-9);
}

TEST(SrbdModel, AppliedForcesStayInTheFrictionPyramid) {
  SrbdOptions o;
  o.mu = 0.6;
  o.normal_force_max = 300;
  o.unload_outside_box = false;
  SrbdModel model(anymal_parameters(o), Gait::trot());
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1000, 1000);
  SrbdState s = model.initial_state();
  int stance_forces = 0;
  for (int k = 0; k < 300; ++k) {
    FootForces wanted, applied;
    for (int i = 0; i < 4; ++i) wanted[i] = Eigen::Vector3d(u(gen), u(gen), u(gen));
    SrbdState before = s;
    model.step(s, wanted, &applied);
    for (int i = 0; i < 4; ++i) {
      const auto& f = applied[i];
      if (!before.feet[i].stance) {
        EXPECT_TRUE(f.isZero()) << "swing foot exerts force";
        continue;
      }
      ++stance_forces;
      EXPECT_GE(f.z(), 0.0);
      EXPECT_LE(f.z(), 300.0);
      EXPECT_LE(std::abs(f.x()), o.mu * f.z() + 1e-12);
      EXPECT_LE(std::abs(f.y()), o.mu * f.z() + 1e-12);
    }
    s = before;  // keep the body near the start: only the force limits are under test
    s.feet = before.feet;
    for (int i = 0; i < 4; ++i) s.feet[i].phase = before.feet[i].phase + 1;
    for (int i = 0; i < 4; ++i) s.feet[i].stance = !model.gait().in_swing(s.feet[i].phase);
  }
  EXPECT_GT(stance_forces, 500);
}

TEST(SrbdModel, FootPlacementIsRaibertLike) {
  SrbdModel model(anymal_parameters(), Gait::trot());
  SrbdState s = model.initial_state();
  s.p_world = Eigen::Vector3d(1.0, 2.0, 0.45);
  s.v_world = Eigen::Vector3d(0.5, -0.3, 0.2);
  s.R_world_body = so3_exp(Eigen::Vector3d(0, 0, 0.7));
  const auto& p = model.parameters();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d expected =
        s.p_world +
        s.R_world_body * (p.nominal_foot_body[i] + 0.4 * s.R_world_body.transpose() * s.v_world);
    const Eigen::Vector3d got = model.foothold(s, i);
    EXPECT_NEAR(got.x(), expected.x(), 1e-12);
    EXPECT_NEAR(got.y(), expected.y(), 1e-12);
    EXPECT_EQ(got.z(), 0.0);  // flat terrain
  }
  // Lift-off plans the foothold from the state after the step; touch-down places the foot.
  SrbdState t = model.initial_state();
  FootForces f{};
  for (int i = 0; i < 4; ++i) f[i] = Eigen::Vector3d(0, 0, 130);
  for (int k = 0; k < 60; ++k) {
    const SrbdState before = t;
    model.step(t, f);
    for (int i = 0; i < 4; ++i) {
      const int ph = t.feet[i].phase % 60;
      if (ph == 0) {
        EXPECT_FALSE(t.feet[i].stance);
        const Eigen::Vector3d want = model.foothold(t, i);
        EXPECT_TRUE(t.feet[i].next_foothold_world.isApprox(want));
      } else if (ph == 25) {
        EXPECT_TRUE(t.feet[i].stance);
        EXPECT_EQ(t.feet[i].position_world, before.feet[i].next_foothold_world);
      } else if (before.feet[i].stance && t.feet[i].stance) {
        EXPECT_EQ(t.feet[i].position_world, before.feet[i].position_world) << "stance foot moved";
      }
    }
  }
}

TEST(SrbdModel, FootOutsideItsBoxIsUnloaded) {
  SrbdModel model(anymal_parameters(), Gait::jump());  // all feet in stance at the start
  SrbdState s = model.initial_state();
  EXPECT_EQ(model.box_excess(model.foot_offset_body(s, 0)), 0.0);
  s.feet[0].position_world.x() += 0.25;  // 0.10 m beyond the +-0.15 m box
  EXPECT_NEAR(model.box_excess(model.foot_offset_body(s, 0)), 0.10, 1e-9);
  FootForces f{}, applied;
  for (int i = 0; i < 4; ++i) f[i] = Eigen::Vector3d(0, 0, 100);
  model.step(s, f, &applied);
  EXPECT_TRUE(applied[0].isZero());
  EXPECT_EQ(applied[1].z(), 100.0);
}

TEST(SrbdModel, AnyNumberOfFeet) {
  SrbdParameters robot;
  robot.mass = 10;
  robot.com_body = Eigen::Vector3d::Zero();
  robot.inertia_com = Eigen::Matrix3d::Identity() * 0.5;
  for (int i = 0; i < 6; ++i) {
    const double a = i * M_PI / 3;
    robot.feet_body.emplace_back(0.4 * std::cos(a), 0.4 * std::sin(a), -0.3);
  }
  robot.base_height = 0.3;
  SrbdModel model(SrbdModelParameters::from_robot(robot, {}),
                  Gait::make("tripod", 40, 15, {0, 20, 0, 20, 0, 20}));
  PolicyRunner runner(model, {});
  EXPECT_EQ(runner.shape().num_inputs, 34);
  EXPECT_EQ(runner.shape().num_outputs, 18);
  std::vector<float> zero(runner.shape().num_params(), 0.0f);
  const auto r = run_episode(runner, zero, EpisodeRules{}, FitnessWeights{}, 180);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.steps, 1000);
}

TEST(SrbdModel, ZeroPolicyTrotsInPlaceForAWholeEpisode) {
  SrbdModel model(anymal_parameters(), Gait::trot());
  PolicyRunner runner(model, {});
  EXPECT_EQ(runner.shape().num_params(), 207);
  std::vector<float> zero(207, 0.0f);
  EpisodeRules rules;
  rules.on_fall = ViolationRule::terminate;
  rules.on_box = ViolationRule::terminate;
  double min_z = 1e9, max_z = -1e9;
  const auto r = run_episode(runner, zero, rules, FitnessWeights{}, 180,
                             [&](const SrbdState& s, const FootForces&) {
                               min_z = std::min(min_z, s.p_world.z());
                               max_z = std::max(max_z, s.p_world.z());
                             });
  EXPECT_TRUE(r.valid);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.steps, 1000);
  EXPECT_LT(std::hypot(r.final_x, r.final_y), 1e-9);
  EXPECT_GT(min_z, model.parameters().start_height - 0.1);
  EXPECT_LT(max_z, model.parameters().start_height + 0.1);
}

// A fall just after the episode (within fall_margin_steps) costs fall_event; results are those
// at the episode end, and a policy that stays up is not affected.
TEST(SrbdModel, FallMarginCatchesAFallJustAfterTheEpisode) {
  SrbdModel model(anymal_parameters(), Gait::trot());
  PolicyRunner runner(model, {});
  EpisodeRules rules;
  rules.on_fall = ViolationRule::terminate;
  FitnessWeights w;
  w.fall_event = 20;
  // A random policy that falls at some step k.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<float> params(runner.shape().num_params());
  EpisodeResult fell;
  for (int trial = 0; trial < 100 && !(fell.terminated && fell.steps > 20); ++trial) {
    for (auto& p : params) p = u(rng);
    fell = run_episode(runner, params, rules, w, 180);
  }
  ASSERT_TRUE(fell.terminated && fell.steps > 20) << "no falling policy found";
  rules.steps = fell.steps - 5;  // the episode ends 5 steps before the fall
  const EpisodeResult before = run_episode(runner, params, rules, w, 180);
  EXPECT_FALSE(before.terminated);
  rules.fall_margin_steps = 10;
  const EpisodeResult margin = run_episode(runner, params, rules, w, 180);
  EXPECT_TRUE(margin.valid);
  EXPECT_EQ(margin.steps, before.steps);
  EXPECT_EQ(margin.final_x, before.final_x);
  EXPECT_EQ(margin.final_y, before.final_y);
  EXPECT_EQ(margin.cell, before.cell);
  EXPECT_LT(margin.fitness, before.fitness - 19.9);
  // Standing still never falls: the margin changes nothing.
  const std::vector<float> zero(params.size(), 0.0f);
  rules.steps = 300;
  rules.fall_margin_steps = 0;
  const EpisodeResult still = run_episode(runner, zero, rules, w, 180);
  rules.fall_margin_steps = 200;
  EXPECT_EQ(run_episode(runner, zero, rules, w, 180).fitness, still.fitness);
}

}  // namespace
}  // namespace evoloco
