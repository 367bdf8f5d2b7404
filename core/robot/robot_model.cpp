#include "core/robot/robot_model.h"

#include "core/config/option_error_text.h"
#include "core/robot/urdf_pose.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <boost/program_options.hpp>

#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>

namespace evoloco {
namespace fs = std::filesystem;

namespace {

// Collects urdfdom's console messages so that a parse failure can say what urdfdom said.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source) {
  static std::mutex mutex;  // console_bridge's handler is global
  const std::lock_guard<std::mutex> lock(mutex);
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    throw RobotModelError(
        "URDF '" + source + "' cannot be parsed: " +
        (handler.messages.empty() ? "not a valid URDF document" : handler.messages));
  }
  return model;
}

KDL::Frame to_kdl(const urdf::Pose& pose) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
      KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

// Link inertia in the link frame: mass, COM and rotational inertia about the COM.
struct LinkInertia {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

LinkInertia link_inertia(const urdf::Link& link) {
  LinkInertia out;
  if (!link.inertial) return out;
  const auto& in = *link.inertial;
  const Eigen::Isometry3d origin = to_isometry(in.origin);
  Eigen::Matrix3d i_urdf;
  i_urdf << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  out.mass = in.mass;
  out.com = origin.translation();
  out.inertia = origin.linear() * i_urdf * origin.linear().transpose();
  return out;
}

KDL::RigidBodyInertia to_kdl(const LinkInertia& li) {
  const Eigen::Matrix3d& i = li.inertia;
  return KDL::RigidBodyInertia(
      li.mass, KDL::Vector(li.com.x(), li.com.y(), li.com.z()),
      KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)));
}

bool is_moving(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS;
}

Eigen::Vector3d axis_of(const urdf::Joint& j) {
  return {j.axis.x, j.axis.y, j.axis.z};
}

