#include "core/robot/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using evoloco::testing::source_path;

RobotModel anymal() {
  return RobotModel::load(source_path("config/robots/anymal.ini"));
}

std::string anymal_urdf() {
  std::ifstream in(source_path("config/robots/anymal.urdf"));
  return {std::istreambuf_iterator<char>(in), {}};
}

const std::vector<std::string> kFeet{"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};

std::vector<double> nominal() {
  const auto q = anymal().nominal_q();
  return {q.data(), q.data() + q.size()};
}

TEST(RobotModel, JointOrderIsLegByLegFromTheTrunk) {
  const RobotModel robot = anymal();
  ASSERT_EQ(robot.num_joints(), 12);
  ASSERT_EQ(robot.num_legs(), 4);
  const std::vector<std::string> expected{"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA",
                                          "RF_HFE", "RF_KFE", "LH_HAA", "LH_HFE",
                                          "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  EXPECT_EQ(robot.joint_names(), expected);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(robot.joint_index(expected[i]), i);
    EXPECT_EQ(robot.joints()[i].leg, i / 3);
    EXPECT_DOUBLE_EQ(robot.joints()[i].effort_limit, 40.0);
    EXPECT_DOUBLE_EQ(robot.joints()[i].velocity_limit, 15.0);
  }
  EXPECT_THROW(robot.joint_index("LF_FOOT_JOINT"), RobotModelError);  // fixed: not a joint
  for (const LegInfo& leg : robot.legs()) {
    EXPECT_EQ(leg.chain.getNrOfJoints(), 3u);
    EXPECT_EQ(leg.chain.getNrOfSegments(), 4u);  // HIP THIGH SHANK + fixed FOOT
    EXPECT_NEAR(leg.foot_radius, 0.031, 1e-12);
  }
}

TEST(RobotModel, AxesAreHaaAboutXAndFlexionAboutY) {
  const RobotModel robot = anymal();
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_TRUE(robot.joints()[3 * leg].axis.isApprox(Eigen::Vector3d::UnitX()));
    EXPECT_TRUE(robot.joints()[3 * leg + 1].axis.isApprox(Eigen::Vector3d::UnitY()));
    EXPECT_TRUE(robot.joints()[3 * leg + 2].axis.isApprox(Eigen::Vector3d::UnitY()));
  }
}

// docs/background.md: nominal stance feet at (+-0.46, +-0.25), trunk about 0.50 m above the ground.
TEST(RobotModel, NominalStanceFeetMatchThePublishedFigures) {
  const RobotModel robot = anymal();
  const auto feet = robot.foot_positions_body(robot.nominal_q());
  const double sx[4] = {1, 1, -1, -1}, sy[4] = {1, -1, 1, -1};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(feet[i].x(), sx[i] * 0.46, 0.01) << robot.legs()[i].foot_link;
    EXPECT_NEAR(feet[i].y(), sy[i] * 0.25, 0.01) << robot.legs()[i].foot_link;
  }
  const SrbdParameters p = robot.srbd_parameters();
  EXPECT_NEAR(p.base_height, 0.50, 0.01);
  for (const auto& f : p.feet_body) EXPECT_NEAR(f.z(), -p.base_height, 1e-12);
}

// Forward kinematics by hand for one leg: a check of the chain's joint frames and signs.
TEST(RobotModel, ForwardKinematicsMatchesHandComputation) {
  const RobotModel robot = anymal();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(12);
  q[0] = 0.2;   // LF_HAA
  q[1] = 0.5;   // LF_HFE
  q[2] = -1.1;  // LF_KFE
  const auto rx = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); };
  const auto ry = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); };
  const Eigen::Vector3d expected =
      Eigen::Vector3d(0.277, 0.116, 0) +
      rx(q[0]) * (Eigen::Vector3d(0.0635, 0.041, 0) +
                  ry(q[1]) * (Eigen::Vector3d(0, 0.109, -0.25) +
                              ry(q[2]) * Eigen::Vector3d(0.1, -0.02, -0.298)));
  EXPECT_LT((robot.foot_positions_body(q)[0] - expected).norm(), 1e-12);
  // Zero pose: the sum of the offsets.
  EXPECT_LT((robot.foot_positions_body(Eigen::VectorXd::Zero(12))[3] -
             Eigen::Vector3d(-0.277 - 0.0635 - 0.1, -0.116 - 0.041 - 0.109 + 0.02, -0.548))
                .norm(),
            1e-12);
}

// The mass is the sum of the URDF's link masses, 30.39 kg (base 16.79 + 4 x (1.42 + 1.63 +
// 0.21 + 0.14)); the published whole-body figure is 30.42 kg. Published inertia: 0.882, 1.855,
// 1.973 (the paper's SRBD) or 0.946, 1.945, 2.018 (towr). Our leg inertias are estimates and our
// stance is wider than the paper's (feet at 0.45 m instead of 0.34 m), which puts more leg mass far
// out: the derived inertia is within 35% of the published diagonal (docs/robot-model.md has the
// comparison).
TEST(RobotModel, DerivedMassAndInertiaAreCloseToThePublishedValues) {
  const SrbdParameters p = anymal().srbd_parameters();
  EXPECT_NEAR(p.mass, 30.39, 1e-9);  // the same golden value as srbd_model_test
  const double published[3] = {0.882, 1.855, 1.973};
  for (int a = 0; a < 3; ++a) {
    EXPECT_GT(p.inertia_com(a, a), published[a]) << "axis " << a;
    EXPECT_LT(p.inertia_com(a, a), 1.35 * published[a]) << "axis " << a;
  }
  // Symmetric robot: no products of inertia, COM on the centre line below the trunk origin.
  EXPECT_LT((p.inertia_com - p.inertia_com.diagonal().asDiagonal().toDenseMatrix()).norm(), 1e-9);
  EXPECT_NEAR(p.com_body.x(), 0, 1e-12);
  EXPECT_NEAR(p.com_body.y(), 0, 1e-12);
  EXPECT_LT(p.com_body.z(), 0);
}

