#include "controller/wbik.h"

#include <gtest/gtest.h>

#include <random>
#include <thread>
#include <vector>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

const RobotModel& robot() {
  static const RobotModel r = RobotModel::load(testing::source_path("config/robots/anymal.ini"));
  return r;
}

BasePose nominal_base() {
  BasePose b;
  b.pos_world = {0.3, -0.2, robot().srbd_parameters().base_height};
  return b;
}

WbikTargets targets_for(Wbik& ik, const BasePose& base, const Eigen::VectorXd& q) {
  WbikTargets t;
  t.base = base;
  ik.foot_positions_world(base, q, t.foot_pos_world);
  return t;
}

TEST(Wbik, JacobianMatchesFiniteDifferences) {
  Wbik ik(robot(), {});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 10; ++trial) {
    BasePose base = nominal_base();
    base.rot_world = rotation_exp({u(rng), u(rng), u(rng)});
    Eigen::VectorXd q = robot().nominal_q();
    for (int j = 0; j < 12; ++j) q[j] += u(rng);
    QpMatrix H;
    ik.task_jacobian(base, q, H);
    const double h = 1e-6;
    std::array<Eigen::Vector3d, kMaxWbikLegs> f0, f1;
    ik.foot_positions_world(base, q, f0);
    for (int c = 0; c < 18; ++c) {
      BasePose b = base;
      Eigen::VectorXd qq = q;
      Eigen::Matrix<double, 6, 1> dbase = Eigen::Matrix<double, 6, 1>::Zero();
      if (c < 3)
        b.pos_world[c] += h;
      else if (c < 6)
        b.rot_world = rotation_exp(h * Eigen::Vector3d::Unit(c - 3)) * base.rot_world;
      else
        qq[c - 6] += h;
      ik.foot_positions_world(b, qq, f1);
      // Base rows: position and orientation (world rotation vector).
      dbase.head<3>() = (b.pos_world - base.pos_world) / h;
      dbase.tail<3>() = rotation_log(b.rot_world * base.rot_world.transpose()) / h;
      for (int r = 0; r < 6; ++r) EXPECT_NEAR(H(r, c), dbase[r], 1e-6) << r << "," << c;
      for (int leg = 0; leg < 4; ++leg) {
        const Eigen::Vector3d fd = (f1[leg] - f0[leg]) / h;
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(H(6 + 3 * leg + k, c), fd[k], 1e-5) << "leg " << leg << " col " << c;
        }
      }
    }
  }
}

// Targets made from a known reachable configuration: the solver finds feet within 1 mm.
TEST(Wbik, ReachableTargetsAreMetToAMillimetre) {
  WbikOptions opt;
  opt.max_iterations = 50;
  opt.dt_s = 1.0;  // no per-tick velocity budget in this test: a single large solve
  Wbik ik(robot(), opt);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (int trial = 0; trial < 50; ++trial) {
    BasePose goal_base = nominal_base();
    goal_base.pos_world.z() += 0.3 * u(rng);
    goal_base.rot_world = rotation_exp({0.5 * u(rng), 0.5 * u(rng), u(rng)});
    Eigen::VectorXd goal_q = robot().nominal_q();
    for (int j = 0; j < 12; ++j) goal_q[j] += u(rng);
    const WbikTargets t = targets_for(ik, goal_base, goal_q);
    BasePose base = nominal_base();
    Eigen::VectorXd q = robot().nominal_q();
    const WbikResult r = ik.solve(t, base, q);
    std::array<Eigen::Vector3d, kMaxWbikLegs> feet;
    ik.foot_positions_world(base, q, feet);
    for (int leg = 0; leg < 4; ++leg) {
      EXPECT_LT((feet[leg] - t.foot_pos_world[leg]).norm(), 1e-3) << "trial " << trial;
    }
    EXPECT_LT((base.pos_world - goal_base.pos_world).norm(), 1e-3);
    EXPECT_TRUE(r.converged) << "trial " << trial << " residual " << r.residual;
  }
}

TEST(Wbik, WarmStartedTicksTrackAMovingTarget) {
  Wbik ik(robot(), {});  // dt 1 ms: velocity budget per tick active
  BasePose base = nominal_base();
  Eigen::VectorXd q = robot().nominal_q();
  WbikTargets t = targets_for(ik, base, q);
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {  // 1 s: a foot moves in a 5 cm circle at 1 Hz
    const double a = 2 * M_PI * k / 1000.0;
    WbikTargets tk = t;
    tk.foot_pos_world[0] += Eigen::Vector3d(0.05 * std::cos(a) - 0.05, 0, 0.05 * std::sin(a));
    const WbikResult r = ik.solve(tk, base, q);
    worst = std::max(worst, r.residual);
  }
  EXPECT_LT(worst, 1e-3);
}