double sphere_radius(const urdf::Link& link) {
  if (link.collision && link.collision->geometry &&
      link.collision->geometry->type == urdf::Geometry::SPHERE) {
    return static_cast<const urdf::Sphere&>(*link.collision->geometry).radius;
  }
  return 0;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw RobotModelError("URDF file '" + path.string() + "' cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

RobotModel RobotModel::load(const fs::path& robot_ini) {
  namespace po = boost::program_options;
  std::ifstream in(robot_ini);
  if (!in) throw RobotModelError("robot file '" + robot_ini.string() + "' cannot be read");
  po::options_description desc;
  desc.add_options()("robot.urdf", po::value<std::string>()->required())(
      "robot.trunk", po::value<std::string>()->required())(
      "robot.feet", po::value<std::string>()->required())("robot.nominal_q",
                                                          po::value<std::string>()->required());
  po::variables_map vm;
  try {
    po::store(po::parse_config_file(in, desc, false), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw RobotModelError("robot file '" + robot_ini.string() + "': " + option_error_text(e));
  }
  std::vector<std::string> feet;
  {
    std::istringstream s(vm["robot.feet"].as<std::string>());
    for (std::string f; s >> f;) feet.push_back(f);
  }
  std::vector<double> q;
  {
    std::istringstream s(vm["robot.nominal_q"].as<std::string>());
    for (std::string tok; s >> tok;) {
      try {
        q.push_back(std::stod(tok));
      } catch (const std::exception&) {
        throw RobotModelError("robot file '" + robot_ini.string() + "': robot.nominal_q has '" +
                              tok + "', not a number");
      }
    }
  }
  fs::path urdf = vm["robot.urdf"].as<std::string>();
  if (urdf.is_relative()) urdf = robot_ini.parent_path() / urdf;
  return from_urdf_file(urdf, vm["robot.trunk"].as<std::string>(), feet, q);
}

RobotModel RobotModel::from_urdf_file(const fs::path& urdf, const std::string& trunk,
                                      const std::vector<std::string>& feet,
                                      const std::vector<double>& nominal_q) {
  RobotModel model = from_urdf_string(read_file(urdf), trunk, feet, nominal_q, urdf.string());
  model.urdf_path_ = urdf;
  return model;
}

namespace {

// Errors of one URDF, named after its source.
struct UrdfFail {
  const std::string& source;
  [[noreturn]] void operator()(const std::string& what) const {
    throw RobotModelError("URDF '" + source + "': " + what);
  }
};

// The links from a foot up to (not including) the trunk, foot first. A hostile URDF can give
// urdfdom a parent loop (found by fuzz.robot_urdf: the walk never ended and ran out of memory),
// so a path longer than the model's link count is refused as one.
std::vector<urdf::LinkConstSharedPtr> path_to_trunk(const urdf::LinkConstSharedPtr& foot_link,
                                                    const std::string& trunk, size_t num_links,
                                                    const UrdfFail& fail) {
  std::vector<urdf::LinkConstSharedPtr> path;
  for (auto link = foot_link; link->name != trunk; link = link->getParent()) {
    if (!link->getParent()) {
      fail("foot link '" + foot_link->name + "' is not below trunk '" + trunk + "'");
    }
    if (path.size() >= num_links) {
      fail("the links above foot link '" + foot_link->name + "' form a loop (through '" +
           link->name + "')");
    }
    path.push_back(link);
  }
  return path;
}

// A moving joint's axis, limits and effort/velocity limits, checked.
JointInfo moving_joint_info(const urdf::Joint& j, const Eigen::Vector3d& unit_axis, int leg_index,
                            const UrdfFail& fail) {
  JointInfo info;
  info.name = j.name;
  info.leg = leg_index;
  info.axis = unit_axis;
  if (j.type == urdf::Joint::REVOLUTE) {
    if (!j.limits) fail("revolute joint '" + j.name + "' has no <limit>");
    info.lower = j.limits->lower;
    info.upper = j.limits->upper;
    if (!(info.lower < info.upper)) {
      fail("joint '" + j.name + "' has lower limit " + std::to_string(info.lower) +
           " not below upper " + std::to_string(info.upper));
    }
  } else {
    info.lower = -1e9;
    info.upper = 1e9;
  }
  info.velocity_limit = j.limits ? j.limits->velocity : 0;
  info.effort_limit = j.limits ? j.limits->effort : 0;
  if (!(info.effort_limit > 0)) fail("joint '" + j.name + "' has no positive effort limit");
  if (!(info.velocity_limit > 0)) fail("joint '" + j.name + "' has no positive velocity limit");
  return info;
}

}  // namespace

RobotModel RobotModel::from_urdf_string(const std::string& xml, const std::string& trunk,
                                        const std::vector<std::string>& feet,
                                        const std::vector<double>& nominal_q,
                                        const std::string& source) {
  const urdf::ModelInterfaceSharedPtr urdf = parse_urdf(xml, source);
  const UrdfFail fail{source};

  // The trunk.

  RobotModel m;
  m.name_ = urdf->getName();
  m.trunk_ = trunk;
  m.urdf_xml_ = xml;
  const urdf::LinkConstSharedPtr trunk_link = urdf->getLink(trunk);
  if (!trunk_link) fail("has no trunk link '" + trunk + "'");
  const LinkInertia trunk_in = link_inertia(*trunk_link);
  m.trunk_mass_ = trunk_in.mass;
  m.trunk_com_ = trunk_in.com;
  m.trunk_inertia_ = trunk_in.inertia;
  if (feet.empty()) fail("no feet given");

  // One KDL chain per leg, from the trunk down to its foot; joints in robot order.
  for (const std::string& foot : feet) {
    const urdf::LinkConstSharedPtr foot_link = urdf->getLink(foot);
    if (!foot_link) fail("has no foot link '" + foot + "'");
    const std::vector<urdf::LinkConstSharedPtr> path =
        path_to_trunk(foot_link, trunk, urdf->links_.size(), fail);
    LegInfo leg;
    leg.foot_link = foot;
    leg.foot_radius = sphere_radius(*foot_link);
    const int leg_index = static_cast<int>(m.legs_.size());
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const urdf::Link& link = **it;
      const urdf::Joint& j = *link.parent_joint;
      const KDL::Frame parent_to_joint = to_kdl(j.parent_to_joint_origin_transform);
      KDL::Joint kdl_joint(j.name, KDL::Joint::None);
      if (is_moving(j)) {
        const Eigen::Vector3d axis = axis_of(j);
        if (!(axis.norm() > 1e-9) || !axis.allFinite())
          fail("joint '" + j.name + "' has a zero axis");
        const Eigen::Vector3d a = axis.normalized();
        kdl_joint =
            KDL::Joint(j.name, parent_to_joint.p,
                       parent_to_joint.M * KDL::Vector(a.x(), a.y(), a.z()), KDL::Joint::RotAxis);
        const JointInfo info = moving_joint_info(j, a, leg_index, fail);
        if (m.joint_index_.count(j.name)) fail("joint '" + j.name + "' is in two legs");
        m.joint_index_[j.name] = static_cast<int>(m.joints_.size());
        leg.joints.push_back(static_cast<int>(m.joints_.size()));
        m.joints_.push_back(info);
      } else if (j.type != urdf::Joint::FIXED) {
        fail("joint '" + j.name + "' has a type other than revolute, continuous or fixed");
      }
      leg.chain.addSegment(
          KDL::Segment(link.name, kdl_joint, parent_to_joint, to_kdl(link_inertia(link))));
    }
    if (leg.joints.empty()) fail("foot '" + foot + "' has no moving joint above it");
    m.legs_.push_back(std::move(leg));
  }

  // The nominal stance, within the limits.
  if (static_cast<int>(nominal_q.size()) != m.num_joints()) {
    fail("nominal stance has " + std::to_string(nominal_q.size()) + " values for " +
         std::to_string(m.num_joints()) + " joints");
  }
  m.nominal_q_ = Eigen::Map<const Eigen::VectorXd>(nominal_q.data(), nominal_q.size());
  for (int i = 0; i < m.num_joints(); ++i) {
    const JointInfo& j = m.joints_[i];
    if (!(m.nominal_q_[i] >= j.lower && m.nominal_q_[i] <= j.upper)) {  // NaN too
      fail("nominal position " + std::to_string(m.nominal_q_[i]) + " of joint '" + j.name +
           "' is outside its limits");
    }
  }
  return m;
}

std::vector<std::string> RobotModel::joint_names() const {
  std::vector<std::string> names;
  for (const auto& j : joints_) names.push_back(j.name);
  return names;
}

std::vector<std::string> RobotModel::foot_names() const {
  std::vector<std::string> names;
  for (const auto& l : legs_) names.push_back(l.foot_link);
  return names;
}

int RobotModel::joint_index(const std::string& joint_name) const {
  const auto it = joint_index_.find(joint_name);
  if (it == joint_index_.end()) {
    throw RobotModelError("robot '" + name_ + "' has no moving joint '" + joint_name + "'");
  }
  return it->second;
}

// Walks a leg chain at q, calling visit(segment, pose of the segment tip in the trunk frame).
template <class Visit>
static void walk_chain(const LegInfo& leg, const Eigen::VectorXd& q, Visit&& visit) {
  KDL::Frame pose = KDL::Frame::Identity();
  int moving = 0;
  for (const KDL::Segment& shared : leg.chain.segments) {
    // KDL::Joint caches its last pose in mutable members: a copy keeps this const method safe
    // to call from several threads on one RobotModel.
    const KDL::Segment seg = shared;
    const double qj = seg.getJoint().getType() == KDL::Joint::None ? 0.0 : q[leg.joints[moving++]];
    pose = pose * seg.pose(qj);
    visit(seg, pose);
  }
}

std::vector<Eigen::Vector3d> RobotModel::foot_positions_body(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Vector3d> feet;
  for (const LegInfo& leg : legs_) {
    KDL::Frame tip;
    walk_chain(leg, q, [&](const KDL::Segment&, const KDL::Frame& pose) { tip = pose; });
    feet.emplace_back(tip.p.x(), tip.p.y(), tip.p.z());
  }
  return feet;
}

SrbdParameters RobotModel::srbd_parameters(const Eigen::VectorXd& q) const {
  struct Body {
    double mass;
    Eigen::Vector3d com;      // trunk frame
    Eigen::Matrix3d inertia;  // about its COM, trunk axes
  };
  std::vector<Body> bodies{{trunk_mass_, trunk_com_, trunk_inertia_}};
  for (const LegInfo& leg : legs_) {
    walk_chain(leg, q, [&](const KDL::Segment& seg, const KDL::Frame& pose) {
      const KDL::RigidBodyInertia& in = seg.getInertia();
      if (in.getMass() <= 0) return;
      const KDL::Vector com = pose * in.getCOG();
      // KDL stores the inertia about the segment origin: shift it to the COM, rotate to trunk.
      const KDL::RotationalInertia about_origin = in.getRotationalInertia();
      Eigen::Matrix3d i_origin = Eigen::Map<const Eigen::Matrix3d>(about_origin.data);
      const Eigen::Vector3d c(in.getCOG().x(), in.getCOG().y(), in.getCOG().z());
      const Eigen::Matrix3d i_com =
          i_origin -
          in.getMass() * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
      Eigen::Matrix3d r;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) r(a, b) = pose.M(a, b);
      bodies.push_back({in.getMass(), {com.x(), com.y(), com.z()}, r * i_com * r.transpose()});
    });
  }
  SrbdParameters p;
  p.com_body.setZero();
  for (const Body& b : bodies) {
    p.mass += b.mass;
    p.com_body += b.mass * b.com;
  }
  p.com_body /= p.mass;
  p.inertia_com.setZero();
  for (const Body& b : bodies) {
    const Eigen::Vector3d d = b.com - p.com_body;
    p.inertia_com +=
        b.inertia + b.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  const std::vector<Eigen::Vector3d> centres = foot_positions_body(q);
  double lowest = 0;
  for (size_t i = 0; i < centres.size(); ++i) {
    p.feet_body.push_back(centres[i] - Eigen::Vector3d(0, 0, legs_[i].foot_radius));
    lowest += p.feet_body.back().z();
  }
  p.base_height = -lowest / static_cast<double>(centres.size());
  return p;
}

}  // namespace evoloco
