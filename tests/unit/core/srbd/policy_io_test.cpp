// The SRBD/policy contract of core/srbd/policy_io.h: the layout the runner writes and the
// shapes every module derives from it.
#include "core/srbd/policy_io.h"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "core/config/config.h"
#include "core/policy/policy.h"
#include "core/robot/robot_model.h"
#include "core/srbd/policy_runner.h"

namespace evoloco {
namespace {

TEST(PolicyIo, LayoutCoversEveryInputOnce) {
  for (int n = 1; n <= kMaxFeet; ++n) {
    std::set<int> used;
    for (int k = 0; k < 3; ++k) {
      used.insert(kPolicyInputVelocity + k);
      used.insert(kPolicyInputEuler + k);
      used.insert(kPolicyInputOmega + k);
    }
    used.insert(kPolicyInputHeight);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) used.insert(policy_input_foot_offset(i) + k);
      used.insert(policy_input_phase(n, i));
    }
    EXPECT_EQ(static_cast<int>(used.size()), policy_num_inputs(n)) << n;
    EXPECT_EQ(*used.begin(), 0);
    EXPECT_EQ(*used.rbegin(), policy_num_inputs(n) - 1);
    EXPECT_EQ(policy_input_phase(n, 0), policy_num_measured_inputs(n));
    const PolicyShape shape = PolicyShape::for_feet(n);
    EXPECT_EQ(shape.num_inputs, policy_num_inputs(n));
    EXPECT_EQ(shape.num_outputs, policy_num_outputs(n));
    EXPECT_EQ(policy_output(n - 1, 2), policy_num_outputs(n) - 1);
  }
  EXPECT_EQ(policy_num_inputs(4), 26);  // the paper's 26-5-12
  EXPECT_EQ(policy_num_outputs(4), 12);
  EXPECT_EQ(kMaxPolicyInputs, policy_num_inputs(kMaxFeet));
}

TEST(PolicyIo, RunnerWritesTheNamedSlots) {
  const auto robot = RobotModel::load(resolve_project_path("config/robots/anymal.ini"));
  const SrbdModel model(SrbdModelParameters::from_robot(robot.srbd_parameters(), {}), Gait::trot());
  const PolicyRunner runner(model, {});
  SrbdState s = model.initial_state();
  s.p_world.z() += 0.03;
  s.v_world = Eigen::Vector3d(0.1, 0.2, 0.3);
  s.omega_body = Eigen::Vector3d(-0.4, 0.5, -0.6);
  s.feet[2].position_world.x() += 0.02;
  const int n = model.num_feet();
  std::vector<double> in(static_cast<size_t>(policy_num_inputs(n)));
  runner.inputs(s, in);
  EXPECT_NEAR(in[kPolicyInputHeight], 0.03, 1e-12);
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(in[kPolicyInputVelocity + k], s.v_world[k]);
    EXPECT_DOUBLE_EQ(in[kPolicyInputOmega + k], s.omega_body[k]);
  }
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = model.foot_offset_body(s, i);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(in[policy_input_foot_offset(i) + k], r[k]);
    const int T = model.gait().cycle_steps;
    EXPECT_DOUBLE_EQ(in[policy_input_phase(n, i)], static_cast<double>(s.feet[i].phase % T) / T);
  }
  EXPECT_NEAR(in[policy_input_foot_offset(2)], 0.02, 1e-12);  // level body: body x = world x
}

TEST(PolicyIo, ModelDefaultsToStandardGravity) {
  EXPECT_EQ(SrbdOptions{}.gravity, kStandardGravity);
  EXPECT_EQ(kStandardGravity, 9.81);
}

}  // namespace
}  // namespace evoloco
