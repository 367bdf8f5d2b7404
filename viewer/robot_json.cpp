#include "viewer/robot_json.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>

namespace evoloco {
namespace {

using nlohmann::json;

json xyz(const urdf::Vector3& v) {
  return json::array({v.x, v.y, v.z});
}
json quat(const urdf::Rotation& r) {
  return json::array({r.w, r.x, r.y, r.z});
}

// One geometry entry, or null for a geometry the page cannot draw.
json geometry_json(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin, const char* source) {
  if (!g) return nullptr;
  json out{{"xyz", xyz(origin.position)}, {"quat", quat(origin.rotation)}, {"source", source}};
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      out["type"] = "box";
      out["size"] = xyz(b.dim);
      break;
    }
    case urdf::Geometry::SPHERE:
      out["type"] = "sphere";
      out["radius"] = static_cast<const urdf::Sphere&>(*g).radius;
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      out["type"] = "cylinder";  // along the z axis of its origin, as in URDF
      out["radius"] = c.radius;
      out["length"] = c.length;
      break;
    }
    case urdf::Geometry::MESH: {
      // No mesh loader in the page: it draws the mesh's scale box as a stand-in.
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      out["type"] = "mesh";
      out["filename"] = m.filename;
      out["scale"] = xyz(m.scale);
      break;
    }
    default:
      return nullptr;
  }
  return out;
}

}  // namespace

json robot_json(const RobotModel& model) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(model.urdf_xml());
  if (!urdf) throw RobotModelError("robot_json: the URDF of '" + model.name() + "' does not parse");

  // Links and joints sorted by name: urdfdom keeps them in maps, and the page needs no order.
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  std::sort(links.begin(), links.end(),
            [](const auto& a, const auto& b) { return a->name < b->name; });

  json jlinks = json::array();
  for (const auto& link : links) {
    json geometry = json::array();
    for (const auto& v : link->visual_array) {
      if (v) {
        json g = geometry_json(v->geometry, v->origin, "visual");
        if (!g.is_null()) {
          if (v->material) {
            const auto& c = v->material->color;
            g["rgba"] = json::array({c.r, c.g, c.b, c.a});
          }
          geometry.push_back(std::move(g));
        }
      }
    }
    if (geometry.empty()) {
      for (const auto& c : link->collision_array) {
        if (c) {
          json g = geometry_json(c->geometry, c->origin, "collision");
          if (!g.is_null()) geometry.push_back(std::move(g));
        }
      }
    }
    if (geometry.empty()) {
      for (const auto& child : link->child_joints) {
        const auto& p = child->parent_to_joint_origin_transform.position;
        geometry.push_back({{"type", "bone"},
                            {"to", xyz(p)},
                            {"radius", 0.022},
                            {"xyz", json::array({0, 0, 0})},
                            {"quat", json::array({1, 0, 0, 0})},
                            {"source", "kinematic"}});
      }
    }
    jlinks.push_back({{"name", link->name}, {"geometry", std::move(geometry)}});
  }

  std::vector<std::string> joint_names;
  for (const auto& [name, joint] : urdf->joints_) joint_names.push_back(name);  // map: sorted
  json jjoints = json::array();
  for (const auto& name : joint_names) {
    const auto& j = *urdf->joints_.at(name);
    const char* type = "fixed";
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
        type = "revolute";
        break;
      case urdf::Joint::CONTINUOUS:
        type = "continuous";
        break;
      case urdf::Joint::PRISMATIC:
        type = "prismatic";
        break;
      case urdf::Joint::FLOATING:
        type = "floating";
        break;
      case urdf::Joint::PLANAR:
        type = "planar";
        break;
      default:
        break;
    }
    int index = -1;
    const auto names = model.joint_names();
    if (const auto it = std::find(names.begin(), names.end(), name); it != names.end()) {
      index = static_cast<int>(it - names.begin());
    }
    jjoints.push_back({{"name", name},
                       {"type", type},
                       {"parent", j.parent_link_name},
                       {"child", j.child_link_name},
                       {"xyz", xyz(j.parent_to_joint_origin_transform.position)},
                       {"quat", quat(j.parent_to_joint_origin_transform.rotation)},
                       {"axis", xyz(j.axis)},
                       {"index", index}});
  }

  // The SRBD ghost: the trunk's own box when it has one, else a box of ANYmal's proportions.
  json trunk_box = json::array({0.5, 0.27, 0.24});
  if (const auto trunk = urdf->getLink(model.trunk_link())) {
    for (const auto& c : trunk->collision_array) {
      if (c && c->geometry && c->geometry->type == urdf::Geometry::BOX) {
        trunk_box = xyz(static_cast<const urdf::Box&>(*c->geometry).dim);
        break;
      }
    }
  }
  return {{"name", model.name()},
          {"trunk", model.trunk_link()},
          {"feet", model.foot_names()},
          {"joint_names", model.joint_names()},
          {"links", std::move(jlinks)},
          {"joints", std::move(jjoints)},
          {"trunk_box", std::move(trunk_box)}};
}

int drawn_link_count(const nlohmann::json& robot) {
  int n = 0;
  for (const auto& l : robot.at("links")) n += l.at("geometry").empty() ? 0 : 1;
  return n;
}

}  // namespace evoloco
