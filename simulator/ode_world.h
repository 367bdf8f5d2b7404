#pragma once
// The physics of the robot: an ODE world built from the robot's URDF.
//
//   OdeWorld world(robot, WorldParams{});
//   world.reset(base_pose_world, robot.nominal_q());
//   world.set_joint_torques(tau);            // N m, robot joint order, applied by the next step
//   world.step();                            // one physics step of params.dt
//   world.joint_positions(q);  world.base_pose_world();  world.foot_force_world(i);
//
// One ODE body per link that moves (links attached by fixed joints are merged into their parent
// body), hinge joints for revolute/continuous joints with their URDF axes and limits, the URDF
// collision shapes (sphere, box, cylinder; meshes are skipped and listed in warnings()), a ground
// plane z = 0 with Coulomb friction (dContactApprox1) and soft contacts. Bodies joined by a joint
// do not collide with each other. The world is built in the URDF zero pose, so ODE's hinge angle
// (0 at creation) equals the URDF joint angle at any later pose.
#include <ode/ode.h>

#include <Eigen/Dense>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/robot/gravity.h"
#include "core/robot/robot_model.h"

static_assert(sizeof(dReal) == 8, "evoloco needs ODE built in double precision");

namespace urdf {
class Link;
}  // namespace urdf

namespace evoloco {

class SimulatorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Stepper { kStep, kQuickStep };  // dWorldStep (exact LCP) or dWorldQuickStep (PGS)

struct WorldParams {
  double dt_s = 0.001;  // s, physics step
  Stepper stepper = Stepper::kStep;
  int quick_iterations = 20;                               // dWorldQuickStep iterations
  Eigen::Vector3d gravity_world{0, 0, -kStandardGravity};  // m/s^2
  double world_cfm = 1e-10;                                // constraint force mixing of joints
  double world_erp = 0.2;                                  // error reduction of joints
  double mu = 1.0;                  // Coulomb friction coefficient foot/trunk - ground
  double contact_cfm = 1e-5;        // contact softness (CFM)
  double contact_erp = 0.2;         // contact error reduction
  double surface_layer_m = 0.001;   // m, allowed penetration before correction
  double max_correcting_vel = 1.0;  // m/s, cap on contact correction velocity
  int max_contacts_per_pair = 4;    // contact points per geom pair
  bool joint_limits = true;         // hinge stops at the URDF limits
  /// A payload fixed to the trunk that only the simulator knows about (model error): a solid
  /// 0.2 x 0.2 x 0.1 m box of this mass whose centre is at payload_offset_trunk (trunk frame).
  double payload_mass_kg = 0;
  Eigen::Vector3d payload_offset_trunk = Eigen::Vector3d::Zero();  // m
};

class OdeWorld {
 public:
  OdeWorld(const RobotModel& robot, const WorldParams& params);
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  /// Places the robot with its trunk frame at base_pose_world and joints at q (rad, robot order),
  /// all velocities zero; clears forces. The clock keeps running (time_s() is monotonic).
  void reset(const Eigen::Isometry3d& base_pose_world, const Eigen::VectorXd& q);

  /// Joint torques (N m, robot order) for the following steps, and an external force (N, world)
  /// at the trunk COM for the next step only.
  void set_joint_torques(const Eigen::VectorXd& tau);
  void add_base_force_world(const Eigen::Vector3d& force_world);

  /// One physics step of dt: collisions, joint torques, integration, contact forces.
  void step();

