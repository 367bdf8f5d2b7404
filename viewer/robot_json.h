#pragma once
// The robot as the page draws it, as JSON: every URDF link with its geometry and every joint
// with its origin, axis and the index of its angle in the messages' joint order.
//
//   const nlohmann::json robot = robot_json(RobotModel::load("config/robots/anymal.ini"));
//
// {"name", "trunk", "feet": [...], "joint_names": [...robot order...],
//  "links": [{"name", "geometry": [{"type": "box"|"sphere"|"cylinder"|"mesh"|"bone", ...,
//             "xyz": [m], "quat": [w, x, y, z], "source": "visual"|"collision"|"kinematic"}]}],
//  "joints": [{"name", "type", "parent", "child", "xyz", "quat", "axis", "index"}],
//  "trunk_box": [x, y, z]}   (m, the trunk's box, drawn as the SRBD ghost)
//
// A link with visual geometry is drawn with it, else with its collision geometry. A link with
// neither (the simplified ANYmal's hips, thighs and shanks) gets one "bone" per child joint: a
// rod of "radius" from the link origin to the child joint's origin ("to", link frame), so every
// link of the kinematic tree is drawn.
#include <nlohmann/json.hpp>

#include "core/robot/robot_model.h"

namespace evoloco {

/// The robot JSON above; throws RobotModelError when the model's URDF does not parse.
nlohmann::json robot_json(const RobotModel& model);

/// The number of links robot_json draws (links with at least one geometry).
int drawn_link_count(const nlohmann::json& robot);

}  // namespace evoloco
