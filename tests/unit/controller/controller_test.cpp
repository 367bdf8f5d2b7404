// The controller's mode machine and safety, on the real ODE robot coupled in process.
#include "controller/controller.h"

#include <gtest/gtest.h>

#include "core/archive/archive_file.h"
#include "simulator/simulator.h"
#include "tests/support/archive_fixture.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

const std::string kRobotFile = testing::source_path("config/robots/anymal.ini").string();

const RobotModel& robot() {
  static const RobotModel r = RobotModel::load(kRobotFile);
  return r;
}

ControllerParams params() {
  ControllerParams p;
  p.robot_file = kRobotFile;
  p.kp = Eigen::VectorXd::Constant(12, 150);
  p.kd = Eigen::VectorXd::Constant(12, 4);
  p.stand_up_s = 0.5;
  return p;
}

archive_t random_archive() {
  return testing::random_trot_archive();
}

struct Rig {
  Rig() : Rig(params()) {}
  explicit Rig(const ControllerParams& p) : sim(robot(), SimulatorParams{}), ctrl(robot(), p) {
    sim.reset();
  }
  void run(double seconds) {
    for (int k = 0; k < static_cast<int>(seconds * 1000); ++k) {
      last_command = ctrl.tick(sim.state());
      sim.set_command(last_command);
      sim.step();
    }
  }
  void request(int8_t command, int cell = 0) {
    policy_select_t r{};
    r.command = command;
    r.cell = cell;
    last_request_ok = ctrl.request(r);
  }
  double height() const { return sim.state().base_pos_world[2]; }
  Simulator sim;
  Controller ctrl;
  bool last_request_ok = false;
  joint_command_t last_command{};
};

TEST(Controller, IdleSendsDampingUntilAskedToStand) {
  Rig rig;
  rig.run(0.05);
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_IDLE);
  EXPECT_EQ(rig.ctrl.command().mode, +joint_command_t::MODE_DAMPING);
  EXPECT_EQ(rig.ctrl.command().state_seq, rig.sim.state().seq - 1);  // answers the state it saw
}

TEST(Controller, StandsUpFromTheFloorAndHoldsTheStance) {
  Rig rig;
  rig.run(1.5);  // damping: the robot sinks to the ground
  const double lying = rig.height();
  EXPECT_LT(lying, 0.35);
  rig.request(policy_select_t::COMMAND_STAND);
  rig.run(0.5 + 1.5);
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_STAND);
  const double nominal = robot().srbd_parameters().base_height;
  EXPECT_NEAR(rig.height(), nominal, 0.03);
  for (int j = 0; j < 12; ++j) EXPECT_NEAR(rig.sim.state().q[j], robot().nominal_q()[j], 0.1);
}

TEST(Controller, WalkNeedsAnArchiveAFilledCellAndAStance) {
  Rig rig;
  rig.request(policy_select_t::COMMAND_WALK, 0);
  EXPECT_FALSE(rig.last_request_ok);  // no archive
  rig.ctrl.set_archive(random_archive());
  rig.request(policy_select_t::COMMAND_WALK, 0);
  EXPECT_FALSE(rig.last_request_ok);  // idle: stand first
  rig.request(policy_select_t::COMMAND_STAND);
  rig.run(0.7);
  rig.request(policy_select_t::COMMAND_WALK, 1);
  EXPECT_FALSE(rig.last_request_ok);  // cell 1 is empty
  rig.request(policy_select_t::COMMAND_WALK, 2);
  EXPECT_TRUE(rig.last_request_ok);
  rig.run(0.5);
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_WALK);
  EXPECT_EQ(rig.ctrl.active_cell(), 2);
  EXPECT_EQ(rig.ctrl.command().mode, +joint_command_t::MODE_IMPEDANCE);
}

TEST(Controller, StopEndsTheWalkInAStance) {
  Rig rig;
  rig.ctrl.set_archive(random_archive());
  rig.request(policy_select_t::COMMAND_STAND);
  rig.run(0.7);
  rig.request(policy_select_t::COMMAND_WALK, 4);
  rig.run(1.0);
  ASSERT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_WALK);
  rig.request(policy_select_t::COMMAND_STOP);
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_STOP);
  rig.run(1.5);
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_STAND);
  EXPECT_FALSE(rig.sim.fallen());
  rig.run(1.0);  // and it keeps standing
  EXPECT_GT(rig.height(), 0.4);
}

// Closed loop on the whole base state puts the reference where the robot is every SRBD step, so
// no spring deflection carries the weight: without the SRBD's normal forces fed forward the
// trunk sank to the 0.2 m fault within 0.3 s on every cell (docs/results.md). With them it holds
// its height like open loop.
TEST(Controller, ClosedLoopOnTheHeightKeepsTheTrunkUp) {
  const auto lowest_height_walking = [](ControllerParams p) {
    Rig rig(p);
    rig.ctrl.set_archive(random_archive());
    rig.request(policy_select_t::COMMAND_STAND);
    rig.run(0.7);
    rig.request(policy_select_t::COMMAND_WALK, 4);
    double lowest = 1e9;
    for (int k = 0; k < 600; ++k) {
      rig.run(0.001);
      lowest = std::min(lowest, rig.height());
    }
    EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_WALK);
    return lowest;
  };
  ControllerParams open = params();
  ControllerParams closed = params();
  closed.closed_loop = true;
  closed.closed_loop_scheme = ControllerParams::ClosedLoopScheme::resync;
  closed.closed_loop_channels = ClosedLoopChannels::all();
  ControllerParams tracking = params();
  tracking.closed_loop = true;
  tracking.closed_loop_scheme = ControllerParams::ClosedLoopScheme::track;
  tracking.tracking.kp_position_per_s2 = tracking.tracking.kp_orientation_per_s2 = 100;
  tracking.tracking.kd_position_per_s = tracking.tracking.kd_orientation_per_s = 20;
  tracking.tracking.swing_from_measured = PlanTrackingParams::SwingFrame::full;
  const double open_lowest = lowest_height_walking(open);
  const double closed_lowest = lowest_height_walking(closed);
  const double tracking_lowest = lowest_height_walking(tracking);
  EXPECT_GT(open_lowest, 0.4);
  EXPECT_GT(closed_lowest, open_lowest - 0.03);
  EXPECT_GT(tracking_lowest, open_lowest - 0.03);
}

