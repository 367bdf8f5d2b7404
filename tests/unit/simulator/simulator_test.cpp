#include "simulator/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

RobotModel anymal() {
  return RobotModel::load(testing::source_path("config/robots/anymal.ini"));
}

// Joint PD at the nominal stance, one command per state, as a controller would send it.
class Stander {
 public:
  explicit Stander(const RobotModel& robot, double kp = 200, double kd = 4) {
    const int n = robot.num_joints();
    cmd.num_joints = n;
    cmd.mode = joint_command_t::MODE_IMPEDANCE;
    cmd.tau_ff.assign(n, 0.0);
    cmd.q_des.assign(robot.nominal_q().data(), robot.nominal_q().data() + n);
    cmd.qd_des.assign(n, 0.0);
    cmd.kp.assign(n, kp);
    cmd.kd.assign(n, kd);
  }
  CommandVerdict send(Simulator& sim) {
    cmd.seq = next_seq++;
    cmd.state_seq = sim.seq();
    return sim.set_command(cmd);
  }
  void run(Simulator& sim, int steps) {
    for (int k = 0; k < steps; ++k) {
      ASSERT_EQ(send(sim), CommandVerdict::kAccepted);
      sim.step();
    }
  }
  joint_command_t cmd;
  int64_t next_seq = 0;
};

Eigen::Vector3d base_pos(const robot_state_t& s) {
  return {s.base_pos_world[0], s.base_pos_world[1], s.base_pos_world[2]};
}

TEST(Simulator, StandsTenSecondsAtTheNominalHeightWithoutDrift) {
  const RobotModel robot = anymal();
  Simulator sim(robot, SimulatorParams{});
  const double nominal_z = robot.srbd_parameters().base_height;
  const Eigen::Vector3d start = base_pos(sim.state());
  EXPECT_NEAR(start.z(), nominal_z, 1e-12);
  Stander stander(robot);
  for (int k = 0; k < 10000; ++k) {
    stander.run(sim, 1);
    const Eigen::Vector3d p = base_pos(sim.state());
    ASSERT_LT(std::abs(p.z() - nominal_z), 0.02) << "t " << sim.time_s();
    ASSERT_LT((p - start).head<2>().norm(), 0.01) << "t " << sim.time_s();
  }
  const robot_state_t& s = sim.state();
  EXPECT_EQ(s.seq, 10000);
  EXPECT_NEAR(sim.time_s(), 10.0, 1e-9);
  EXPECT_FALSE(s.flags & robot_state_t::FLAG_FALLEN);
  EXPECT_FALSE(s.flags & robot_state_t::FLAG_WATCHDOG);
  // The ground carries the robot: contact forces sum to m g, each foot a share.
  double fz = 0;
  for (int f = 0; f < s.num_feet; ++f) {
    EXPECT_TRUE(s.foot_contact[f]) << f;
    EXPECT_GT(s.foot_force_world[f][2], 0.1 * robot.srbd_parameters().mass * 9.81 / 4) << f;
    fz += s.foot_force_world[f][2];
  }
  EXPECT_NEAR(fz, robot.srbd_parameters().mass * 9.81, 0.01 * fz);
  // Drift over the last 5 s: the stance is at rest.
  EXPECT_LT(std::abs(s.base_linvel_world[2]), 1e-3);
}

TEST(Simulator, StandsWithTheQuickStepperToo) {
  const RobotModel robot = anymal();
  SimulatorParams params;
  params.world.stepper = Stepper::kQuickStep;
  Simulator sim(robot, params);
  Stander stander(robot);
  stander.run(sim, 3000);
  EXPECT_NEAR(sim.state().base_pos_world[2], robot.srbd_parameters().base_height, 0.02);
  EXPECT_LT(std::hypot(sim.state().base_pos_world[0], sim.state().base_pos_world[1]), 0.01);
  EXPECT_FALSE(sim.fallen());
}

