// The SRBD's real legs (core/srbd/leg_model.h) against KDL on ANYmal's URDF: the analytic
// kinematics reproduces KDL's foot positions, the inverse kinematics solves them back within
// the joint limits, the torques J^T f equal KDL's Jacobian transpose, and the model's force
// limits follow (no force beyond reach, torques within the effort limits).
#include "core/srbd/leg_model.h"

#include <gtest/gtest.h>
#include <kdl/chainjnttojacsolver.hpp>

#include <random>

#include "core/robot/robot_model.h"
#include "core/srbd/srbd_config.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

RobotModel anymal() {
  return RobotModel::load(testing::source_path("config/robots/anymal.ini"));
}

TEST(LegModel, MatchesKdlKinematicsAndTorques) {
  const RobotModel robot = anymal();
  const Eigen::Vector3d com = robot.srbd_parameters().com_body;
  const LegLimits legs = LegLimits::from_robot(robot, com);
  ASSERT_EQ(legs.num_legs, 4);
  std::mt19937_64 rng(3);
  double max_pos = 0, max_q = 0, max_tau = 0;
  int solved = 0, tried = 0;
  for (int i = 0; i < 4; ++i) {
    const LegInfo& info = robot.legs()[i];
    const LegGeometry& g = legs.legs[i];
    KDL::ChainJntToJacSolver jac_solver(info.chain);
    for (int t = 0; t < 500; ++t) {
      Eigen::VectorXd q = robot.nominal_q();
      Eigen::Vector3d q_leg;
      for (int k = 0; k < 3; ++k) {
        // strictly inside the limits (at a limit the solution may fall either side)
        std::uniform_real_distribution<double> u(g.q_lower[k] + 1e-6, g.q_upper[k] - 1e-6);
        q_leg[k] = u(rng);
        q[info.joints[k]] = q_leg[k];
      }
      const Eigen::Vector3d foot = robot.foot_positions_body(q)[i] - com;
      max_pos = std::max(max_pos, (leg_forward(g, q_leg) - foot).norm());
      // solve_leg gives the stance branch: the foot below the HAA axis in the HAA frame (the
      // limits of ANYmal's knees hold one knee branch only).
      const Eigen::Vector3d in_haa =
          Eigen::AngleAxisd(-q_leg[0], Eigen::Vector3d::UnitX()) * (foot - g.hip);
      if (in_haa.z() >= 0) continue;
      const LegSolution sol = solve_leg(g, foot);
      ++tried;
      if (!sol.reachable) continue;
      ++solved;
      max_q = std::max(max_q, (sol.q - q_leg).norm());
      // J^T f at the foot centre from KDL (the chain's tip), linear rows.
      KDL::JntArray qj(3);
      for (int k = 0; k < 3; ++k) qj(k) = q_leg[k];
      KDL::Jacobian J(3);
      ASSERT_GE(jac_solver.JntToJac(qj, J), 0);
      std::uniform_real_distribution<double> uf(-300, 300);
      const Eigen::Vector3d f(uf(rng), uf(rng), uf(rng));
      Eigen::Vector3d tau_kdl;
      for (int k = 0; k < 3; ++k) tau_kdl[k] = J(0, k) * f.x() + J(1, k) * f.y() + J(2, k) * f.z();
      max_tau = std::max(max_tau, (leg_torques(g, sol, foot, f) - tau_kdl).norm());
    }
  }
  std::printf(
      "legs vs KDL: %d of %d random configurations solved back; max |dfoot| %.1e m, "
      "|dq| %.1e rad, |dtau| %.1e N m\n",
      solved, tried, max_pos, max_q, max_tau);
  EXPECT_LT(max_pos, 1e-9);
  EXPECT_EQ(solved, tried);
  EXPECT_LT(max_q, 1e-7);
  EXPECT_LT(max_tau, 1e-7);
}

