// Gait phase schedules, the heading descriptor and the fitness formula.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/srbd/descriptor.h"
#include "core/srbd/episode.h"
#include "core/srbd/gait.h"

namespace evoloco {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Gait, TrotSwingsDiagonalPairsInTurn) {
  const Gait g = Gait::trot();
  ASSERT_EQ(g.num_feet, 4);
  // Feet LF RF LH RH: LF+RH swing for steps 0..24, all stand 25..34, RF+LH swing 35..59.
  for (int t = 0; t < 120; ++t) {
    const int k = t % 60;
    const bool pair_a = g.in_swing(g.initial_phase[0] + t);  // LF
    const bool pair_b = g.in_swing(g.initial_phase[1] + t);  // RF
    EXPECT_EQ(pair_a, g.in_swing(g.initial_phase[3] + t)) << "LF and RH differ at " << t;
    EXPECT_EQ(pair_b, g.in_swing(g.initial_phase[2] + t)) << "RF and LH differ at " << t;
    EXPECT_EQ(pair_a, k < 25) << t;
    EXPECT_EQ(pair_b, k >= 35) << t;
  }
}

TEST(Gait, JumpMovesAllFeetTogetherStartingInStance) {
  const Gait g = Gait::jump();
  for (int t = 0; t < 120; ++t) {
    const bool swing = g.in_swing(g.initial_phase[0] + t);
    for (int i = 1; i < 4; ++i) EXPECT_EQ(g.in_swing(g.initial_phase[i] + t), swing);
    // Phases start at 20: stance for steps 0..39, flight for 40..59.
    EXPECT_EQ(swing, t % 60 >= 40) << t;
  }
}

TEST(Gait, RejectsBadSchedules) {
  EXPECT_THROW(Gait::make("x", 60, 60, {0, 0}), std::invalid_argument);
  EXPECT_THROW(Gait::make("x", 60, 10, {0, -1}), std::invalid_argument);
  EXPECT_THROW(Gait::make("x", 60, 10, {0, 0, 0, 0, 0, 0, 0, 0, 0}), std::invalid_argument);
}

TEST(Descriptor, BinsAtTheEdges) {
  const int k = 180;
  const double d = 2 * kPi / k;
  EXPECT_EQ(heading_cell(-kPi, k), 0);
  EXPECT_EQ(heading_cell(kPi, k), 0);  // +pi is the same direction as -pi
  EXPECT_EQ(heading_cell(std::nextafter(kPi, 0.0), k), k - 1);
  EXPECT_EQ(heading_cell(0.0, k), 90);
  EXPECT_EQ(heading_cell(-1e-12, k), 89);
  EXPECT_EQ(heading_cell(-kPi + d * 1.0001, k), 1);
  EXPECT_EQ(heading_cell(-kPi + d * 0.9999, k), 0);
  // atan2 of the displacement: straight back along -x with y = +0 / -0.
  EXPECT_EQ(heading_cell(std::atan2(0.0, -1.0), k), 0);
  EXPECT_EQ(heading_cell(std::atan2(-0.0, -1.0), k), 0);
  for (int c = 0; c < k; ++c) EXPECT_EQ(heading_cell(cell_center_heading(c, k), k), c);
}

TEST(Descriptor, DesiredYawWalksBackwardsToTargetsBehind) {
  EXPECT_NEAR(desired_yaw(1, 0), 0, 1e-12);
  EXPECT_NEAR(desired_yaw(1, 1), kPi / 4, 1e-12);
  EXPECT_NEAR(desired_yaw(0, 1), kPi / 2, 1e-12);  // x = 0 counts as in front
  EXPECT_NEAR(desired_yaw(-1, 0), 0, 1e-12);       // straight back: face forward
  EXPECT_NEAR(desired_yaw(-1, 1), -kPi / 4, 1e-12);
  EXPECT_NEAR(desired_yaw(-1, -1), kPi / 4, 1e-12);
  for (double a = -3.1; a < 3.1; a += 0.1) {
    const double y = desired_yaw(std::cos(a), std::sin(a));
    EXPECT_LE(std::abs(y), kPi / 2 + 1e-12);
  }
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi), -kPi, 1e-12);
}