TEST(Controller, TrackingSchemeMeasuresAgainstItsOwnPlanAndReportsTheError) {
  ControllerParams p = params();
  p.closed_loop = true;
  p.closed_loop_scheme = ControllerParams::ClosedLoopScheme::track;
  p.tracking.kp_position_per_s2 = p.tracking.kp_orientation_per_s2 = 100;
  p.tracking.kd_position_per_s = p.tracking.kd_orientation_per_s = 20;
  Rig rig(p);
  rig.ctrl.set_archive(random_archive());
  rig.request(policy_select_t::COMMAND_STAND);
  rig.run(0.7);
  rig.request(policy_select_t::COMMAND_WALK, 4);
  rig.run(0.5);
  ASSERT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_WALK);
  // The plan is the reference itself (never re-synchronised), and the tracker sees it.
  EXPECT_EQ(rig.ctrl.nominal_reference(), rig.ctrl.reference());
  ASSERT_NE(rig.ctrl.tracker(), nullptr);
  const PlanError& e = rig.ctrl.tracker()->error();
  EXPECT_LT(e.com_pos.norm(), 0.05);
  EXPECT_LT(e.rotation.norm(), 0.1);
  // The corrective wrench is the PD law on that error (mass times the gains).
  const Eigen::Vector3d expected =
      robot().srbd_parameters().mass * (100 * e.com_pos + 20 * e.com_vel);
  EXPECT_LT((rig.ctrl.tracker()->asked_force_world() - expected).norm(), 1e-9);
  // Open loop has no tracker.
  Rig open;
  EXPECT_EQ(open.ctrl.tracker(), nullptr);
}

TEST(Controller, JumpArchivesCommandTheJumpDamping) {
  ControllerParams p = params();
  p.jump_kd = Eigen::VectorXd::Constant(12, 9);
  for (const bool jump : {false, true}) {
    Rig rig(p);
    rig.ctrl.set_archive(jump ? testing::random_jump_archive() : random_archive());
    rig.request(policy_select_t::COMMAND_STAND);
    rig.run(0.1);
    ASSERT_EQ(rig.last_command.mode, +joint_command_t::MODE_IMPEDANCE) << "jump " << jump;
    for (int j = 0; j < 12; ++j) EXPECT_EQ(rig.last_command.kd[j], jump ? 9.0 : 4.0) << j;
  }
  // Without a jump kd, a jump archive keeps kd.
  Rig rig(params());
  rig.ctrl.set_archive(testing::random_jump_archive());
  rig.request(policy_select_t::COMMAND_STAND);
  rig.run(0.1);
  EXPECT_EQ(rig.last_command.kd[0], 4.0);
  // One of the wrong length is refused, not ignored.
  p.jump_kd = Eigen::VectorXd::Constant(3, 9);
  EXPECT_THROW(Controller(robot(), p), std::invalid_argument);
}

TEST(Controller, StaleStateDampsAndLatchesAFault) {
  Rig rig;
  rig.request(policy_select_t::COMMAND_STAND);
  rig.run(0.7);
  const joint_command_t& c = rig.ctrl.tick_stale("no robot state for 60 ms");
  EXPECT_EQ(c.mode, +joint_command_t::MODE_DAMPING);
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_DAMP);
  EXPECT_TRUE(rig.ctrl.status().faults & controller_status_t::FAULT_STALE_STATE);
  rig.run(0.1);  // states again: still damping until a new stand request
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_DAMP);
  rig.request(policy_select_t::COMMAND_STAND);
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_STAND_UP);
  EXPECT_EQ(rig.ctrl.status().faults, 0);
}

TEST(Controller, ExcessiveTiltDamps) {
  Rig rig;
  rig.request(policy_select_t::COMMAND_STAND);
  rig.run(0.7);
  robot_state_t tilted = rig.sim.state();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  tilted.base_quat_world[0] = q.w();
  tilted.base_quat_world[1] = q.x();
  tilted.base_quat_world[2] = q.y();
  tilted.base_quat_world[3] = q.z();
  rig.ctrl.tick(tilted);
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_DAMP);
  EXPECT_TRUE(rig.ctrl.status().faults & controller_status_t::FAULT_TILT);
  EXPECT_EQ(rig.ctrl.command().mode, +joint_command_t::MODE_DAMPING);
}

TEST(Controller, ARobotWithTheWrongJointCountIsAFault) {
  Rig rig;
  robot_state_t s = rig.sim.state();
  s.num_joints = 11;
  s.q.pop_back();
  rig.ctrl.tick(s);
  EXPECT_EQ(rig.ctrl.mode(), +controller_status_t::MODE_DAMP);
  EXPECT_NE(rig.ctrl.status().fault_text.find("11 joints"), std::string::npos);
}

TEST(Controller, ArchiveForAnotherRobotIsRefused) {
  Rig rig;
  archive_t a = random_archive();
  a.num_inputs = 30;
  a.num_outputs = 15;  // five feet
  EXPECT_THROW(rig.ctrl.set_archive(a), std::invalid_argument);
  EXPECT_FALSE(rig.ctrl.has_archive());
}

}  // namespace
}  // namespace evoloco
