#include "controller/impedance.h"

#include <algorithm>
#include <stdexcept>

#include "core/robot/gravity.h"
#include "core/robot/joint_impedance.h"

namespace evoloco {

Impedance::Impedance(const RobotModel& robot, ImpedanceGains gains) : gains_(std::move(gains)) {
  const int n = robot.num_joints();
  if (gains_.kp.size() != n || gains_.kd.size() != n) {
    throw std::invalid_argument("impedance gains need " + std::to_string(n) + " values each");
  }
  tau_limit_.resize(n);
  for (int j = 0; j < n; ++j) {
    tau_limit_[j] = robot.joints()[j].effort_limit * gains_.torque_limit_scale;
  }
  for (const LegInfo& info : robot.legs()) {
    Leg leg;
    const unsigned nj = info.chain.getNrOfJoints();
    leg.chain = std::make_unique<KDL::Chain>(info.chain);
    leg.dyn =
        std::make_unique<KDL::ChainDynParam>(*leg.chain, KDL::Vector(0, 0, -kStandardGravity));
    leg.q = KDL::JntArray(nj);
    leg.qdd = KDL::JntArray(nj);
    leg.gravity = KDL::JntArray(nj);
    leg.M = KDL::JntSpaceInertiaMatrix(nj);
    leg.joints = info.joints;
    legs_.push_back(std::move(leg));
  }
}

double Impedance::clamp(int joint, double tau) const {
  return clamp_joint_torque(tau, tau_limit_[joint]);
}

void Impedance::feedforward(const Eigen::VectorXd& q, const Eigen::VectorXd& qdd_d,
                            Eigen::VectorXd& tau_ff) {
  for (Leg& leg : legs_) {
    const size_t nj = leg.joints.size();
    for (size_t k = 0; k < nj; ++k) leg.q(k) = q[leg.joints[k]];
    leg.dyn->JntToMass(leg.q, leg.M);
    if (gains_.gravity_compensation) leg.dyn->JntToGravity(leg.q, leg.gravity);
    for (size_t a = 0; a < nj; ++a) {
      double t = gains_.gravity_compensation ? leg.gravity(a) : 0.0;
      for (size_t b = 0; b < nj; ++b) t += leg.M(a, b) * qdd_d[leg.joints[b]];
      tau_ff[leg.joints[a]] = t;
    }
  }
}

void Impedance::torque(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       const Eigen::VectorXd& q_d, const Eigen::VectorXd& qd_d,
                       const Eigen::VectorXd& qdd_d, Eigen::VectorXd& tau) {
  feedforward(q, qdd_d, tau);
  for (int j = 0; j < tau.size(); ++j) {
    tau[j] = clamp(j, joint_impedance_torque(tau[j], gains_.kp[j], q_d[j], q[j], gains_.kd[j],
                                             qd_d[j], qd[j]));
  }
}

void Impedance::mass_matrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M) {
  M.setZero(q.size(), q.size());
  for (Leg& leg : legs_) {
    const size_t nj = leg.joints.size();
    for (size_t k = 0; k < nj; ++k) leg.q(k) = q[leg.joints[k]];
    leg.dyn->JntToMass(leg.q, leg.M);
    for (size_t a = 0; a < nj; ++a)
      for (size_t b = 0; b < nj; ++b) M(leg.joints[a], leg.joints[b]) = leg.M(a, b);
  }
}

}  // namespace evoloco