TEST(Fitness, DistanceMinusWeightedPenalties) {
  FitnessWeights w;
  EpisodeSums s;
  // A straight walk along heading 30 degrees with the body facing it: only the distance.
  const double th = kPi / 6;
  for (int t = 1; t <= 100; ++t) {
    const double x = 0.01 * t * std::cos(th), y = 0.01 * t * std::sin(th);
    ++s.steps;
    s.xx += x * x;
    s.yy += y * y;
    s.xy += x * y;
    s.cos_yaw += std::cos(th);
    s.sin_yaw += std::sin(th);
  }
  EXPECT_NEAR(episode_fitness(s, std::cos(th), std::sin(th), 100, w), 1.0, 1e-9);
  // Facing 90 degrees off: yaw term 1 - cos(90 deg) = 1, weighted.
  EpisodeSums turned = s;
  turned.cos_yaw = 100 * std::cos(th + kPi / 2);
  turned.sin_yaw = 100 * std::sin(th + kPi / 2);
  EXPECT_NEAR(episode_fitness(turned, std::cos(th), std::sin(th), 100, w), 1.0 - w.yaw, 1e-9);
  // Walking backwards to a target behind with the body facing forward costs nothing.
  EpisodeSums back;
  back.steps = 1;
  back.xx = 1;
  back.cos_yaw = 1;
  EXPECT_NEAR(episode_fitness(back, -1, 0, 1, w), 1.0, 1e-9);
  // A lateral detour of 0.5 m RMS, tilt, height, box and falls, each with its weight.
  EpisodeSums side;
  side.steps = 2;
  side.xx = 2 * 1.0;
  side.yy = 2 * 0.25;  // y = +-0.5 with x = 1: xy sums to 0
  side.cos_yaw = 2;
  side.tilt2 = 2 * 0.01;
  side.height2 = 2 * 0.0025;
  side.box = 2 * 0.02;
  side.fallen_steps = 1;
  EXPECT_NEAR(
      episode_fitness(side, 1, 0, 4, w),
      1.0 - w.lateral * 0.5 - w.tilt * 0.01 - w.height * 0.0025 - w.box * 0.02 - w.fall * 0.25,
      1e-9);
  // fall_event is paid once by an episode that fell, whatever the fallen fraction.
  FitnessWeights we = w;
  we.fall_event = 20.0;
  EXPECT_NEAR(episode_fitness(side, 1, 0, 4, we), episode_fitness(side, 1, 0, 4, w) - 20.0, 1e-9);
  side.fallen_steps = 0;
  EXPECT_NEAR(episode_fitness(side, 1, 0, 4, we), episode_fitness(side, 1, 0, 4, w), 1e-9);
}

// The batched evaluator scores with the heading it already has (episode_fitness_with_heading):
// the same number, bit for bit, as episode_fitness (which takes it from atan2). Random sums and
// displacements in every quadrant (and on the axes), with and without the fall terms.
TEST(Fitness, WithTheHeadingIsTheSameNumber) {
  std::mt19937_64 gen(17);
  std::uniform_real_distribution<double> pos(-6, 6), sum(0, 3000), unit(-1, 1);
  FitnessWeights w, we;
  we.fall_event = 20;
  we.fall = 10;
  int checked = 0;
  for (int k = 0; k < 200000; ++k) {
    EpisodeSums s;
    s.steps = 1 + static_cast<int>(gen() % 1000);
    s.xx = sum(gen);
    s.yy = sum(gen);
    s.xy = 0.5 * sum(gen) * unit(gen);
    s.cos_yaw = s.steps * unit(gen);
    s.sin_yaw = s.steps * unit(gen);
    s.tilt2 = 0.01 * sum(gen);
    s.height2 = 0.001 * sum(gen);
    s.box = 0.01 * sum(gen);
    s.fallen_steps = gen() % 3 == 0 ? 1 : 0;
    s.lost_steps = static_cast<int>(gen() % 50);
    double x = pos(gen), y = pos(gen);
    if (k % 97 == 0) x = 0;
    if (k % 89 == 0) y = 0;
    for (const FitnessWeights& fw : {w, we}) {
      const double a = episode_fitness(s, x, y, 1000, fw);
      const double b = episode_fitness_with_heading(s, x, y, std::atan2(y, x), 1000, fw);
      ASSERT_EQ(a, b) << "x " << x << ", y " << y << ", sample " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 400000);
}

}  // namespace
}  // namespace evoloco