TEST(Simulator, DroppedFromTenCentimetresRecovers) {
  const RobotModel robot = anymal();
  SimulatorParams params;
  params.start_clearance_m = 0.10;
  Simulator sim(robot, params);
  const double nominal_z = robot.srbd_parameters().base_height;
  EXPECT_NEAR(sim.state().base_pos_world[2], nominal_z + 0.10, 1e-12);
  Stander stander(robot);
  bool touched = false;
  for (int k = 0; k < 3000; ++k) {
    stander.run(sim, 1);
    for (int f = 0; f < sim.state().num_feet; ++f) touched |= sim.state().foot_contact[f];
  }
  EXPECT_TRUE(touched);
  EXPECT_FALSE(sim.fallen());
  EXPECT_NEAR(sim.state().base_pos_world[2], nominal_z, 0.02);
  EXPECT_LT(std::abs(sim.state().base_linvel_world[2]), 0.01);
}

// Distance the feet slide (contact point speed in the ground plane, integrated) while the trunk
// is pushed; rolling of the sphere feet is not sliding.
double foot_slide_under_push(double mu, double push_n) {
  const RobotModel robot = anymal();
  SimulatorParams params;
  params.world.mu = mu;
  Simulator sim(robot, params);
  Stander stander(robot);
  stander.run(sim, 500);  // settle
  sim.push({push_n, 0, 0}, 0.5);
  double slide = 0;
  for (int k = 0; k < 1000; ++k) {
    stander.run(sim, 1);
    for (int f = 0; f < sim.world().num_feet(); ++f) {
      if (!sim.world().foot_contact(f)) continue;
      const double v = sim.world().foot_contact_point_velocity_world(f).head<2>().norm();
      slide += v * sim.world().params().dt_s / sim.world().num_feet();
    }
  }
  return slide;  // m, mean over the feet
}

TEST(Simulator, PushBelowMuMgDoesNotMakeTheFeetSlide) {
  const double mg = anymal().srbd_parameters().mass * 9.81;
  // 0.3 mu m g with mu = 1. Not more: the splayed stance already uses |Ft|/Fn ~ 0.4 at rest,
  // and a push at the COM pitches the load onto the front feet; at 0.5 mu m g the nearly
  // unloaded hind feet slide a few mm (measured, docs/simulator.md).
  const double push = 0.3 * 1.0 * mg;
  const double slide = foot_slide_under_push(1.0, push);
  EXPECT_LT(slide, 0.0005);
  // The same push with mu 0.2 (push > mu m g) slides: the check above can fail.
  const double slide_low_mu = foot_slide_under_push(0.2, push);
  EXPECT_GT(slide_low_mu, 0.02);
  std::printf("slide: mu 1: %.5f m, mu 0.2: %.5f m\n", slide, slide_low_mu);
}

TEST(Simulator, PushIsFlaggedForItsDuration) {
  const RobotModel robot = anymal();
  Simulator sim(robot, SimulatorParams{});
  Stander stander(robot);
  sim.push({10, 0, 0}, 0.005);
  for (int k = 0; k < 5; ++k) {
    stander.run(sim, 1);
    EXPECT_TRUE(sim.state().flags & robot_state_t::FLAG_PUSHING) << k;
  }
  stander.run(sim, 1);
  EXPECT_FALSE(sim.state().flags & robot_state_t::FLAG_PUSHING);
}

// Encoded states of a run with varying commands and a push.
std::vector<std::vector<uint8_t>> scripted_run(const RobotModel& robot, Stepper stepper,
                                               int steps) {
  SimulatorParams params;
  params.world.stepper = stepper;
  Simulator sim(robot, params);
  Stander stander(robot);
  std::vector<std::vector<uint8_t>> states;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < robot.num_joints(); ++i) {
      stander.cmd.q_des[i] = robot.nominal_q()[i] + 0.2 * std::sin(0.01 * k + i);
    }
    if (k == 300) sim.push({40, 20, 0}, 0.1);
    stander.run(sim, 1);
    robot_state_t s = sim.state();
    std::vector<uint8_t> bytes(s.getEncodedSize());
    s.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    states.push_back(std::move(bytes));
  }
  return states;
}

TEST(Simulator, SameCommandsGiveIdenticalStates) {
  const RobotModel robot = anymal();
  for (const Stepper stepper : {Stepper::kStep, Stepper::kQuickStep}) {
    const auto a = scripted_run(robot, stepper, 1500);
    const auto b = scripted_run(robot, stepper, 1500);
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k], b[k]) << "state " << k << " stepper " << to_string(stepper);
    }
  }
}

