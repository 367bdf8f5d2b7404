#include "controller/impedance.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

const RobotModel& robot() {
  static const RobotModel r = RobotModel::load(testing::source_path("config/robots/anymal.ini"));
  return r;
}

ImpedanceGains gains(bool gravity) {
  ImpedanceGains g;
  g.kp = Eigen::VectorXd::Constant(12, 80);
  g.kd = Eigen::VectorXd::Constant(12, 2);
  g.gravity_compensation = gravity;
  return g;
}

TEST(Impedance, OnTheReferenceTheTorqueIsTheFeedForwardTerm) {
  Impedance imp(robot(), gains(false));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = robot().nominal_q(), qd(12), qdd(12);
    for (int j = 0; j < 12; ++j) {
      q[j] += 0.2 * u(rng);
      qd[j] = 3 * u(rng);
      qdd[j] = 50 * u(rng);
    }
    Eigen::VectorXd tau(12), ff(12);
    imp.torque(q, qd, q, qd, qdd, tau);
    Eigen::MatrixXd M;
    imp.mass_matrix(q, M);
    const Eigen::VectorXd expected = M * qdd;
    for (int j = 0; j < 12; ++j) EXPECT_NEAR(tau[j], imp.clamp(j, expected[j]), 1e-9);
    imp.feedforward(q, qdd, ff);
    EXPECT_LT((ff - expected).norm(), 1e-9);
  }
}

TEST(Impedance, MassMatrixIsSymmetricPositiveDefinitePerLeg) {
  Impedance imp(robot(), gains(false));
  Eigen::MatrixXd M;
  imp.mass_matrix(robot().nominal_q(), M);
  EXPECT_LT((M - M.transpose()).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0);
  EXPECT_EQ(M(0, 3), 0);  // legs do not couple in the fixed-base leg model
}

TEST(Impedance, SpringDamperAndClamping) {
  Impedance imp(robot(), gains(false));
  const Eigen::VectorXd q = robot().nominal_q(), zero = Eigen::VectorXd::Zero(12);
  Eigen::VectorXd q_d = q, tau(12);
  q_d[4] += 0.1;
  imp.torque(q, zero, q_d, zero, zero, tau);
  EXPECT_NEAR(tau[4], 8.0, 1e-9);
  EXPECT_NEAR(tau[5], 0.0, 1e-9);
  q_d[4] += 10;  // 800 N m asked: clamped to the 40 N m limit
  imp.torque(q, zero, q_d, zero, zero, tau);
  EXPECT_DOUBLE_EQ(tau[4], 40.0);
}

TEST(Impedance, GravityCompensationHoldsALegAgainstGravity) {
  Impedance imp(robot(), gains(true));
  const Eigen::VectorXd q = robot().nominal_q(), zero = Eigen::VectorXd::Zero(12);
  Eigen::VectorXd ff(12);
  imp.feedforward(q, zero, ff);
  // The leg COMs are offset sideways from HAA, so HAA carries a torque; HFE and KFE carry the
  // weight of the lower links.
  EXPECT_GT(ff.cwiseAbs().maxCoeff(), 0.1);
  EXPECT_LT(ff.cwiseAbs().maxCoeff(), 10.0);  // a 3.4 kg leg: a few N m at most
  // Mirror symmetry: left and right legs have opposite HAA torques.
  EXPECT_NEAR(ff[0], -ff[3], 1e-9);
  EXPECT_NEAR(ff[1], ff[4], 1e-9);
}

}  // namespace
}  // namespace evoloco