TEST(LegModel, OutOfReachAndLimits) {
  const RobotModel robot = anymal();
  const Eigen::Vector3d com = robot.srbd_parameters().com_body;
  const LegLimits legs = LegLimits::from_robot(robot, com);
  const LegGeometry& g = legs.legs[0];
  // Nominal stance: reachable. Straight down 0.70 m below the hip: beyond full extension.
  const Eigen::Vector3d nominal = robot.foot_positions_body(robot.nominal_q())[0] - com;
  EXPECT_TRUE(solve_leg(g, nominal).reachable);
  EXPECT_FALSE(solve_leg(g, g.hip + Eigen::Vector3d(0, g.lateral, -0.70)).reachable);
  // 4 cm beyond the nominal stance along the leg: full extension within the knee limit is
  // about 4 cm past it (config/evolver/trot.ini), so 8 cm is out of reach.
  const Eigen::Vector3d dir = (nominal - g.hip).normalized();
  EXPECT_FALSE(solve_leg(g, nominal + 0.08 * dir).reachable);
  // A foot far out sideways: HAA beyond its limit.
  EXPECT_FALSE(solve_leg(g, g.hip + Eigen::Vector3d(0, 0.45, -0.25)).reachable);
  // The torque scale brings every joint within its limit.
  const LegSolution sol = solve_leg(g, nominal);
  const Eigen::Vector3d f(0, 400, 600);
  const Eigen::Vector3d tau = leg_torques(g, sol, nominal, f);
  const double k = torque_scale(g, tau);
  EXPECT_LT(k, 1.0);
  const Eigen::Vector3d tau_k = leg_torques(g, sol, nominal, k * f);
  for (int j = 0; j < 3; ++j) EXPECT_LE(std::abs(tau_k[j]), g.torque_max[j] * (1 + 1e-12));
  EXPECT_EQ(torque_scale(g, Eigen::Vector3d::Zero()), 1.0);
}

// solve_leg_reach (the force model's, its limit test mostly without atan2) decides every foot
// as solve_leg does: random feet around the stance, in reach and out of it, and feet at each
// joint's limits and within 1e-12 .. 1e-6 rad of them, on both sides.
TEST(LegModel, ReachTestIsSolveLegs) {
  const RobotModel robot = anymal();
  const Eigen::Vector3d com = robot.srbd_parameters().com_body;
  const LegLimits legs = LegLimits::from_robot(robot, com);
  std::mt19937_64 rng(5);
  int reachable = 0, unreachable = 0, at_limits = 0;
  const auto same = [&](const LegGeometry& g, const Eigen::Vector3d& foot) {
    const LegSolution a = solve_leg(g, foot), b = solve_leg_reach(g, foot);
    ASSERT_EQ(a.reachable, b.reachable) << "foot " << foot.transpose();
    EXPECT_EQ(a.cos_haa, b.cos_haa);
    EXPECT_EQ(a.sin_haa, b.sin_haa);
    EXPECT_EQ(a.knee_xz, b.knee_xz);
    EXPECT_EQ(b.q, Eigen::Vector3d::Zero());
    (a.reachable ? reachable : unreachable) += 1;
  };
  for (int i = 0; i < 4; ++i) {
    const LegGeometry& g = legs.legs[i];
    ASSERT_TRUE(g.arc_ok[0] && g.arc_ok[1] && g.arc_ok[2]);  // else the test proves nothing
    const Eigen::Vector3d nominal = robot.foot_positions_body(robot.nominal_q())[i] - com;
    std::uniform_real_distribution<double> box(-0.25, 0.25);
    for (int t = 0; t < 20000; ++t) {
      same(g, nominal + Eigen::Vector3d(box(rng), box(rng), box(rng)));
    }
    const Eigen::Vector3d q_nominal(robot.nominal_q()[robot.legs()[i].joints[0]],
                                    robot.nominal_q()[robot.legs()[i].joints[1]],
                                    robot.nominal_q()[robot.legs()[i].joints[2]]);
    for (int k = 0; k < 3; ++k) {
      for (const double limit : {g.q_lower[k], g.q_upper[k]}) {
        for (const double off : {0.0, 1e-12, -1e-12, 1e-10, -1e-10, 1e-8, -1e-8, 1e-6, -1e-6}) {
          Eigen::Vector3d q = q_nominal;
          q[k] = limit + off;
          same(g, leg_forward(g, q));
          ++at_limits;
        }
      }
    }
  }
  EXPECT_GT(reachable, 10000);  // both outcomes were tried
  EXPECT_GT(unreachable, 10000);
  EXPECT_EQ(at_limits, 4 * 3 * 2 * 9);
}

