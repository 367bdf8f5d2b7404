// The identity check of the closed loop: a robot that reports exactly the SRBD's own open-loop
// state (as a robot_state_t: trunk origin, not COM; quaternion w x y z; linear velocity of the
// trunk origin in world; angular velocity in body axes; joint angles whose forward kinematics
// put the feet on the SRBD's footholds) must leave the re-synchronised SRBD on its open-loop
// trajectory to round-off. Any difference is a conversion bug between the SRBD and the robot.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "controller/controller.h"
#include "core/srbd/srbd_config.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

const std::string kRobotFile = testing::source_path("config/robots/anymal.ini").string();

const RobotModel& robot() {
  static const RobotModel r = RobotModel::load(kRobotFile);
  return r;
}

std::unique_ptr<SrbdWorld> world_of(const std::string& config) {
  std::ifstream in(testing::source_path(config));
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  Config cfg("test", "test");
  add_srbd_options(cfg.options());
  cfg.parse_ini_text(text, config, {"--robot.description", kRobotFile});
  return std::make_unique<SrbdWorld>(srbd_setup(cfg));
}

std::vector<float> small_random_policy(const PolicyShape& shape, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  std::vector<float> p(shape.num_params());
  for (float& x : p) x = u(rng);
  return p;
}

// SRBD state (COM, in the SRBD frame) -> what a robot standing in the world reports, with the
// walk anchored at (ax, ay, ayaw). Joint angles by a converged IK of the feet.
robot_state_t robot_state_of(const SrbdState& s, const Eigen::Vector3d& com_body, double ax,
                             double ay, double ayaw, Wbik& ik, Eigen::VectorXd& q) {
  const Eigen::Matrix3d Ra = Eigen::AngleAxisd(ayaw, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Vector3d pa(ax, ay, 0);
  const Eigen::Matrix3d R = Ra * s.R_world_body;
  const Eigen::Vector3d com_offset = R * com_body;
  const Eigen::Vector3d omega_world = R * s.omega_body;
  const Eigen::Vector3d trunk = Ra * s.p_world + pa - com_offset;
  const Eigen::Vector3d trunk_vel = Ra * s.v_world - omega_world.cross(com_offset);
  WbikTargets t;
  t.base.pos_world = trunk;
  t.base.rot_world = R;
  for (int i = 0; i < robot().num_legs(); ++i) {
    // Stance feet on their SRBD footholds; a swing foot at its lift-off point, lifted.
    const FootState& f = s.feet[i];
    t.foot_pos_world[i] =
        Ra * f.position_world + pa +
        Eigen::Vector3d(0, 0, robot().legs()[i].foot_radius + (f.stance ? 0 : 0.05));
  }
  BasePose base = t.base;
  ik.solve(t, base, q);
  robot_state_t st{};
  st.num_joints = robot().num_joints();
  st.q.assign(q.data(), q.data() + q.size());
  st.qd.assign(st.num_joints, 0.0);
  st.tau.assign(st.num_joints, 0.0);
  const Eigen::Quaterniond quat(R);
  st.base_quat_world[0] = quat.w();
  st.base_quat_world[1] = quat.x();
  st.base_quat_world[2] = quat.y();
  st.base_quat_world[3] = quat.z();
  for (int a = 0; a < 3; ++a) {
    st.base_pos_world[a] = trunk[a];
    st.base_linvel_world[a] = trunk_vel[a];
    st.base_angvel_body[a] = s.omega_body[a];
  }
  return st;
}

// steps: SRBD steps compared; short enough that the small random policy keeps its feet within
// the legs' reach (the IK must converge for the joint angles to be exact).
void expect_identity(const std::string& config, int steps) {
  const auto world = world_of(config);
  const PolicyRunner& runner = world->runner();
  const auto params = small_random_policy(runner.shape(), 7);
  const Eigen::Vector3d com_body = robot().srbd_parameters().com_body;
  const double ax = 1.5, ay = -0.7, ayaw = 2.1;  // away from the origin: the anchor converts too
  const double dt_srbd = runner.model().parameters().options.dt_s;
  const double dt_ctrl = 0.001;
  const int ticks_per_step = static_cast<int>(std::lround(dt_srbd / dt_ctrl));

  WbikOptions o;
  o.max_iterations = 50;
  o.tolerance_m = 1e-12;
  o.max_task_step = 1.0;
  o.dt_s = 100.0;  // no velocity limit: a converged pose, not one tick's move
  o.damping = 1e-12;
  Wbik ik(robot(), o);
  Wbik fk(robot(), WbikOptions{});
  Eigen::VectorXd q = robot().nominal_q();

  SrbdReference closed(runner, com_body, 0.15);
  closed.start(params, ax, ay, ayaw, 1.0, ClosedLoopChannels::all());
  SrbdState open = runner.model().initial_state();  // state k of the open-loop episode
  double worst_p = 0, worst_v = 0, worst_R = 0, worst_w = 0, worst_feet = 0;
  for (int k = 1; k <= steps; ++k) {
    runner.step(open, params);  // now state k: what the robot reports at t = k dt
    const robot_state_t st = robot_state_of(open, com_body, ax, ay, ayaw, ik, q);
    Eigen::VectorXd q_meas(st.num_joints);
    for (int j = 0; j < st.num_joints; ++j) q_meas[j] = st.q[j];
    const MeasuredBase m = measured_base_of(st, q_meas, robot(), fk);
    for (int tick = 0; tick < ticks_per_step; ++tick) closed.advance(dt_ctrl, &m);
    // At t = k dt the closed loop re-synchronised state k with the measurement and stepped it;
    // the difference it recorded is measured minus its own state k.
    const ResyncDifference& d = closed.last_difference();
    ASSERT_NEAR(d.t_s, k * dt_srbd, 1e-9);
    worst_p = std::max(worst_p, d.com_pos.norm());
    worst_v = std::max(worst_v, d.com_vel.norm());
    worst_R = std::max(worst_R, d.rotation.norm());
    worst_w = std::max(worst_w, d.angvel.norm());
    worst_feet = std::max(worst_feet, d.stance_foot_xy_max);
    EXPECT_LT(d.stance_foot_z_max, 1e-9) << "step " << k;
    // And the state it stepped to is the open-loop state k + 1.
    SrbdState next = open;
    runner.step(next, params);
    const SrbdState& c = closed.srbd_state();
    ASSERT_LT((c.p_world - next.p_world).norm(), 1e-9) << "step " << k;
    ASSERT_LT((c.v_world - next.v_world).norm(), 1e-9) << "step " << k;
    ASSERT_LT((c.R_world_body - next.R_world_body).norm(), 1e-9) << "step " << k;
    ASSERT_LT((c.omega_body - next.omega_body).norm(), 1e-8) << "step " << k;
    for (int i = 0; i < c.num_feet; ++i) {
      ASSERT_EQ(c.feet[i].stance, next.feet[i].stance) << "step " << k << " foot " << i;
      ASSERT_EQ(c.feet[i].phase, next.feet[i].phase) << "step " << k << " foot " << i;
      ASSERT_LT((c.feet[i].position_world - next.feet[i].position_world).norm(), 1e-9)
          << "step " << k << " foot " << i;
    }
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_v, 1e-9);
  EXPECT_LT(worst_R, 1e-9);
  EXPECT_LT(worst_w, 1e-9);
  EXPECT_LT(worst_feet, 1e-9);
}

TEST(ClosedLoopIdentity, AnOpenLoopRobotReplaysTheOpenLoopTrotToRoundOff) {
  expect_identity("config/evolver/trot.ini", 150);
}

TEST(ClosedLoopIdentity, AnOpenLoopRobotReplaysTheOpenLoopJumpToRoundOff) {
  expect_identity("config/evolver/jump.ini", 100);
}

TEST(ClosedLoopIdentity, AnOpenLoopRobotReplaysTheOpenLoopWithUrdfLegsToRoundOff) {
  expect_identity("config/evolver/trot-robust.ini", 150);
}

}  // namespace
}  // namespace evoloco
