#pragma once
// Joint impedance: tau = K (q_d - q) + D (qd_d - qd) + M(q) qdd_d [+ g(q)], per leg with KDL's
// ChainDynParam (fixed-base leg mass matrix and gravity torques in the trunk frame; the trunk is
// assumed level for the gravity term, which the controller keeps near level). Torques are
// clamped to the URDF limits.
//
// The command sent to the robot splits the same law so that the drive re-applies the
// spring-damper at its own rate between packets: q_des = q_d, qd_des = qd_d, kp = K, kd = D and
// tau_ff = M qdd_d [+ g]. feedback_torque() gives the whole torque for in-process use and tests.
#include <kdl/chaindynparam.hpp>

#include <memory>
#include <vector>

#include "core/robot/robot_model.h"

namespace evoloco {

struct ImpedanceGains {
  Eigen::VectorXd kp;  // N m/rad, per joint
  Eigen::VectorXd kd;  // N m s/rad, per joint
  bool gravity_compensation = false;
  double torque_limit_scale = 1.0;  // fraction of the URDF effort limit
};

class Impedance {
 public:
  Impedance(const RobotModel& robot, ImpedanceGains gains);

  /// Feed-forward torque M(q) qdd_d [+ g(q)], N m.
  void feedforward(const Eigen::VectorXd& q, const Eigen::VectorXd& qdd_d, Eigen::VectorXd& tau_ff);
  /// Whole impedance torque, clamped.
  void torque(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& q_d,
              const Eigen::VectorXd& qd_d, const Eigen::VectorXd& qdd_d, Eigen::VectorXd& tau);
  /// Leg mass matrix blocks assembled into a block-diagonal joint-space matrix.
  void mass_matrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M);
  double clamp(int joint, double tau) const;

  const ImpedanceGains& gains() const { return gains_; }
  void set_gains(const ImpedanceGains& gains) { gains_ = gains; }

 private:
  struct Leg {
    std::unique_ptr<KDL::Chain> chain;  // private copy: KDL::Joint caches poses (see wbik.h)
    std::unique_ptr<KDL::ChainDynParam> dyn;
    KDL::JntArray q, qdd, gravity;
    KDL::JntSpaceInertiaMatrix M;
    std::vector<int> joints;
  };
  std::vector<Leg> legs_;
  ImpedanceGains gains_;
  Eigen::VectorXd tau_limit_;
};

}  // namespace evoloco
