#include "simulator/ode_world.h"

#include "core/robot/urdf_pose.h"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdint>
#include <map>

namespace evoloco {

namespace {

// dInitODE2 once per process, dCloseODE at exit (after every world, which are created later).
class OdeLibrary {
 public:
  OdeLibrary() { dInitODE2(0); }
  ~OdeLibrary() { dCloseODE(); }
  OdeLibrary(const OdeLibrary&) = delete;
  OdeLibrary& operator=(const OdeLibrary&) = delete;
};

void ensure_ode_for_this_thread() {
  static OdeLibrary library;
  // ODE keeps per-thread collision data; allocating it again is a no-op.
  dAllocateODEDataForThread(dAllocateMaskAll);
}

// Geom tags, stored in the geom's user data: foot index + 1, or one of these.
constexpr intptr_t kTagTrunk = -1;
constexpr intptr_t kTagOther = -2;

void set_tag(dGeomID g, intptr_t tag) {
  dGeomSetData(g, reinterpret_cast<void*>(tag));
}
intptr_t tag_of(dGeomID g) {
  return reinterpret_cast<intptr_t>(dGeomGetData(g));
}

void set_geom_offset(dGeomID g, const Eigen::Isometry3d& body_to_geom) {
  const Eigen::Vector3d p = body_to_geom.translation();
  const Eigen::Quaterniond r(body_to_geom.linear());
  dGeomSetOffsetPosition(g, p.x(), p.y(), p.z());
  const dQuaternion q{r.w(), r.x(), r.y(), r.z()};
  dGeomSetOffsetQuaternion(g, q);
}

void set_body_pose(dBodyID b, const Eigen::Vector3d& com_world, const Eigen::Matrix3d& r_world) {
  dBodySetPosition(b, com_world.x(), com_world.y(), com_world.z());
  const Eigen::Quaterniond r(r_world);
  const dQuaternion q{r.w(), r.x(), r.y(), r.z()};
  dBodySetQuaternion(b, q);
}

Eigen::Vector3d to_vec(const dReal* v) {
  return {v[0], v[1], v[2]};
}

}  // namespace

const char* to_string(Stepper stepper) {
  return stepper == Stepper::kStep ? "step" : "quick";
}

// The URDF's links below the trunk in tree order (parents first), with their frames at q = 0:
// what the construction phases share.
struct OdeWorld::UrdfTree {
  std::string source;                           // URDF path (or "<string>"), for errors
  std::vector<urdf::LinkConstSharedPtr> links;  // per links_ entry
  std::vector<Eigen::Isometry3d> zero_pose;     // link frame in the trunk frame, q = 0
  [[noreturn]] void fail(const std::string& what) const {
    throw SimulatorError("URDF '" + source + "': " + what);
  }
};

OdeWorld::OdeWorld(const RobotModel& robot, const WorldParams& params) : params_(params) {
  ensure_ode_for_this_thread();
  UrdfTree tree;
  tree.source = robot.urdf_path().empty() ? std::string("<string>") : robot.urdf_path().string();
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(robot.urdf_xml());
  if (!urdf) tree.fail("cannot be parsed");
  const urdf::LinkConstSharedPtr trunk = urdf->getLink(robot.trunk_link());
  if (!trunk) tree.fail("has no trunk link '" + robot.trunk_link() + "'");
  create_world();
  build_link_tree(robot, trunk, tree);
  create_bodies(tree);
  create_collision_shapes(tree);
  create_feet(robot, tree);
  create_hinges(robot, tree);
  contact_scratch_.resize(params_.max_contacts_per_pair);
  link_pose_scratch_.resize(links_.size());
  tau_ = Eigen::VectorXd::Zero(num_joints());
  reset(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(num_joints()));
}

void OdeWorld::create_world() {
  world_.reset(dWorldCreate());
  threading_.reset(dThreadingAllocateSelfThreadedImplementation());
  dWorldSetStepThreadingImplementation(
      world_.get(), dThreadingImplementationGetFunctions(threading_.get()), threading_.get());
  space_.reset(dHashSpaceCreate(nullptr));
  contacts_.reset(dJointGroupCreate(0));
  dWorldSetGravity(world_.get(), params_.gravity_world.x(), params_.gravity_world.y(),
                   params_.gravity_world.z());
  dWorldSetCFM(world_.get(), params_.world_cfm);
  dWorldSetERP(world_.get(), params_.world_erp);
  dWorldSetContactSurfaceLayer(world_.get(), params_.surface_layer_m);
  dWorldSetContactMaxCorrectingVel(world_.get(), params_.max_correcting_vel);
  dWorldSetQuickStepNumIterations(world_.get(), params_.quick_iterations);
  ground_ = dCreatePlane(space_.get(), 0, 0, 1, 0);
  set_tag(ground_, 0);
}

void OdeWorld::build_link_tree(const RobotModel& robot, const urdf::LinkConstSharedPtr& trunk,
                               UrdfTree& tree) {
  // Links below the trunk, parents first; each moving joint starts a new body, fixed joints
  // merge the child into the parent's body.
  struct Pending {
    urdf::LinkConstSharedPtr link;
    int parent = -1;
  };
  std::vector<urdf::LinkConstSharedPtr>& link_ptrs = tree.links;
  std::vector<Eigen::Isometry3d>& zero_pose = tree.zero_pose;
  std::vector<Pending> queue{{trunk, -1}};
  joints_.resize(robot.num_joints());
  std::vector<bool> joint_seen(robot.num_joints(), false);
  for (size_t head = 0; head < queue.size(); ++head) {
    const auto [link, parent] = queue[head];
    LinkNode node;
    node.parent_link = parent;
    node.parent_to_joint = Eigen::Isometry3d::Identity();
    node.axis = Eigen::Vector3d::UnitZ();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    if (parent < 0) {
      node.body = 0;
      bodies_.push_back({link->name, nullptr, Eigen::Vector3d::Zero(), pose});
    } else {
      const urdf::Joint& j = *link->parent_joint;
      node.parent_to_joint = to_isometry(j.parent_to_joint_origin_transform);
      pose = zero_pose[parent] * node.parent_to_joint;
      if (j.type == urdf::Joint::FIXED) {
        node.body = links_[parent].body;
      } else if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
        int index = -1;
        try {
          index = robot.joint_index(j.name);
        } catch (const RobotModelError&) {
          tree.fail("joint '" + j.name + "' moves but is not on a leg from the trunk to a foot");
        }
        node.joint = index;
        node.axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
        node.body = static_cast<int>(bodies_.size());
        bodies_.push_back({link->name, nullptr, Eigen::Vector3d::Zero(), pose});
        joints_[index].child_body = node.body;
        joint_seen[index] = true;
      } else {
        tree.fail("joint '" + j.name +
                  "' has a type the simulator does not support (only revolute, continuous, fixed)");
      }
    }
    links_.push_back(node);
    link_ptrs.push_back(link);
    zero_pose.push_back(pose);
    const int self = static_cast<int>(links_.size()) - 1;
    for (const auto& child : link->child_links) queue.push_back({child, self});
  }
  for (int i = 0; i < robot.num_joints(); ++i) {
    if (!joint_seen[i]) tree.fail("joint '" + robot.joints()[i].name + "' is not below the trunk");
  }
}

