#include "controller/srbd_reference.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "controller/wbik.h"
#include "core/srbd/srbd_config.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

// The trot model of config/evolver/trot.ini with this project's robot.
std::unique_ptr<SrbdWorld> trot_world() {
  std::ifstream in(testing::source_path("config/evolver/trot.ini"));
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  Config cfg("test", "test");
  add_srbd_options(cfg.options());
  cfg.parse_ini_text(
      text, "trot.ini",
      {"--robot.description", testing::source_path("config/robots/anymal.ini").string()});
  return std::make_unique<SrbdWorld>(srbd_setup(cfg));
}

std::vector<float> small_random_policy(const PolicyShape& shape, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  std::vector<float> p(shape.num_params());
  for (float& x : p) x = u(rng);
  return p;
}

const Eigen::Vector3d kComBody(0, 0, -0.0355);

TEST(SrbdReference, MatchesTheSrbdStatesAtItsStepsAndIsSmoothBetween) {
  const auto world = trot_world();
  const PolicyRunner& runner = world->runner();
  const auto params = small_random_policy(runner.shape(), 1);
  SrbdReference ref(runner, kComBody, 0.15);
  ref.start(params, 0, 0, 0, 0.0);

  // The same policy stepped directly.
  SrbdState s = runner.model().initial_state();
  const double dt = runner.model().parameters().options.dt_s;
  Eigen::Vector3d last = ref.sample().base_pos_world;
  for (int k = 1; k <= 200; ++k) {
    runner.step(s, params);
    for (int sub = 0; sub < 10; ++sub) {
      const ReferenceSample& r = ref.advance(dt / 10, nullptr);
      // Between samples the trunk moves by at most what 1 ms at a few m/s allows.
      EXPECT_LT((r.base_pos_world - last).norm(), 0.01);
      last = r.base_pos_world;
    }
    // At t = k dt the interpolation lands on state k (COM = trunk + R com_body).
    const ReferenceSample& r = ref.sample();
    ASSERT_NEAR(r.t_s, k * dt, 1e-9);
    EXPECT_LT((r.com_pos_world - s.p_world).norm(), 1e-9) << "step " << k;
    EXPECT_LT((r.base_pos_world + r.base_rot_world * kComBody - s.p_world).norm(), 1e-9);
    EXPECT_LT((r.base_rot_world - s.R_world_body).norm(), 1e-9);
  }
}

TEST(SrbdReference, SwingFeetLeaveAndLandOnTheirFootholdsWithClearance) {
  const auto world = trot_world();
  const PolicyRunner& runner = world->runner();
  const auto params = small_random_policy(runner.shape(), 2);
  SrbdReference ref(runner, kComBody, 0.15);
  ref.start(params, 1.0, 2.0, 0.5, 0.0);  // anchored away from the origin
  const double dt_ctrl = 0.001;
  std::array<bool, kMaxFeet> was_stance{};
  std::array<Eigen::Vector3d, kMaxFeet> last{};
  std::array<double, kMaxFeet> apex{};
  for (int i = 0; i < 4; ++i) {
    was_stance[i] = ref.sample().stance[i];
    last[i] = ref.sample().foot_pos_world[i];
  }
  int touchdowns = 0;
  for (int k = 0; k < 1500; ++k) {
    const ReferenceSample& r = ref.advance(dt_ctrl, nullptr);
    for (int i = 0; i < 4; ++i) {
      // Continuous foot paths: no jump at lift-off or touch-down.
      EXPECT_LT((r.foot_pos_world[i] - last[i]).norm(), 0.02) << "foot " << i << " t " << r.t_s;
      if (!r.stance[i]) apex[i] = std::max(apex[i], r.foot_pos_world[i].z());
      if (r.stance[i] && !was_stance[i]) {  // touch-down: on the ground, apex reached
        EXPECT_NEAR(r.foot_pos_world[i].z(), 0.0, 1e-9);
        EXPECT_NEAR(apex[i], 0.15, 0.01) << "foot " << i;
        apex[i] = 0;
        ++touchdowns;
      }
      if (r.stance[i]) {
        EXPECT_EQ(r.foot_vel_world[i].norm(), 0.0);
      }
      was_stance[i] = r.stance[i];
      last[i] = r.foot_pos_world[i];
    }
  }
  EXPECT_GE(touchdowns, 8);  // 1.5 s of trot: every foot lands at least twice
}

TEST(SrbdReference, AnchorPlacesTheWalkWhereTheRobotStands) {
  const auto world = trot_world();
  SrbdReference ref(world->runner(), kComBody, 0.15);
  ref.start(small_random_policy(world->runner().shape(), 3), 2.0, -1.0, M_PI / 2, 0.0);
  const ReferenceSample& r = ref.sample();
  EXPECT_NEAR(r.com_pos_world.x(), 2.0, 1e-3);
  EXPECT_NEAR(r.com_pos_world.y(), -1.0, 1e-3);
  EXPECT_NEAR(std::atan2(r.base_rot_world(1, 0), r.base_rot_world(0, 0)), M_PI / 2, 1e-3);
}