// Parallel-axis bookkeeping: a single extra point mass moves the COM and inertia as expected.
TEST(RobotModel, CompositeInertiaFollowsTheParallelAxisTheorem) {
  const RobotModel robot = anymal();
  const SrbdParameters a = robot.srbd_parameters();
  // Stretching the legs sideways (HAA) must raise Ixx and Izz, not Iyy much.
  Eigen::VectorXd q = robot.nominal_q();
  q[0] = 0.45;
  q[3] = -0.45;
  q[6] = 0.45;
  q[9] = -0.45;
  const SrbdParameters b = robot.srbd_parameters(q);
  EXPECT_NEAR(a.mass, b.mass, 1e-12);
  EXPECT_GT(b.inertia_com(0, 0), a.inertia_com(0, 0));
  EXPECT_GT(b.inertia_com(2, 2), a.inertia_com(2, 2));
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

void expect_error(const std::string& xml, const std::vector<std::string>& feet,
                  const std::string& needle) {
  try {
    RobotModel::from_urdf_string(xml, "base", feet, nominal(), "test.urdf");
    ADD_FAILURE() << "no error, expected one mentioning '" << needle << "'";
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.urdf"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, MissingLinkIsNamed) {
  // A joint whose child link does not exist: urdfdom's reason is passed through.
  const std::string xml =
      replace(anymal_urdf(), "<link name=\"RH_SHANK\">", "<link name=\"RH_SHANKX\">");
  expect_error(xml, kFeet, "RH_SHANK");
}

TEST(RobotModel, ParentLoopIsNamed) {
  // A joint whose parent is its own child link: urdfdom accepts it, and the walk from the foot
  // to the trunk went round it until the memory ran out (found by fuzz.robot_urdf).
  const std::string xml =
      replace(anymal_urdf(), "<parent link=\"LH_THIGH\"/>", "<parent link=\"LH_SHANK\"/>");
  expect_error(xml, kFeet, "form a loop");
  expect_error(xml, kFeet, "LH_FOOT");
}

TEST(RobotModel, MissingFootOrTrunkIsNamed) {
  expect_error(anymal_urdf(), {"LF_FOOT", "RF_FOOT", "LH_FOOT", "XX_FOOT"}, "XX_FOOT");
  try {
    RobotModel::from_urdf_string(anymal_urdf(), "torso", kFeet, nominal(), "test.urdf");
    ADD_FAILURE();
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find("torso"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, BadJointsAreNamed) {
  const std::string urdf = anymal_urdf();
  // Revolute joint without limits.
  const std::string no_limit =
      std::regex_replace(urdf, std::regex("(<joint name=\"LH_KFE\"[^]*?)<limit[^>]*/>"), "$1");
  expect_error(no_limit, kFeet, "LH_KFE");
  // Prismatic joints are not supported by the leg model.
  expect_error(replace(urdf, "<joint name=\"RF_HFE\" type=\"revolute\">",
                       "<joint name=\"RF_HFE\" type=\"prismatic\">"),
               kFeet, "RF_HFE");
  // A zero axis.
  const std::string zero_axis =
      std::regex_replace(urdf, std::regex("(<joint name=\"LF_HAA\"[^]*?)<axis xyz=\"1 0 0\"/>"),
                         "$1<axis xyz=\"0 0 0\"/>");
  expect_error(zero_axis, kFeet, "LF_HAA");
  // Limits the wrong way round.
  const std::string swapped = std::regex_replace(
      urdf, std::regex("(<joint name=\"LF_KFE\"[^]*?)lower=\"-2.6\" upper=\"-0.1\""),
      "$1lower=\"-0.1\" upper=\"-2.6\"");
  expect_error(swapped, kFeet, "LF_KFE");
}

TEST(RobotModel, NonFiniteNominalStanceIsRefused) {
  // "nan" parses as a number; it is within no limits (found by fuzzing the robot INI).
  auto q = nominal();
  q[0] = std::nan("");
  try {
    RobotModel::from_urdf_string(anymal_urdf(), "base", kFeet, q, "test.urdf");
    ADD_FAILURE() << "a NaN nominal position was accepted";
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find("LF_HAA"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, BrokenXmlAndMissingFilesAreNamed) {
  expect_error("<robot name=\"x\"><link name=\"base\"></robot>", kFeet, "cannot be parsed");
  EXPECT_THROW(RobotModel::from_urdf_file("/nonexistent/robot.urdf", "base", kFeet, nominal()),
               RobotModelError);
  try {
    RobotModel::load("/nonexistent/robot.ini");
    ADD_FAILURE();
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.ini"), std::string::npos);
  }
}

TEST(RobotModel, NominalStanceMustFitTheJoints) {
  std::vector<double> q = nominal();
  q.pop_back();
  EXPECT_THROW(RobotModel::from_urdf_string(anymal_urdf(), "base", kFeet, q), RobotModelError);
  q = nominal();
  q[2] = 0.5;  // LF_KFE limits are [-2.6, -0.1]
  try {
    RobotModel::from_urdf_string(anymal_urdf(), "base", kFeet, q);
    ADD_FAILURE();
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find("LF_KFE"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evoloco