// ODE's default threading object is shared by all worlds (and asserted when two stepped at
// once): each world has its own, and worlds on several threads give the states of one.
TEST(Simulator, WorldsOnSeveralThreadsGiveTheStatesOfOneThread) {
  const RobotModel robot = anymal();
  const auto reference = scripted_run(robot, Stepper::kStep, 1500);
  std::vector<std::vector<std::vector<uint8_t>>> on_thread(3);
  std::vector<std::thread> pool;
  for (auto& out : on_thread) {
    pool.emplace_back([&robot, &out] { out = scripted_run(robot, Stepper::kStep, 1500); });
  }
  for (auto& t : pool) t.join();
  for (const auto& out : on_thread) EXPECT_EQ(out, reference);
}

TEST(Simulator, WatchdogTripsBetween20And25MsAfterTheLastCommand) {
  const RobotModel robot = anymal();
  Simulator sim(robot, SimulatorParams{});
  EXPECT_TRUE(sim.watchdog_tripped());  // no command yet: damping
  Stander stander(robot);
  stander.run(sim, 200);
  EXPECT_FALSE(sim.watchdog_tripped());
  const double last_command_s = sim.time_s() - 0.001;  // applied from the state before
  double tripped_at = -1;
  for (int k = 0; k < 100 && tripped_at < 0; ++k) {
    sim.step();
    if (sim.watchdog_tripped()) tripped_at = sim.time_s();
  }
  ASSERT_GT(tripped_at, 0);
  const double after = tripped_at - last_command_s;
  EXPECT_GE(after, 0.020 - 1e-9);
  EXPECT_LE(after, 0.025 + 1e-9);
  // Damping: tau = -kd qd of the state the step started from.
  const robot_state_t before = sim.state();
  sim.step();
  for (int i = 0; i < robot.num_joints(); ++i) {
    EXPECT_NEAR(sim.state().tau[i], std::clamp(-2.0 * before.qd[i], -40.0, 40.0), 1e-12) << i;
  }
  // A fresh command clears the watchdog.
  stander.run(sim, 1);
  EXPECT_FALSE(sim.watchdog_tripped());
}

TEST(Simulator, DampingModeAppliesMinusKdQd) {
  const RobotModel robot = anymal();
  Simulator sim(robot, SimulatorParams{});
  Stander stander(robot);
  stander.cmd.mode = joint_command_t::MODE_DAMPING;
  stander.run(sim, 50);
  const robot_state_t before = sim.state();
  stander.run(sim, 1);
  for (int i = 0; i < robot.num_joints(); ++i) {
    EXPECT_NEAR(sim.state().tau[i], std::clamp(-2.0 * before.qd[i], -40.0, 40.0), 1e-12) << i;
  }
}

