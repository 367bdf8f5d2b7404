// The simulator's perturbations (payload, sensor noise, state delay, command loss, heading-frame
// pushes), which the robustness suite and the LCM stack use.
#include <gtest/gtest.h>

#include <cmath>

#include "simulator/simulator.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

RobotModel anymal() {
  return RobotModel::load(testing::source_path("config/robots/anymal.ini"));
}

// Joint PD at the nominal stance, one command per (published) state.
struct Stander {
  explicit Stander(const RobotModel& robot) {
    const int n = robot.num_joints();
    cmd.num_joints = n;
    cmd.mode = joint_command_t::MODE_IMPEDANCE;
    cmd.tau_ff.assign(n, 0.0);
    cmd.q_des.assign(robot.nominal_q().data(), robot.nominal_q().data() + n);
    cmd.qd_des.assign(n, 0.0);
    cmd.kp.assign(n, 200.0);
    cmd.kd.assign(n, 4.0);
  }
  CommandVerdict send(Simulator& sim) {
    cmd.seq = seq++;
    cmd.state_seq = sim.seq();
    return sim.set_command(cmd);
  }
  joint_command_t cmd;
  int64_t seq = 0;
};

double vertical_foot_force(const robot_state_t& s) {
  double f = 0;
  for (const auto& foot : s.foot_force_world) f += foot[2];
  return f;
}

TEST(SimulatorPerturbation, PayloadAddsItsWeightToTheFeet) {
  const RobotModel robot = anymal();
  SimulatorParams heavy;
  heavy.world.payload_mass_kg = 6;
  Simulator plain_sim(robot, SimulatorParams{}), heavy_sim(robot, heavy);
  EXPECT_NEAR(heavy_sim.world().total_mass() - plain_sim.world().total_mass(), 6.0, 1e-9);
  Stander a(robot), b(robot);
  for (int k = 0; k < 1500; ++k) {
    ASSERT_EQ(a.send(plain_sim), CommandVerdict::kAccepted);
    ASSERT_EQ(b.send(heavy_sim), CommandVerdict::kAccepted);
    plain_sim.step();
    heavy_sim.step();
  }
  // Standing still: the feet carry the whole weight, payload included.
  const double g = 9.81;
  EXPECT_NEAR(vertical_foot_force(plain_sim.state()), plain_sim.world().total_mass() * g,
              0.02 * plain_sim.world().total_mass() * g);
  EXPECT_NEAR(vertical_foot_force(heavy_sim.state()), heavy_sim.world().total_mass() * g,
              0.02 * heavy_sim.world().total_mass() * g);
  // ... and the compliant legs sag under it.
  EXPECT_LT(heavy_sim.state().base_pos_world[2], plain_sim.state().base_pos_world[2] - 1e-3);
}

TEST(SimulatorPerturbation, SensorNoiseIsOnThePublishedStateOnlyAndSeeded) {
  const RobotModel robot = anymal();
  SimulatorParams noisy;
  noisy.sensor.joint_pos_std_rad = 0.01;
  noisy.sensor.base_rot_std_rad = 0.01;
  noisy.sensor.seed = 7;
  SimulatorParams other_seed = noisy;
  other_seed.sensor.seed = 8;
  Simulator clean(robot, SimulatorParams{}), n1(robot, noisy), n2(robot, noisy),
      n3(robot, other_seed);
  Stander sc(robot), s1(robot), s2(robot), s3(robot);
  double sum_sq = 0;
  int count = 0;
  for (int k = 0; k < 500; ++k) {
    sc.send(clean), s1.send(n1), s2.send(n2), s3.send(n3);
    clean.step(), n1.step(), n2.step(), n3.step();
    for (int j = 0; j < robot.num_joints(); ++j) {
      // The truth is untouched: the same constant commands give the same physics.
      ASSERT_EQ(n1.true_state().q[j], clean.state().q[j]);
      ASSERT_EQ(n1.state().q[j], n2.state().q[j]);  // same seed, same noise
      const double e = n1.state().q[j] - clean.state().q[j];
      sum_sq += e * e;
      ++count;
    }
  }
  EXPECT_NEAR(std::sqrt(sum_sq / count), 0.01, 0.001);
  EXPECT_NE(n1.state().q[0], n3.state().q[0]);
  const Eigen::Quaterniond q(n1.state().base_quat_world[0], n1.state().base_quat_world[1],
                             n1.state().base_quat_world[2], n1.state().base_quat_world[3]);
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
}

TEST(SimulatorPerturbation, DelayedStateIsTheOneThatManyStepsOld) {
  const RobotModel robot = anymal();
  SimulatorParams late;
  late.link.state_delay_steps = 5;
  Simulator now_sim(robot, SimulatorParams{}), late_sim(robot, late);
  Stander a(robot), b(robot);
  std::vector<robot_state_t> history;
  for (int k = 0; k < 300; ++k) {
    history.push_back(now_sim.state());
    ASSERT_EQ(a.send(now_sim), CommandVerdict::kAccepted);
    // Commands answer the late state: still accepted (5 < safety.max_state_age).
    ASSERT_EQ(b.send(late_sim), CommandVerdict::kAccepted);
    now_sim.step();
    late_sim.step();
  }
  history.push_back(now_sim.state());
  // The delayed robot gets its commands from the start as the other does, so both move alike
  // early on; its published state is its own true state 5 steps ago.
  const robot_state_t& published = late_sim.state();
  EXPECT_EQ(published.seq, late_sim.true_state().seq - 5);
  EXPECT_EQ(late_sim.seq(), published.seq);
  EXPECT_EQ(published.utime, late_sim.true_state().utime - 5000);
  EXPECT_EQ(history[history.size() - 6].seq, published.seq);
}

TEST(SimulatorPerturbation, LostCommandsNeverReachTheRobotAndAreNotCounted) {
  const RobotModel robot = anymal();
  SimulatorParams lossy;
  lossy.link.command_loss = 0.2;
  lossy.link.seed = 3;
  Simulator sim(robot, lossy), again(robot, lossy);
  Stander a(robot), b(robot);
  int lost = 0;
  const int n = 5000;
  for (int k = 0; k < n; ++k) {
    const CommandVerdict v = a.send(sim);
    ASSERT_EQ(b.send(again), v);  // seeded: the same commands are lost
    ASSERT_TRUE(v == CommandVerdict::kAccepted || v == CommandVerdict::kLost);
    lost += v == CommandVerdict::kLost;
    sim.step();
    again.step();
  }
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.2, 0.02);
  const robot_state_t& s = sim.state();
  EXPECT_EQ(s.rejected_stale + s.rejected_out_of_order + s.rejected_nonfinite + s.rejected_size +
                s.rejected_gains,
            0);
}

TEST(SimulatorPerturbation, HeadingFramePushFollowsTheTrunkYaw) {
  const RobotModel robot = anymal();
  Simulator sim(robot, SimulatorParams{});
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  base.translation() << 0, 0, robot.srbd_parameters().base_height;
  sim.reset(base, robot.nominal_q());
  Stander a(robot);
  sim.push_heading({200, 0, 0}, 0.1);  // forward = world +y at yaw 90 deg
  for (int k = 0; k < 100; ++k) {
    a.send(sim);
    sim.step();
  }
  EXPECT_GT(sim.state().base_linvel_world[1], 0.1);
  EXPECT_LT(std::abs(sim.state().base_linvel_world[0]), 0.05);
}

}  // namespace
}  // namespace evoloco
