#include "simulator/ode_world.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

RobotModel anymal() {
  return RobotModel::load(testing::source_path("config/robots/anymal.ini"));
}

TEST(OdeWorld, BuildsOneBodyPerMovingLinkWithTheUrdfMass) {
  const RobotModel robot = anymal();
  const OdeWorld world(robot, WorldParams{});
  EXPECT_EQ(world.num_bodies(), 1 + robot.num_joints());  // feet are merged into the shanks
  EXPECT_EQ(world.num_joints(), robot.num_joints());
  EXPECT_EQ(world.num_feet(), robot.num_legs());
  EXPECT_NEAR(world.total_mass(), robot.srbd_parameters().mass, 1e-9);
  EXPECT_TRUE(world.warnings().empty());
}

TEST(OdeWorld, ResetPoseGivesUrdfJointAnglesAndFootPositions) {
  const RobotModel robot = anymal();
  OdeWorld world(robot, WorldParams{});
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(robot.num_joints());
    for (int i = 0; i < q.size(); ++i) {
      const auto& j = robot.joints()[i];
      q[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
    }
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() << 0.3, -0.2, 0.8;
    base.rotate(Eigen::AngleAxisd(0.4 * trial, Eigen::Vector3d(1, 2, 3).normalized()));
    world.reset(base, q);
    Eigen::VectorXd q_read;
    world.joint_positions(q_read);
    EXPECT_LT((q_read - q).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    EXPECT_TRUE(world.base_pose_world().isApprox(base, 1e-9));
    const auto feet_body = robot.foot_positions_body(q);
    for (int f = 0; f < world.num_feet(); ++f) {
      EXPECT_LT((world.foot_position_world(f) - base * feet_body[f]).norm(), 1e-9) << f;
    }
  }
}

TEST(OdeWorld, PositiveTorqueTurnsTheJointPositively) {
  const RobotModel robot = anymal();
  WorldParams p;
  p.gravity_world.setZero();
  OdeWorld world(robot, p);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 1.0;
  for (int j = 0; j < robot.num_joints(); ++j) {
    world.reset(base, robot.nominal_q());
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(robot.num_joints());
    tau[j] = 0.5;
    world.set_joint_torques(tau);
    for (int k = 0; k < 10; ++k) world.step();
    Eigen::VectorXd q, qd;
    world.joint_positions(q);
    world.joint_velocities(qd);
    EXPECT_GT(qd[j], 0) << robot.joints()[j].name;
    EXPECT_GT(q[j], robot.nominal_q()[j]) << robot.joints()[j].name;
  }
}

TEST(OdeWorld, FreeFallFollowsGravityWithoutContacts) {
  const RobotModel robot = anymal();
  OdeWorld world(robot, WorldParams{});
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 5.0;
  world.reset(base, robot.nominal_q());
  for (int k = 0; k < 100; ++k) world.step();
  // Semi-implicit Euler: v = -g t exactly; z drops g dt^2 n (n+1) / 2.
  EXPECT_NEAR(world.base_linvel_world().z(), -9.81 * 0.1, 1e-6);
  EXPECT_NEAR(world.base_pose_world().translation().z(), 5.0 - 9.81 * 1e-6 * 100 * 101 / 2, 1e-6);
  for (int f = 0; f < world.num_feet(); ++f) EXPECT_FALSE(world.foot_contact(f));
}

// A one-leg robot to break in different ways.
std::string leg_urdf(const std::string& thigh_inertial, const std::string& foot_collision,
                     const std::string& knee_type = "revolute", const std::string& extra = "") {
  return R"(<?xml version="1.0"?><robot name="oneleg">
  <link name="base"><inertial><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><geometry><box size="0.3 0.2 0.1"/></geometry></collision></link>
  <link name="thigh">)" +
         thigh_inertial + R"(</link>
  <link name="foot"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>)" +
         foot_collision + R"(</link>
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="10"/></joint>
  <joint name="knee" type=")" +
         knee_type + R"("><parent link="thigh"/><child link="foot"/>
    <origin xyz="0 0 -0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="10"/></joint>
  )" + extra +
         "</robot>";
}
const std::string kInertial =
    R"(<inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>)";
const std::string kSphere =
    R"(<collision><geometry><sphere radius="0.02"/></geometry></collision>)";

std::string build_error(const std::string& urdf) {
  try {
    const RobotModel robot = RobotModel::from_urdf_string(urdf, "base", {"foot"}, {0, 0}, "x.urdf");
    const OdeWorld world(robot, WorldParams{});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(OdeWorld, AnotherUrdfBuildsAnotherWorld) {
  EXPECT_EQ(build_error(leg_urdf(kInertial, kSphere)), "");
  const RobotModel robot =
      RobotModel::from_urdf_string(leg_urdf(kInertial, kSphere), "base", {"foot"}, {0.2, -0.3});
  OdeWorld world(robot, WorldParams{});
  EXPECT_EQ(world.num_bodies(), 3);
  EXPECT_NEAR(world.total_mass(), 5.6, 1e-12);
}

TEST(OdeWorld, BadUrdfsGiveErrorsNamingTheProblem) {
  const std::string massless = build_error(leg_urdf("", kSphere));
  EXPECT_NE(massless.find("link 'thigh'"), std::string::npos) << massless;
  EXPECT_NE(massless.find("no mass"), std::string::npos) << massless;

  const std::string no_sphere = build_error(leg_urdf(kInertial, ""));
  EXPECT_NE(no_sphere.find("foot link 'foot' has no sphere"), std::string::npos) << no_sphere;

  const std::string tail = build_error(leg_urdf(
      kInertial, kSphere, "revolute",
      R"(<link name="tail">)" + kInertial + R"(</link><joint name="tail_joint" type="continuous">
      <parent link="base"/><child link="tail"/><axis xyz="0 0 1"/></joint>)"));
  EXPECT_NE(tail.find("joint 'tail_joint' moves but is not on a leg"), std::string::npos) << tail;

  const std::string slider = build_error(leg_urdf(
      kInertial, kSphere, "revolute",
      R"(<link name="slide">)" + kInertial + R"(</link><joint name="slide_joint" type="prismatic">
      <parent link="base"/><child link="slide"/><axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>)"));
  EXPECT_NE(slider.find("slide_joint"), std::string::npos) << slider;
}

}  // namespace
}  // namespace evoloco