TEST(LegModel, SrbdExertsOnlyWhatTheLegCan) {
  SrbdSetup setup;
  setup.robot_file = testing::source_path("config/robots/anymal.ini").string();
  setup.gait = Gait::trot();
  setup.model.legs_from_urdf = true;
  setup.model.box_half_extent = Eigen::Vector3d(1, 1, 1);  // the legs decide, not the box
  const SrbdWorld world(setup);
  const SrbdModel& m = world.model();
  ASSERT_TRUE(m.parameters().legs.enabled);
  SrbdState s = m.initial_state();
  const Eigen::Vector3d wanted(0, 0, 150);
  // At the nominal stance a 150 N push needs less than 40 N m: exerted in full.
  EXPECT_NEAR((m.exert(s, 0, wanted) - wanted).norm(), 0, 1e-12);
  // The body 12 cm higher: the legs cannot reach the ground.
  SrbdState high = s;
  high.p_world.z() += 0.12;
  EXPECT_EQ(m.exert(high, 0, wanted).norm(), 0.0);
  // With the box model the same foot pushes.
  SrbdSetup box = setup;
  box.model.legs_from_urdf = false;
  const SrbdWorld box_world(box);
  EXPECT_GT(box_world.model().exert(high, 0, wanted).norm(), 0.0);
  // A large sideways force is cut to the torque limits, keeping its direction.
  const Eigen::Vector3d side(0, 240, 250);
  const Eigen::Vector3d f = m.exert(s, 0, side);
  EXPECT_LT(f.norm(), m.project_force(side).norm());
  EXPECT_NEAR(f.normalized().dot(m.project_force(side).normalized()), 1.0, 1e-12);
}

TEST(LegModel, TorqueFractionScalesTheForcesTheLegsMayExert) {
  SrbdSetup setup;
  setup.robot_file = testing::source_path("config/robots/anymal.ini").string();
  setup.gait = Gait::trot();
  setup.model.legs_from_urdf = true;
  setup.model.box_half_extent = Eigen::Vector3d(1, 1, 1);
  const SrbdWorld full(setup);
  setup.model.leg_torque_fraction = 0.5;
  const SrbdWorld half(setup);
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(half.model().parameters().legs.legs[i].torque_max[k],
                       0.5 * full.model().parameters().legs.legs[i].torque_max[k]);
    }
  }
  // A force cut to the full limits is cut to half of it: same direction, half the torques.
  const SrbdState s = full.model().initial_state();
  const Eigen::Vector3d side(0, 240, 250);
  const Eigen::Vector3d f_full = full.model().exert(s, 0, side);
  ASSERT_LT(f_full.norm(), full.model().project_force(side).norm());
  EXPECT_NEAR((half.model().exert(s, 0, side) - 0.5 * f_full).norm(), 0, 1e-9);
  // The fraction is read from the config and kept in the archive's text.
  Config cfg("t", "t");
  add_srbd_options(cfg.options());
  const std::string robot_file = setup.robot_file;
  const char* argv[] = {"t",
                        "--robot.description",
                        robot_file.c_str(),
                        "--model.legs",
                        "urdf",
                        "--model.leg_torque_fraction",
                        "0.8"};
  ASSERT_TRUE(cfg.parse(7, argv));
  EXPECT_DOUBLE_EQ(srbd_setup_from_text(cfg.effective_text()).model.leg_torque_fraction, 0.8);
}

}  // namespace
}  // namespace evoloco