  double time_s() const { return time_s_; }
  int64_t steps() const { return steps_; }
  const WorldParams& params() const { return params_; }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  int num_feet() const { return static_cast<int>(feet_.size()); }
  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  double total_mass() const { return total_mass_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  void joint_positions(Eigen::VectorXd& q) const;       // rad
  void joint_velocities(Eigen::VectorXd& qd) const;     // rad/s
  Eigen::Isometry3d base_pose_world() const;            // trunk frame (URDF link origin)
  Eigen::Vector3d base_linvel_world() const;            // m/s, trunk origin
  Eigen::Vector3d base_angvel_body() const;             // rad/s, trunk frame
  Eigen::Vector3d base_com_world() const;               // m, trunk body COM
  Eigen::Vector3d foot_position_world(int foot) const;  // m, foot sphere centre
  Eigen::Vector3d foot_velocity_world(int foot) const;  // m/s, foot sphere centre
  /// m/s, velocity of the foot's material point at the bottom of its sphere (the contact point on
  /// flat ground): its horizontal part is the sliding speed, zero while the foot rolls or sticks.
  Eigen::Vector3d foot_contact_point_velocity_world(int foot) const;

  /// Contacts of the last step.
  bool foot_contact(int foot) const { return feet_[foot].contact; }
  const Eigen::Vector3d& foot_force_world(int foot) const { return feet_[foot].force_world; }
  bool trunk_contact() const { return trunk_contact_; }  // trunk geometry touched the ground
  int contacts_without_feedback() const { return contacts_without_feedback_; }

 private:
  struct ThreadingDeleter {
    void operator()(dxThreadingImplementation* t) const { dThreadingFreeImplementation(t); }
  };
  struct WorldDeleter {
    void operator()(dxWorld* w) const { dWorldDestroy(w); }
  };
  struct SpaceDeleter {
    void operator()(dxSpace* s) const { dSpaceDestroy(s); }
  };
  struct JointGroupDeleter {
    void operator()(dxJointGroup* g) const { dJointGroupDestroy(g); }
  };

  struct Body {
    std::string link;  // URDF link that is the body's frame (plus merged fixed links)
    dBodyID id = nullptr;
    Eigen::Vector3d com_link;     // m, COM in the link frame
    Eigen::Isometry3d zero_pose;  // link frame in the trunk frame at q = 0
  };
  struct Joint {
    dJointID id = nullptr;
    int child_body = -1;
    double effort_limit = 0;
  };
  struct Foot {
    int body = -1;
    Eigen::Vector3d centre_body;  // m, sphere centre in the ODE body frame
    double radius = 0;            // m
    bool contact = false;
    Eigen::Vector3d force_world = Eigen::Vector3d::Zero();
  };
  struct Feedback {
    int foot = -1;      // foot index
    bool first = true;  // foot is body 1 of the contact joint
    dJointFeedback fb{};
  };
  /// Per link (URDF link name index), how to get its pose from the joint angles.
  struct LinkNode {
    int body = -1;                      // body the link belongs to
    int parent_link = -1;               // -1: trunk
    int joint = -1;                     // robot joint index of the parent joint, -1 when fixed/none
    Eigen::Isometry3d parent_to_joint;  // URDF joint origin
    Eigen::Vector3d axis;               // joint axis in the joint frame
  };

  /// Construction, in this order (ode_world.cpp).
  struct UrdfTree;
  void create_world();  // world, space, contact group, ground, world parameters
  /// Links below the trunk, parents first: a body per moving joint, fixed links merged.
  void build_link_tree(const RobotModel& robot, const std::shared_ptr<const urdf::Link>& trunk,
                       UrdfTree& tree);
  void create_bodies(const UrdfTree& tree);            // mass and inertia of each body
  void create_collision_shapes(const UrdfTree& tree);  // geoms on the body of their link
  void create_feet(const RobotModel& robot, const UrdfTree& tree);    // foot contact spheres
  void create_hinges(const RobotModel& robot, const UrdfTree& tree);  // joints at q = 0

  static void near_callback(void* data, dGeomID o1, dGeomID o2);
  void collide(dGeomID o1, dGeomID o2);
  Eigen::Isometry3d body_link_pose(int body) const;  // link frame of a body, world

  const WorldParams params_;
  /// ODE's default stepping "threading" object is shared by all worlds and asserts when two
  /// worlds step at once: each world gets its own (declared first: it outlives the world).
  std::unique_ptr<dxThreadingImplementation, ThreadingDeleter> threading_;
  std::unique_ptr<dxWorld, WorldDeleter> world_;
  std::unique_ptr<dxSpace, SpaceDeleter> space_;
  std::unique_ptr<dxJointGroup, JointGroupDeleter> contacts_;
  dGeomID ground_ = nullptr;
  std::vector<Body> bodies_;     // bodies_[0] is the trunk
  std::vector<Joint> joints_;    // robot joint order
  std::vector<Foot> feet_;       // robot foot order
  std::vector<LinkNode> links_;  // trunk first, parents before children
  std::vector<Eigen::Isometry3d> link_pose_scratch_;
  std::vector<dContact> contact_scratch_;
  std::array<Feedback, 64> feedback_{};  // contact feedback slots reused every step
  int num_feedback_ = 0;
  int contacts_without_feedback_ = 0;
  bool trunk_contact_ = false;
  Eigen::VectorXd tau_;
  Eigen::Vector3d base_force_world_ = Eigen::Vector3d::Zero();
  double total_mass_ = 0;
  double time_s_ = 0;
  int64_t steps_ = 0;
  std::vector<std::string> warnings_;
};

const char* to_string(Stepper stepper);

}  // namespace evoloco
