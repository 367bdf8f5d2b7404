#pragma once
// The robot as every process sees it: joints in the robot's order, one KDL chain from the trunk
// to each foot, limits, the nominal stance, and the SRBD parameters derived from the URDF.
//
// The joint order (of every LCM message) is: for each foot in the order listed in the robot
// file, the moving joints from the trunk to that foot.
#include <Eigen/Dense>
#include <kdl/chain.hpp>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace evoloco {

class RobotModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JointInfo {
  std::string name;           // URDF joint name
  int leg = -1;               // leg (foot) index
  Eigen::Vector3d axis;       // joint axis in the joint frame
  double lower = 0;           // rad
  double upper = 0;           // rad
  double velocity_limit = 0;  // rad/s
  double effort_limit = 0;    // N m
};

struct LegInfo {
  std::string foot_link;    // URDF link whose origin is the foot (sphere) centre
  double foot_radius = 0;   // m, radius of the foot sphere (0 when it has none)
  KDL::Chain chain;         // trunk -> foot, fixed segments included
  std::vector<int> joints;  // robot joint indices of the chain's moving joints, in order
};

/// Whole-body figures for the single rigid body model, at a given stance.
struct SrbdParameters {
  double mass = 0;                         // kg, total
  Eigen::Vector3d com_body;                // m, whole-body COM relative to the trunk origin, body
  Eigen::Matrix3d inertia_com;             // kg m^2, composite inertia about the COM, body axes
  std::vector<Eigen::Vector3d> feet_body;  // m, contact points (sphere bottoms) rel. trunk origin
  double base_height = 0;                  // m, trunk origin height with the feet on the ground
};

class RobotModel {
 public:
  /// Loads a robot description INI (keys robot.urdf, robot.trunk, robot.feet, robot.nominal_q).
  static RobotModel load(const std::filesystem::path& robot_ini);
  /// Builds from a URDF file, the trunk link, the foot links in leg order and the nominal stance.
  static RobotModel from_urdf_file(const std::filesystem::path& urdf, const std::string& trunk,
                                   const std::vector<std::string>& feet,
                                   const std::vector<double>& nominal_q);
  static RobotModel from_urdf_string(const std::string& urdf_xml, const std::string& trunk,
                                     const std::vector<std::string>& feet,
                                     const std::vector<double>& nominal_q,
                                     const std::string& source_name = "<string>");

  const std::string& name() const { return name_; }
  const std::string& trunk_link() const { return trunk_; }
  const std::filesystem::path& urdf_path() const { return urdf_path_; }
  const std::string& urdf_xml() const { return urdf_xml_; }

  int num_joints() const { return static_cast<int>(joints_.size()); }
  int num_legs() const { return static_cast<int>(legs_.size()); }
  const std::vector<JointInfo>& joints() const { return joints_; }
  const std::vector<LegInfo>& legs() const { return legs_; }
  std::vector<std::string> joint_names() const;
  std::vector<std::string> foot_names() const;
  /// Robot joint index of a URDF joint name; throws RobotModelError naming it when unknown.
  int joint_index(const std::string& joint_name) const;

  const Eigen::VectorXd& nominal_q() const { return nominal_q_; }
  double trunk_mass() const { return trunk_mass_; }

  /// Foot centre of each leg relative to the trunk origin, body frame, at joint positions q.
  std::vector<Eigen::Vector3d> foot_positions_body(const Eigen::VectorXd& q) const;

  /// Total mass, COM, composite inertia about the COM and contact points at joint positions q.
  SrbdParameters srbd_parameters(const Eigen::VectorXd& q) const;
  SrbdParameters srbd_parameters() const { return srbd_parameters(nominal_q_); }

 private:
  std::string name_;
  std::string trunk_;
  std::filesystem::path urdf_path_;
  std::string urdf_xml_;
  std::vector<JointInfo> joints_;
  std::vector<LegInfo> legs_;
  std::map<std::string, int> joint_index_;
  Eigen::VectorXd nominal_q_;
  double trunk_mass_ = 0;
  Eigen::Vector3d trunk_com_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d trunk_inertia_ = Eigen::Matrix3d::Zero();  // about the trunk COM, body axes
};

}  // namespace evoloco