TEST(Simulator, EachKindOfBadCommandIsRejectedCountedAndNotApplied) {
  const RobotModel robot = anymal();
  Simulator sim(robot, SimulatorParams{});
  Stander stander(robot);
  stander.run(sim, 20);
  const int64_t good_seq = sim.state().last_command_seq;
  const auto expect_rejected = [&](joint_command_t bad, CommandVerdict verdict) {
    const robot_state_t before = sim.state();
    EXPECT_EQ(sim.set_command(bad), verdict) << to_string(verdict);
    const robot_state_t& s = sim.state();
    EXPECT_TRUE(s.flags & robot_state_t::FLAG_CMD_REJECTED);
    EXPECT_EQ(s.last_command_seq, good_seq);
    EXPECT_NE(s.reject_text.find(to_string(verdict)), std::string::npos) << s.reject_text;
    const int total_before = before.rejected_size + before.rejected_nonfinite +
                             before.rejected_gains + before.rejected_out_of_order +
                             before.rejected_stale;
    const int total = s.rejected_size + s.rejected_nonfinite + s.rejected_gains +
                      s.rejected_out_of_order + s.rejected_stale;
    EXPECT_EQ(total, total_before + 1);
    // Not applied: the next step still runs the last good command (q_des nominal, kp 200).
    sim.step();
    for (int i = 0; i < robot.num_joints(); ++i) {
      ASSERT_TRUE(std::isfinite(sim.state().tau[i]));
      EXPECT_LT(std::abs(sim.state().tau[i]), 40.0);
    }
  };
  const auto fresh = [&] {
    joint_command_t c = stander.cmd;
    c.seq = stander.next_seq++;
    c.state_seq = sim.seq();
    c.q_des.assign(robot.num_joints(), 3.0);  // far away: would saturate if applied
    c.kp.assign(robot.num_joints(), 1000.0);
    return c;
  };
  joint_command_t c = fresh();
  c.num_joints = 11;
  c.tau_ff.pop_back();
  c.q_des.pop_back();
  c.qd_des.pop_back();
  c.kp.pop_back();
  c.kd.pop_back();
  expect_rejected(c, CommandVerdict::kWrongSize);
  c = fresh();
  c.mode = 7;
  expect_rejected(c, CommandVerdict::kWrongSize);
  c = fresh();
  c.q_des[3] = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(c, CommandVerdict::kNonFinite);
  c = fresh();
  c.tau_ff[0] = std::numeric_limits<double>::infinity();
  expect_rejected(c, CommandVerdict::kNonFinite);
  c = fresh();
  c.kp[5] = -1;
  expect_rejected(c, CommandVerdict::kBadGain);
  c = fresh();
  c.kd[0] = -0.1;
  expect_rejected(c, CommandVerdict::kBadGain);
  c = fresh();
  c.seq = good_seq;  // repeated
  expect_rejected(c, CommandVerdict::kOutOfOrder);
  c = fresh();
  c.state_seq = sim.seq() - 11;  // older than max_state_age (10)
  expect_rejected(c, CommandVerdict::kStale);
  c = fresh();
  c.state_seq = sim.seq() + 1;  // a state not yet published
  expect_rejected(c, CommandVerdict::kStale);

  const robot_state_t& s = sim.state();
  EXPECT_EQ(s.rejected_size, 2);
  EXPECT_EQ(s.rejected_nonfinite, 2);
  EXPECT_EQ(s.rejected_gains, 2);
  EXPECT_EQ(s.rejected_out_of_order, 1);
  EXPECT_EQ(s.rejected_stale, 2);
  // A good command clears the flag; a state 10 steps old is still fresh enough.
  joint_command_t ok = stander.cmd;
  ok.seq = stander.next_seq++;
  ok.state_seq = sim.seq() - 10;
  EXPECT_EQ(sim.set_command(ok), CommandVerdict::kAccepted);
  EXPECT_FALSE(sim.state().flags & robot_state_t::FLAG_CMD_REJECTED);
}

TEST(Simulator, TorquesAreClampedToTheUrdfLimits) {
  const RobotModel robot = anymal();
  Simulator sim(robot, SimulatorParams{});
  Stander stander(robot);
  stander.cmd.tau_ff.assign(robot.num_joints(), 100.0);
  stander.run(sim, 2);
  for (int i = 0; i < robot.num_joints(); ++i) {
    EXPECT_LE(std::abs(sim.state().tau[i]), robot.joints()[i].effort_limit + 1e-12);
  }
  EXPECT_TRUE(sim.state().flags & robot_state_t::FLAG_TORQUE_CLAMPED);
}

TEST(Simulator, ADampedSitDownIsNotAFall) {
  // No command: damping only, the robot sinks until its trunk rests on the ground, level. That
  // is what happens after every run once the controller stops: a sit-down, not a fall.
  const RobotModel robot = anymal();
  Simulator sim(robot, SimulatorParams{});
  for (int k = 0; k < 2000; ++k) sim.step();
  EXPECT_LT(sim.state().base_pos_world[2], 0.25);  // it did come down
  EXPECT_TRUE(sim.sat_down());
  EXPECT_FALSE(sim.fallen());
  EXPECT_FALSE(sim.state().flags & robot_state_t::FLAG_FALLEN);
  sim.reset();
  EXPECT_FALSE(sim.sat_down());
  EXPECT_FALSE(sim.state().flags & robot_state_t::FLAG_FALLEN);
}

TEST(Simulator, FallIsFlaggedWhenTheTrunkTilts) {
  const RobotModel robot = anymal();
  Simulator sim(robot, SimulatorParams{});
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 2.0;
  base.rotate(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX()));  // beyond 60 degrees
  sim.reset(base, robot.nominal_q());
  EXPECT_TRUE(sim.fallen());
}

}  // namespace
}  // namespace evoloco