TEST(SrbdReference, ClosedLoopTakesTheMeasuredHorizontalState) {
  const auto world = trot_world();
  SrbdReference ref(world->runner(), kComBody, 0.15);
  ref.start(small_random_policy(world->runner().shape(), 4), 0, 0, 0, 1.0);
  MeasuredBase m;
  m.pos_world = Eigen::Vector3d(0.3, -0.2, 0.45);
  m.rot_world = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).matrix();
  m.linvel_world = Eigen::Vector3d(0.5, 0, 0);
  m.angvel_body = Eigen::Vector3d::Zero();
  for (int k = 0; k < 20; ++k) ref.advance(0.001, &m);  // two SRBD steps
  const ReferenceSample& r = ref.sample();
  // Horizontal position follows the measurement (plus one step of motion), height does not.
  EXPECT_NEAR(r.base_pos_world.x(), 0.3 + 0.5 * 0.01, 0.01);
  EXPECT_NEAR(r.base_pos_world.y(), -0.2, 0.01);
  EXPECT_GT(std::abs(r.base_pos_world.z() - 0.45), 0.01);
  EXPECT_NEAR(std::atan2(r.base_rot_world(1, 0), r.base_rot_world(0, 0)), 0.2, 0.01);
}

TEST(SrbdReference, ClosedLoopGainAndChannelsChooseWhatIsFedBack) {
  const auto world = trot_world();
  const std::vector<float> params = small_random_policy(world->runner().shape(), 4);
  MeasuredBase m;
  m.pos_world = Eigen::Vector3d(0.3, -0.2, 0.45);
  m.rot_world = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).matrix();
  m.linvel_world = Eigen::Vector3d::Zero();
  m.angvel_body = Eigen::Vector3d::Zero();
  const auto run = [&](double gain, const ClosedLoopChannels& ch) {
    SrbdReference ref(world->runner(), kComBody, 0.15);
    ref.start(params, 0, 0, 0, gain, ch);
    for (int k = 0; k < 20; ++k) ref.advance(0.001, &m);
    return ref.sample();
  };
  const ReferenceSample open = run(0.0, {});
  // Half gain: about half of the way towards the measurement per SRBD step (two steps: 3/4).
  const ReferenceSample half = run(0.5, {});
  EXPECT_NEAR(half.base_pos_world.x() - open.base_pos_world.x(),
              0.75 * (0.3 - open.base_pos_world.x()), 0.02);
  // Yaw only: the position stays the open-loop one, the heading moves.
  const ReferenceSample yaw_only = run(1.0, {false, false, true, false});
  EXPECT_NEAR(yaw_only.base_pos_world.x(), open.base_pos_world.x(), 1e-3);
  EXPECT_NEAR(yaw_only.base_pos_world.y(), open.base_pos_world.y(), 1e-3);
  EXPECT_NEAR(std::atan2(yaw_only.base_rot_world(1, 0), yaw_only.base_rot_world(0, 0)), 0.2, 0.01);
}

TEST(SrbdReference, ClosedLoopOnAllChannelsTakesTheWholeBaseStateAndTheStanceFeet) {
  const auto world = trot_world();
  SrbdReference ref(world->runner(), kComBody, 0.15);
  ref.start(small_random_policy(world->runner().shape(), 4), 0, 0, 0, 1.0,
            ClosedLoopChannels::all());
  const ReferenceSample start = ref.sample();
  MeasuredBase m;
  m.pos_world = Eigen::Vector3d(0.1, 0.05, 0.43);
  m.rot_world = (Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) *
                 Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                    .matrix();
  m.linvel_world = Eigen::Vector3d::Zero();
  m.angvel_body = Eigen::Vector3d::Zero();
  for (int i = 0; i < start.num_feet; ++i)
    m.foot_pos_world[i] = start.foot_pos_world[i] + Eigen::Vector3d(0.02, -0.01, 0);
  // Re-synchronised at the start of the second SRBD step: the sample there is the measurement.
  for (int k = 0; k < 10; ++k) ref.advance(0.001, &m);
  const ReferenceSample& r = ref.sample();
  EXPECT_NEAR((r.base_pos_world - m.pos_world).norm(), 0, 1e-9);
  EXPECT_NEAR(rotation_log(r.base_rot_world.transpose() * m.rot_world).norm(), 0, 1e-9);
  int stance = 0;
  for (int i = 0; i < r.num_feet; ++i) {
    if (!r.stance[i]) continue;
    ++stance;
    EXPECT_NEAR(r.foot_pos_world[i].x(), m.foot_pos_world[i].x(), 1e-9) << "foot " << i;
    EXPECT_NEAR(r.foot_pos_world[i].y(), m.foot_pos_world[i].y(), 1e-9) << "foot " << i;
    EXPECT_NEAR(r.foot_pos_world[i].z(), 0, 1e-9);  // the SRBD's ground
  }
  EXPECT_GT(stance, 0);
}

}  // namespace
}  // namespace evoloco