void OdeWorld::create_bodies(const UrdfTree& tree) {
  // Mass of each body: its links' inertias in the body's link frame, about the common COM.
  struct MassSum {
    double m = 0;
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
    std::vector<std::tuple<double, Eigen::Vector3d, Eigen::Matrix3d>> parts;
  };
  std::vector<MassSum> sums(bodies_.size());
  for (size_t l = 0; l < links_.size(); ++l) {
    const auto& inertial = tree.links[l]->inertial;
    if (!inertial || inertial->mass <= 0) continue;
    const Body& b = bodies_[links_[l].body];
    const Eigen::Isometry3d body_to_inertial =
        b.zero_pose.inverse() * tree.zero_pose[l] * to_isometry(inertial->origin);
    Eigen::Matrix3d i_urdf;
    i_urdf << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy,
        inertial->iyz, inertial->ixz, inertial->iyz, inertial->izz;
    const Eigen::Matrix3d r = body_to_inertial.linear();
    auto& s = sums[links_[l].body];
    s.m += inertial->mass;
    s.first_moment += inertial->mass * body_to_inertial.translation();
    s.parts.emplace_back(inertial->mass, body_to_inertial.translation(),
                         r * i_urdf * r.transpose());
  }
  if (params_.payload_mass_kg > 0) {
    // The payload box on the trunk (body 0, whose frame is the trunk link frame at q = 0).
    const double m = params_.payload_mass_kg;
    const Eigen::Vector3d size(0.2, 0.2, 0.1);
    const Eigen::Vector3d sq = size.cwiseProduct(size);
    const Eigen::Matrix3d box =
        (m / 12.0) *
        Eigen::Vector3d(sq.y() + sq.z(), sq.x() + sq.z(), sq.x() + sq.y()).asDiagonal();
    const Eigen::Vector3d at = bodies_[0].zero_pose.inverse() * params_.payload_offset_trunk;
    sums[0].m += m;
    sums[0].first_moment += m * at;
    sums[0].parts.emplace_back(m, at, box);
  }
  for (size_t bi = 0; bi < bodies_.size(); ++bi) {
    Body& b = bodies_[bi];
    const MassSum& s = sums[bi];
    if (s.m <= 0) tree.fail("link '" + b.link + "' (with the links fixed to it) has no mass");
    b.com_link = s.first_moment / s.m;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (const auto& [m, c, i] : s.parts) {
      const Eigen::Vector3d d = c - b.com_link;
      inertia += i + m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    dMass mass;
    dMassSetParameters(&mass, s.m, 0, 0, 0, inertia(0, 0), inertia(1, 1), inertia(2, 2),
                       inertia(0, 1), inertia(0, 2), inertia(1, 2));
    if (!dMassCheck(&mass)) tree.fail("link '" + b.link + "' has an inertia ODE cannot use");
    b.id = dBodyCreate(world_.get());
    dBodySetMass(b.id, &mass);
    set_body_pose(b.id, b.zero_pose * b.com_link, b.zero_pose.linear());
    total_mass_ += s.m;
  }
}

void OdeWorld::create_collision_shapes(const UrdfTree& tree) {
  // Collision shapes, attached to the body of their link.
  for (size_t l = 0; l < links_.size(); ++l) {
    const urdf::Link& link = *tree.links[l];
    std::vector<urdf::CollisionSharedPtr> collisions = link.collision_array;
    if (collisions.empty() && link.collision) collisions.push_back(link.collision);
    const Body& b = bodies_[links_[l].body];
    for (const auto& c : collisions) {
      if (!c || !c->geometry) continue;
      dGeomID g = nullptr;
      const auto& geo = *c->geometry;
      if (geo.type == urdf::Geometry::SPHERE) {
        g = dCreateSphere(space_.get(), static_cast<const urdf::Sphere&>(geo).radius);
      } else if (geo.type == urdf::Geometry::BOX) {
        const auto& d = static_cast<const urdf::Box&>(geo).dim;
        g = dCreateBox(space_.get(), d.x, d.y, d.z);
      } else if (geo.type == urdf::Geometry::CYLINDER) {
        const auto& cyl = static_cast<const urdf::Cylinder&>(geo);
        g = dCreateCylinder(space_.get(), cyl.radius, cyl.length);
      } else {
        warnings_.push_back("link '" + link.name + "': mesh collision skipped");
        continue;
      }
      dGeomSetBody(g, b.id);
      const Eigen::Isometry3d link_to_geom = to_isometry(c->origin);
      set_geom_offset(g, Eigen::Translation3d(-b.com_link) * b.zero_pose.inverse() *
                             tree.zero_pose[l] * link_to_geom);
      set_tag(g, l == 0 ? kTagTrunk : kTagOther);
    }
  }
}

void OdeWorld::create_feet(const RobotModel& robot, const UrdfTree& tree) {
  // Feet: the sphere of each foot link is its contact geometry.
  for (const LegInfo& leg : robot.legs()) {
    int l = -1;
    for (size_t k = 0; k < tree.links.size(); ++k) {
      if (tree.links[k]->name == leg.foot_link) l = static_cast<int>(k);
    }
    if (l < 0) tree.fail("foot link '" + leg.foot_link + "' is not below the trunk");
    Foot foot;
    foot.body = links_[l].body;
    const Body& b = bodies_[foot.body];
    foot.centre_body = b.zero_pose.inverse() * tree.zero_pose[l].translation() - b.com_link;
    const intptr_t tag = static_cast<intptr_t>(feet_.size()) + 1;
    bool has_sphere = false;
    for (dGeomID g = dBodyGetFirstGeom(b.id); g; g = dBodyGetNextGeom(g)) {
      // Spheres of this body whose centre is the foot link's origin (within 1 mm).
      if (dGeomGetClass(g) != dSphereClass || tag_of(g) != kTagOther) continue;
      const dReal* p = dGeomGetOffsetPosition(g);
      if ((to_vec(p) - foot.centre_body).norm() < 1e-3) {
        set_tag(g, tag);
        foot.radius = dGeomSphereGetRadius(g);
        has_sphere = true;
      }
    }
    if (!has_sphere) {
      tree.fail("foot link '" + leg.foot_link + "' has no sphere collision centred on its origin");
    }
    feet_.push_back(foot);
  }
}

void OdeWorld::create_hinges(const RobotModel& robot, const UrdfTree& tree) {
  // Hinges, created in the zero pose so that ODE's angle equals the URDF joint angle.
  for (size_t l = 0; l < links_.size(); ++l) {
    const LinkNode& node = links_[l];
    if (node.joint < 0) continue;
    const JointInfo& info = robot.joints()[node.joint];
    const Eigen::Vector3d anchor = tree.zero_pose[l].translation();
    const Eigen::Vector3d axis = tree.zero_pose[l].linear() * node.axis;
    Joint& joint = joints_[node.joint];
    joint.id = dJointCreateHinge(world_.get(), nullptr);
    // Body 1 = child: the angle and torque are the child's rotation relative to the parent.
    dJointAttach(joint.id, bodies_[node.body].id, bodies_[links_[node.parent_link].body].id);
    dJointSetHingeAnchor(joint.id, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(joint.id, axis.x(), axis.y(), axis.z());
    if (params_.joint_limits && tree.links[l]->parent_joint->type == urdf::Joint::REVOLUTE &&
        info.lower < info.upper) {
      dJointSetHingeParam(joint.id, dParamLoStop, info.lower);
      dJointSetHingeParam(joint.id, dParamHiStop, info.upper);
    }
    joint.effort_limit = info.effort_limit;
  }
}

OdeWorld::~OdeWorld() = default;

void OdeWorld::reset(const Eigen::Isometry3d& base_pose_world, const Eigen::VectorXd& q) {
  if (q.size() != num_joints()) {
    throw SimulatorError("reset: " + std::to_string(q.size()) +
                         " joint positions given, the robot has " + std::to_string(num_joints()));
  }
  for (size_t l = 0; l < links_.size(); ++l) {
    const LinkNode& n = links_[l];
    if (n.parent_link < 0) {
      link_pose_scratch_[l] = base_pose_world;
      continue;
    }
    link_pose_scratch_[l] = link_pose_scratch_[n.parent_link] * n.parent_to_joint;
    if (n.joint >= 0) link_pose_scratch_[l].rotate(Eigen::AngleAxisd(q[n.joint], n.axis));
  }
  for (size_t l = 0; l < links_.size(); ++l) {
    const LinkNode& n = links_[l];
    const bool body_root = n.parent_link < 0 || n.joint >= 0;
    if (!body_root) continue;
    const Body& b = bodies_[n.body];
    set_body_pose(b.id, link_pose_scratch_[l] * b.com_link, link_pose_scratch_[l].linear());
    dBodySetLinearVel(b.id, 0, 0, 0);
    dBodySetAngularVel(b.id, 0, 0, 0);
    dBodySetForce(b.id, 0, 0, 0);
    dBodySetTorque(b.id, 0, 0, 0);
    dBodyEnable(b.id);
  }
  tau_.setZero();
  base_force_world_.setZero();
  for (Foot& f : feet_) {
    f.contact = false;
    f.force_world.setZero();
  }
  trunk_contact_ = false;
  // dWorldQuickStep reorders constraints with ODE's process-wide random generator: reseed it so
  // that a run from a reset is repeatable (one quick-step world per process; dWorldStep, the
  // default, draws no random numbers and is repeatable on any thread).
  if (params_.stepper == Stepper::kQuickStep) dRandSetSeed(0);
  // The clock keeps running: time never goes backwards in the states.
}

void OdeWorld::set_joint_torques(const Eigen::VectorXd& tau) {
  tau_ = tau;
}

void OdeWorld::add_base_force_world(const Eigen::Vector3d& force_world) {
  base_force_world_ += force_world;
}

void OdeWorld::near_callback(void* data, dGeomID o1, dGeomID o2) {
  static_cast<OdeWorld*>(data)->collide(o1, o2);
}

void OdeWorld::collide(dGeomID o1, dGeomID o2) {
  const dBodyID b1 = dGeomGetBody(o1);
  const dBodyID b2 = dGeomGetBody(o2);
  if (!b1 && !b2) return;
  if (b1 && b2 && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;  // adjacent links
  const int n = dCollide(o1, o2, static_cast<int>(contact_scratch_.size()),
                         &contact_scratch_[0].geom, sizeof(dContact));
  if (n <= 0) return;
  const intptr_t t1 = tag_of(o1);
  const intptr_t t2 = tag_of(o2);
  if ((t1 == kTagTrunk && !b2) || (t2 == kTagTrunk && !b1)) trunk_contact_ = true;
  const int foot = t1 > 0 ? static_cast<int>(t1 - 1) : (t2 > 0 ? static_cast<int>(t2 - 1) : -1);
  if (foot >= 0) feet_[foot].contact = true;
  for (int k = 0; k < n; ++k) {
    dContact& c = contact_scratch_[k];
    c.surface.mode = dContactApprox1 | dContactSoftCFM | dContactSoftERP;
    c.surface.mu = params_.mu;
    c.surface.soft_cfm = params_.contact_cfm;
    c.surface.soft_erp = params_.contact_erp;
    const dJointID j = dJointCreateContact(world_.get(), contacts_.get(), &c);
    dJointAttach(j, b1, b2);
    if (foot < 0) continue;
    if (num_feedback_ < static_cast<int>(feedback_.size())) {
      Feedback& f = feedback_[num_feedback_++];
      f.foot = foot;
      f.first = t1 > 0;
      dJointSetFeedback(j, &f.fb);
    } else {
      ++contacts_without_feedback_;
    }
  }
}

void OdeWorld::step() {
  for (int i = 0; i < num_joints(); ++i) dJointAddHingeTorque(joints_[i].id, tau_[i]);
  if (!base_force_world_.isZero()) {
    dBodyAddForce(bodies_[0].id, base_force_world_.x(), base_force_world_.y(),
                  base_force_world_.z());
    base_force_world_.setZero();
  }
  num_feedback_ = 0;
  trunk_contact_ = false;
  for (Foot& f : feet_) {
    f.contact = false;
    f.force_world.setZero();
  }
  dSpaceCollide(space_.get(), this, &OdeWorld::near_callback);
  if (params_.stepper == Stepper::kStep) {
    dWorldStep(world_.get(), params_.dt_s);
  } else {
    dWorldQuickStep(world_.get(), params_.dt_s);
  }
  for (int k = 0; k < num_feedback_; ++k) {
    const Feedback& f = feedback_[k];
    feet_[f.foot].force_world += f.first ? to_vec(f.fb.f1) : to_vec(f.fb.f2);
  }
  dJointGroupEmpty(contacts_.get());
  ++steps_;
  time_s_ = static_cast<double>(steps_) * params_.dt_s;
}

void OdeWorld::joint_positions(Eigen::VectorXd& q) const {
  q.resize(num_joints());
  for (int i = 0; i < num_joints(); ++i) q[i] = dJointGetHingeAngle(joints_[i].id);
}

void OdeWorld::joint_velocities(Eigen::VectorXd& qd) const {
  qd.resize(num_joints());
  for (int i = 0; i < num_joints(); ++i) qd[i] = dJointGetHingeAngleRate(joints_[i].id);
}

Eigen::Isometry3d OdeWorld::body_link_pose(int body) const {
  const Body& b = bodies_[body];
  const dReal* q = dBodyGetQuaternion(b.id);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  t.translation() = to_vec(dBodyGetPosition(b.id)) - t.linear() * b.com_link;
  return t;
}

Eigen::Isometry3d OdeWorld::base_pose_world() const {
  return body_link_pose(0);
}

Eigen::Vector3d OdeWorld::base_linvel_world() const {
  const Eigen::Vector3d p = base_pose_world().translation();
  dVector3 v;
  dBodyGetPointVel(bodies_[0].id, p.x(), p.y(), p.z(), v);
  return to_vec(v);
}

Eigen::Vector3d OdeWorld::base_angvel_body() const {
  const Eigen::Vector3d w_world = to_vec(dBodyGetAngularVel(bodies_[0].id));
  return base_pose_world().linear().transpose() * w_world;
}

Eigen::Vector3d OdeWorld::base_com_world() const {
  return to_vec(dBodyGetPosition(bodies_[0].id));
}

Eigen::Vector3d OdeWorld::foot_position_world(int foot) const {
  const Foot& f = feet_[foot];
  dVector3 p;
  dBodyGetRelPointPos(bodies_[f.body].id, f.centre_body.x(), f.centre_body.y(), f.centre_body.z(),
                      p);
  return to_vec(p);
}

Eigen::Vector3d OdeWorld::foot_velocity_world(int foot) const {
  const Foot& f = feet_[foot];
  dVector3 v;
  dBodyGetRelPointVel(bodies_[f.body].id, f.centre_body.x(), f.centre_body.y(), f.centre_body.z(),
                      v);
  return to_vec(v);
}

}  // namespace evoloco

namespace evoloco {
Eigen::Vector3d OdeWorld::foot_contact_point_velocity_world(int foot) const {
  const Eigen::Vector3d bottom =
      foot_position_world(foot) - Eigen::Vector3d(0, 0, feet_[foot].radius);
  dVector3 v;
  dBodyGetPointVel(bodies_[feet_[foot].body].id, bottom.x(), bottom.y(), bottom.z(), v);
  return to_vec(v);
}
}  // namespace evoloco