TEST(Wbik, LimitsAreNeverViolated) {
  WbikOptions opt;
  opt.dt_s = 0.001;
  Wbik ik(robot(), opt);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  BasePose base = nominal_base();
  Eigen::VectorXd q = robot().nominal_q();
  for (int k = 0; k < 300; ++k) {
    WbikTargets t = targets_for(ik, nominal_base(), robot().nominal_q());
    for (int leg = 0; leg < 4; ++leg)
      t.foot_pos_world[leg] += 0.4 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::VectorXd before = q;
    ik.solve(t, base, q);
    for (int j = 0; j < 12; ++j) {
      const auto& jl = robot().joints()[j];
      ASSERT_GE(q[j], jl.lower) << jl.name;
      ASSERT_LE(q[j], jl.upper) << jl.name;
      ASSERT_LE(std::abs(q[j] - before[j]), jl.velocity_limit * opt.dt_s + 1e-12) << jl.name;
    }
  }
}

TEST(Wbik, UnreachableTargetDegradesGracefully) {
  Wbik ik(robot(), {});
  BasePose base = nominal_base();
  Eigen::VectorXd q = robot().nominal_q();
  WbikTargets t = targets_for(ik, base, q);
  t.foot_pos_world[0] += Eigen::Vector3d(3.0, 2.0, -1.0);  // metres out of reach
  t.foot_pos_world[2] = Eigen::Vector3d(1e6, -1e6, 1e6);
  for (int k = 0; k < 500; ++k) {
    const Eigen::VectorXd before = q;
    const WbikResult r = ik.solve(t, base, q);
    ASSERT_TRUE(q.allFinite());
    ASSERT_TRUE(base.pos_world.allFinite());
    ASSERT_TRUE(std::isfinite(r.residual));
    EXPECT_FALSE(r.converged);
    for (int j = 0; j < 12; ++j) {
      ASSERT_LE(std::abs(q[j] - before[j]), robot().joints()[j].velocity_limit * 0.001 + 1e-12);
    }
  }
  // The reachable legs are still tracked.
  std::array<Eigen::Vector3d, kMaxWbikLegs> feet;
  ik.foot_positions_world(base, q, feet);
  EXPECT_LT((feet[1] - t.foot_pos_world[1]).norm(), 0.02);
  EXPECT_LT((feet[3] - t.foot_pos_world[3]).norm(), 0.02);
}

// Virtual work: the torques that exert f at the foot satisfy tau . dq = -f . d(foot)/dq dq.
TEST(Wbik, ContactTorquesAreMinusTheJacobianTransposeOfTheForce) {
  Wbik ik(robot(), {});
  BasePose base = nominal_base();
  base.rot_world = rotation_exp({0.1, -0.2, 0.7});
  const Eigen::VectorXd q = robot().nominal_q();
  std::array<Eigen::Vector3d, kMaxWbikLegs> force;
  force.fill(Eigen::Vector3d::Zero());
  std::array<bool, kMaxWbikLegs> contact{};
  for (int i = 0; i < ik.num_legs(); ++i) {
    force[i] = Eigen::Vector3d(10.0 * i - 15, 5, 80 + i);
    contact[i] = i != 2;  // leg 2 in swing: no torque
  }
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(12);
  ik.add_contact_torques(base.rot_world, q, force, contact, tau);
  std::array<Eigen::Vector3d, kMaxWbikLegs> p0, p1;
  ik.foot_positions_world(base, q, p0);
  const double h = 1e-6;
  for (int j = 0; j < 12; ++j) {
    Eigen::VectorXd qh = q;
    qh[j] += h;
    ik.foot_positions_world(base, qh, p1);
    double expected = 0;
    for (int i = 0; i < ik.num_legs(); ++i) {
      if (contact[i]) expected -= force[i].dot((p1[i] - p0[i]) / h);
    }
    EXPECT_NEAR(tau[j], expected, 1e-4) << "joint " << j;
  }
  for (int j = 6; j < 9; ++j) EXPECT_EQ(tau[j], 0.0) << "swing leg joint " << j;
}

// KDL::Joint caches its last pose in mutable members: two solvers must not share a chain.
// Instances on two threads, each with its own joint positions, give the one-thread results.
TEST(Wbik, InstancesOnSeveralThreadsGiveTheResultsOfOneThread) {
  constexpr int kSamples = 20000;
  std::vector<Eigen::VectorXd> qs[2];
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (auto& v : qs) {
    for (int k = 0; k < kSamples; ++k) {
      Eigen::VectorXd q = robot().nominal_q();
      for (int j = 0; j < 12; ++j) q[j] += u(rng);
      v.push_back(q);
    }
  }
  const auto run = [&](int which, std::vector<Eigen::Vector3d>& out) {
    Wbik ik(robot(), {});
    const BasePose base = nominal_base();
    std::array<Eigen::Vector3d, kMaxWbikLegs> feet;
    for (const auto& q : qs[which]) {
      ik.foot_positions_world(base, q, feet);
      out.push_back(feet[0]);
    }
  };
  std::vector<Eigen::Vector3d> alone[2], together[2];
  run(0, alone[0]);
  run(1, alone[1]);
  std::thread other([&] { run(1, together[1]); });
  run(0, together[0]);
  other.join();
  for (int w = 0; w < 2; ++w) {
    int differing = 0;
    for (int k = 0; k < kSamples; ++k) differing += alone[w][k] != together[w][k] ? 1 : 0;
    EXPECT_EQ(differing, 0) << "instance " << w;
  }
}

}  // namespace
}  // namespace evoloco
