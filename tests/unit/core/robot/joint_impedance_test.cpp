// The joint impedance law of the hardware contract and its one torque-limit rule.
#include "core/robot/joint_impedance.h"

#include <gtest/gtest.h>

#include <cmath>

namespace evoloco {
namespace {

TEST(JointImpedance, SpringDamperWithFeedForward) {
  // tau_ff 1, kp 40 on 0.1 rad, kd 2 on -0.5 rad/s.
  EXPECT_DOUBLE_EQ(joint_impedance_torque(1.0, 40.0, 0.3, 0.2, 2.0, 0.0, 0.5),
                   1.0 + 40.0 * (0.3 - 0.2) + 2.0 * (0.0 - 0.5));
  EXPECT_DOUBLE_EQ(joint_impedance_torque(-3.0, 0.0, 9.0, -9.0, 0.0, 9.0, -9.0), -3.0);
}

TEST(JointImpedance, ClampIsSymmetricAndReported) {
  bool clamped = true;
  EXPECT_DOUBLE_EQ(clamp_joint_torque(12.0, 40.0, &clamped), 12.0);
  EXPECT_FALSE(clamped);
  EXPECT_DOUBLE_EQ(clamp_joint_torque(55.0, 40.0, &clamped), 40.0);
  EXPECT_TRUE(clamped);
  EXPECT_DOUBLE_EQ(clamp_joint_torque(-55.0, 40.0, &clamped), -40.0);
  EXPECT_TRUE(clamped);
  EXPECT_DOUBLE_EQ(clamp_joint_torque(40.0, 40.0, &clamped), 40.0);
  EXPECT_FALSE(clamped);  // at the limit is not beyond it
}

TEST(JointImpedance, ZeroLimitAllowsNoTorqueAndInfinityNoLimit) {
  bool clamped = false;
  EXPECT_EQ(clamp_joint_torque(5.0, 0.0, &clamped), 0.0);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(clamp_joint_torque(-5.0, -1.0), 0.0);  // a negative limit counts as 0
  EXPECT_EQ(clamp_joint_torque(5.0, std::nan("")), 0.0);
  EXPECT_DOUBLE_EQ(clamp_joint_torque(1e9, kNoTorqueLimit, &clamped), 1e9);
  EXPECT_FALSE(clamped);
}

TEST(JointImpedance, NonFiniteTorqueIsNotHidden) {
  bool clamped = true;
  EXPECT_TRUE(std::isnan(clamp_joint_torque(std::nan(""), 40.0, &clamped)));
  EXPECT_FALSE(clamped);
  EXPECT_EQ(clamp_joint_torque(INFINITY, 40.0, &clamped), 40.0);
  EXPECT_TRUE(clamped);
}

}  // namespace
}  // namespace evoloco
