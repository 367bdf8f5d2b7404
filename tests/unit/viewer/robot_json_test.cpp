#include "viewer/robot_json.h"

#include <gtest/gtest.h>

#include <set>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

class RobotJson : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::load(testing::source_path("config/robots/anymal.ini"));
  nlohmann::json robot = robot_json(model);
};

TEST_F(RobotJson, DrawsEveryLinkOfTheUrdf) {
  // anymal.urdf: the trunk and hip, thigh, shank, foot per leg.
  ASSERT_EQ(robot.at("links").size(), 17u);
  EXPECT_EQ(drawn_link_count(robot), 17);
  for (const auto& l : robot.at("links")) {
    EXPECT_FALSE(l.at("geometry").empty()) << l.at("name");
  }
}

TEST_F(RobotJson, UsesTheUrdfGeometryAndBonesWhereThereIsNone) {
  for (const auto& l : robot.at("links")) {
    const auto name = l.at("name").get<std::string>();
    const auto& g = l.at("geometry").at(0);
    if (name == "base") {
      EXPECT_EQ(g.at("type"), "box");
      EXPECT_EQ(g.at("source"), "collision");
      EXPECT_DOUBLE_EQ(g.at("size").at(0).get<double>(), 0.531);
    } else if (name.ends_with("_FOOT")) {
      EXPECT_EQ(g.at("type"), "sphere");
      EXPECT_DOUBLE_EQ(g.at("radius").get<double>(), 0.031);
    } else {
      EXPECT_EQ(g.at("type"), "bone") << name;
      EXPECT_EQ(g.at("source"), "kinematic");
    }
  }
  // The LF thigh's bone ends at the LF_KFE joint origin.
  for (const auto& l : robot.at("links")) {
    if (l.at("name") != "LF_THIGH") continue;
    const auto to = l.at("geometry").at(0).at("to");
    EXPECT_DOUBLE_EQ(to.at(1).get<double>(), 0.109);
    EXPECT_DOUBLE_EQ(to.at(2).get<double>(), -0.25);
  }
}

TEST_F(RobotJson, JointsCarryTheMessageOrderIndex) {
  const auto names = model.joint_names();
  std::set<int> indices;
  int fixed = 0;
  for (const auto& j : robot.at("joints")) {
    const int index = j.at("index");
    if (j.at("type") == "fixed") {
      EXPECT_EQ(index, -1);
      ++fixed;
      continue;
    }
    EXPECT_EQ(j.at("type"), "revolute");
    ASSERT_GE(index, 0);
    EXPECT_EQ(names.at(index), j.at("name").get<std::string>());
    indices.insert(index);
  }
  EXPECT_EQ(fixed, 4);  // the feet
  EXPECT_EQ(indices.size(), 12u);
  EXPECT_EQ(robot.at("feet").size(), 4u);
  EXPECT_EQ(robot.at("trunk"), "base");
  EXPECT_DOUBLE_EQ(robot.at("trunk_box").at(2).get<double>(), 0.24);
}

TEST(RobotJsonUrdf, CylindersMeshesAndVisualsAreDescribed) {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="r">
  <link name="trunk">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><cylinder radius="0.1" length="0.4"/></geometry>
      <material name="red"><color rgba="1 0 0 0.5"/></material></visual>
    <collision><geometry><box size="1 1 1"/></geometry></collision>
  </link>
  <link name="leg">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><mesh filename="package://x/leg.stl" scale="2 2 2"/></geometry></visual>
  </link>
  <link name="foot">
    <inertial><mass value="0.1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="hip" type="revolute"><parent link="trunk"/><child link="leg"/>
    <origin xyz="0 0 -0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="ankle" type="fixed"><parent link="leg"/><child link="foot"/><origin xyz="0 0 -0.3"/></joint>
</robot>)";
  const auto m = RobotModel::from_urdf_string(urdf, "trunk", {"foot"}, {0.0});
  const auto j = robot_json(m);
  for (const auto& l : j.at("links")) {
    const auto& g = l.at("geometry");
    if (l.at("name") == "trunk") {
      ASSERT_EQ(g.size(), 1u);  // the visual wins over the collision
      EXPECT_EQ(g[0].at("type"), "cylinder");
      EXPECT_EQ(g[0].at("rgba").at(3), 0.5);
    } else if (l.at("name") == "leg") {
      EXPECT_EQ(g[0].at("type"), "mesh");
      EXPECT_EQ(g[0].at("filename"), "package://x/leg.stl");
    }
  }
  EXPECT_EQ(drawn_link_count(j), 3);
  // The SRBD ghost takes the size of the trunk's box collision.
  EXPECT_DOUBLE_EQ(j.at("trunk_box").at(0).get<double>(), 1.0);
}

}  // namespace
}  // namespace evoloco
