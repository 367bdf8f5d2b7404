// The policy network's flat parameter layout and the force mapping.
#include "core/policy/policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/config/config.h"
#include "core/robot/robot_model.h"
#include "core/srbd/policy_runner.h"

namespace evoloco {
namespace {

TEST(Policy, ShapeOfThePaper) {
  const auto s = PolicyShape::for_feet(4);
  EXPECT_EQ(s.num_inputs, 26);
  EXPECT_EQ(s.num_hidden, 5);
  EXPECT_EQ(s.num_outputs, 12);
  EXPECT_EQ(s.num_params(), 5 * 27 + 12 * 6);
}

TEST(Policy, FlatLayoutW1B1W2B2) {
  const PolicyShape s{3, 2, 2};
  std::vector<float> p(s.num_params(), 0.0f);
  ASSERT_EQ(p.size(), 2u * 4 + 2u * 3);
  // W1[1][2] = 1 (hidden 1 reads input 2), b1[0] = 0.5, W2[0][1] = 2, b2[1] = -0.3.
  p[1 * 3 + 2] = 1.0f;
  p[6 + 0] = 0.5f;
  p[8 + 0 * 2 + 1] = 2.0f;
  p[12 + 1] = -0.3f;
  const std::vector<double> in{0.1, 0.2, 0.7};
  std::vector<double> out(2);
  policy_forward(s, p, in, out);
  // hidden = (tanh(0.5), tanh(0.7)); out0 = tanh(0 * h0 + 2 * h1).
  EXPECT_NEAR(out[0], std::tanh(2.0 * std::tanh(0.7)), 1e-6);
  EXPECT_NEAR(out[1], std::tanh(-0.3), 1e-6);
}

TEST(PolicyRunner, InputsAndGravityCompensatingForces) {
  const auto robot = RobotModel::load(resolve_project_path("config/robots/anymal.ini"));
  SrbdModel model(SrbdModelParameters::from_robot(robot.srbd_parameters(), {}), Gait::trot());
  PolicyRunner runner(model, {0.5, 0.3});  // no stabilisers
  const auto& p = model.parameters();
  // Baseline: m g T / (n (T - T_swing)) per stance foot.
  EXPECT_NEAR(runner.baseline_normal_force(), p.mass * 9.81 * 60 / (4 * 35.0), 1e-9);
  SrbdState s = model.initial_state();
  std::vector<double> in(26);
  runner.inputs(s, in);
  for (int k = 0; k < 22; ++k) EXPECT_NEAR(in[k], 0.0, 1e-12) << k;  // at rest, nominal
  EXPECT_NEAR(in[22], 0.0, 1e-12);                                   // LF phase 0
  EXPECT_NEAR(in[23], 25.0 / 60, 1e-12);                             // RF phase 25
  // Outputs at the extremes stay inside (1 +- residual) F0 and 0.3 mu of the normal force,
  // expressed in the heading frame.
  s.R_world_body = so3_exp(Eigen::Vector3d(0, 0, M_PI / 2));
  std::vector<double> out(12, 1.0);
  FootForces f;
  runner.forces_from_outputs(s, out, f);
  const double f0 = runner.baseline_normal_force();
  EXPECT_NEAR(f[0].z(), 1.5 * f0, 1e-9);
  // Yaw 90 degrees: heading x is world +y, heading y is world -x.
  EXPECT_NEAR(f[0].x(), -0.3 * 1.5 * f0, 1e-9);
  EXPECT_NEAR(f[0].y(), 0.3 * 1.5 * f0, 1e-9);
}

TEST(PolicyRunner, AttitudeStabiliserShiftsLoadThenPushesTangentially) {
  const auto robot = RobotModel::load(resolve_project_path("config/robots/anymal.ini"));
  for (const Gait& gait : {Gait::jump(), Gait::trot()}) {
    SrbdModel model(SrbdModelParameters::from_robot(robot.srbd_parameters(), {}), gait);
    ForceMapping m;
    m.attitude_kp = 300;
    m.attitude_vertical = true;
    PolicyRunner runner(model, m);
    SrbdState s = model.initial_state();  // jump: 4 feet in stance; trot: one diagonal pair
    s.R_world_body = so3_exp(Eigen::Vector3d(0.1, -0.05, 0));
    std::vector<double> out(12, 0.0);
    FootForces f;
    runner.forces_from_outputs(s, out, f);
    const Eigen::Vector3d tilt = Eigen::Vector3d::UnitZ().cross(s.R_world_body.col(2));
    const Eigen::Vector2d want = -300 * tilt.head<2>();
    Eigen::Vector3d torque = Eigen::Vector3d::Zero(), total = Eigen::Vector3d::Zero();
    double sum_dfz = 0;
    int stance = 0;
    for (int i = 0; i < 4; ++i) {
      if (!s.feet[i].stance) continue;
      ++stance;
      const Eigen::Vector3d df = f[i] - Eigen::Vector3d(0, 0, runner.baseline_normal_force());
      torque += (s.feet[i].position_world - s.p_world).cross(df);
      total += df;
      sum_dfz += df.z();
    }
    EXPECT_NEAR(sum_dfz, 0.0, 1e-9) << gait.name << ": load shift changes the total";
    EXPECT_NEAR(torque.x(), want.x(), 0.02 * want.norm()) << gait.name;
    EXPECT_NEAR(torque.y(), want.y(), 0.02 * want.norm()) << gait.name;
    if (stance == 4) {  // four feet: almost all by load shifting, little tangential push
      EXPECT_LT(total.head<2>().norm(), 0.05 * want.norm() / 0.46) << gait.name;
    }
  }
}

}  // namespace
}  // namespace evoloco
