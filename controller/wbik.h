#pragma once
// Whole-body inverse kinematics: floating base (6) + the robot's joints, with a 6D task for the
// base pose and a 3D task per foot, weighted; joint position and velocity limits as bounds.
// Solved as the paper does, as a sequence of small QPs over the velocity variables
// x = [v_base_world (3), omega_base_world (3), qdot (n)]:
//   min sum_k w_k |H_k x - b_k|^2 + damping |x|^2   s.t.  q_lo - q <= qdot <= q_hi - q,
//                                                          |q + qdot - q_tick_start| <= v_max dt
// with H_k the task Jacobians and b_k = gain * (x_k_desired - x_k); each QP is integrated
// (one "unit time step") and the next starts from the result, until the task error is below the
// tolerance. Each control tick warm-starts from the previous tick's solution.
// Leg kinematics and Jacobians come from the KDL chains of RobotModel.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <memory>
#include <vector>

#include "controller/bounded_least_squares.h"
#include "core/robot/robot_model.h"

namespace evoloco {

inline constexpr int kMaxWbikLegs = 6;
inline constexpr int kMaxWbikJoints = kMaxQpVariables - 6;

struct BasePose {
  Eigen::Vector3d pos_world = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot_world = Eigen::Matrix3d::Identity();  ///< body -> world
};

struct WbikTargets {
  BasePose base;
  std::array<Eigen::Vector3d, kMaxWbikLegs> foot_pos_world;  ///< foot (sphere) centres
};

struct WbikOptions {
  double weight_base_position = 10.0;  ///< task weights (relative)
  double weight_base_orientation = 10.0;
  double weight_foot = 1.0;
  double gain = 1.0;            ///< b = gain * error per iteration (1: full Newton step)
  double max_task_step = 0.05;  ///< m (rad): each task's error is clipped to this per iteration,
                                /// so one unreachable target cannot drag the whole body away
  double damping = 1e-6;        ///< Tikhonov term on the velocities, keeps G positive definite
  int max_iterations = 10;      ///< QPs per solve
  double tolerance_m = 1e-4;    ///< stop when every foot error and the base error are below this
  double dt_s = 0.001;          ///< control period: the velocity limits bound the change per tick
  double velocity_limit_scale = 1.0;  ///< fraction of the URDF velocity limit allowed
};

struct WbikResult {
  int iterations = 0;
  double residual = 0;  ///< max over tasks of the position error norm (m; rad for base rot)
  bool converged = false;
};

class Wbik {
 public:
  Wbik(const RobotModel& robot, const WbikOptions& options);

  /// Moves base and q towards the targets. q must hold num_joints values; it stays within the
  /// joint limits, and changes by at most velocity_limit * dt_s per call.
  WbikResult solve(const WbikTargets& targets, BasePose& base, Eigen::VectorXd& q);

  /// Joint velocities (rad/s) that best realise a base twist and foot velocities at (base, q):
  /// the same weighted tasks as solve(), bounded by the velocity limits.
  void solve_velocity(const BasePose& base, const Eigen::VectorXd& q,
                      const Eigen::Vector3d& base_vel_world,
                      const Eigen::Vector3d& base_angvel_world,
                      const std::array<Eigen::Vector3d, kMaxWbikLegs>& foot_vel_world,
                      Eigen::VectorXd& qd);

  /// Joint torques (N m) with which the legs exert the given ground reaction forces (N, world,
  /// acting on the robot) at the feet: tau_leg = -J_leg(q)^T R^T f for the feet with
  /// in_contact set, zero for the others. Adds to tau (num_joints values).
  void add_contact_torques(const Eigen::Matrix3d& base_rot_world, const Eigen::VectorXd& q,
                           const std::array<Eigen::Vector3d, kMaxWbikLegs>& force_world,
                           const std::array<bool, kMaxWbikLegs>& in_contact, Eigen::VectorXd& tau);

  /// Foot centres in world for a base pose and joint positions.
  void foot_positions_world(const BasePose& base, const Eigen::VectorXd& q,
                            std::array<Eigen::Vector3d, kMaxWbikLegs>& out);
  /// Task Jacobian: rows [base position 3, base orientation 3, foot 0 (3), foot 1 (3), ...],
  /// columns [v_base_world, omega_base_world, qdot]; unweighted.
  void task_jacobian(const BasePose& base, const Eigen::VectorXd& q, QpMatrix& H);

  int num_legs() const { return num_legs_; }
  int num_joints() const { return num_joints_; }
  const WbikOptions& options() const { return options_; }

 private:
  struct Leg {
    /// A private copy: KDL solvers keep a reference to their chain, and KDL::Joint caches its
    /// last pose in mutable members, so solvers on several threads must not share a chain.
    std::unique_ptr<KDL::Chain> chain;
    std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
    std::unique_ptr<KDL::ChainJntToJacSolver> jac;
    KDL::JntArray q;
    KDL::Jacobian jacobian;
    std::vector<int> joints;
  };
  void load_leg(int leg, const Eigen::VectorXd& q);
  /// H_, G_, g_ and the base bounds for the task targets in b_ at (base, q).
  void build_qp(const BasePose& base, const Eigen::VectorXd& q);

  const RobotModel& robot_;
  WbikOptions options_;
  int num_legs_ = 0;
  int num_joints_ = 0;
  std::vector<Leg> legs_;
  QpVector q_lo_, q_hi_, v_max_;
  /// Work space, sized once.
  QpMatrix H_, G_;
  QpVector b_, g_, lo_, hi_, x_, w_;
};

/// Rotation exp(w) for a rotation vector w (rad).
Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& w);
/// Rotation vector log(R), |result| <= pi.
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R);

}  // namespace evoloco
