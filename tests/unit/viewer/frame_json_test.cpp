#include "viewer/frame_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace evoloco {
namespace {

robot_state_t sample_state(int64_t utime) {
  robot_state_t s{};
  s.utime = utime;
  s.seq = utime / 1000;
  s.num_joints = 2;
  s.joint_names = {"a", "b"};
  s.q = {0.123456, std::numeric_limits<double>::quiet_NaN()};
  s.qd = s.tau = {0, 0};
  s.base_pos_world[0] = 1.00004;
  s.base_pos_world[2] = 0.5;
  s.base_quat_world[0] = 1;
  s.num_feet = 1;
  s.foot_names = {"f"};
  s.foot_contact = {1};
  s.foot_force_world = {{1.04, 2.0, 300.06}};
  s.flags = robot_state_t::FLAG_FALLEN;
  return s;
}

TEST(FrameJson, StateIsRoundedAndNonFiniteBecomesZero) {
  const auto j = state_json(sample_state(2'500'000));
  EXPECT_DOUBLE_EQ(j.at("t").get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(j.at("j").at(0).get<double>(), 0.1235);
  EXPECT_EQ(j.at("j").at(1).get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j.at("base").at("p").at(0).get<double>(), 1.0);
  EXPECT_EQ(j.at("contact").at(0), true);
  EXPECT_NEAR(j.at("force").at(0).at(2).get<double>(), 300.1, 1e-9);
  EXPECT_EQ(j.at("flags"), robot_state_t::FLAG_FALLEN);
}

TEST(FrameJson, StatusNamesModeAndFaults) {
  controller_status_t s{};
  s.mode = controller_status_t::MODE_DAMP;
  s.active_cell = 42;
  s.faults = +controller_status_t::FAULT_TILT | +controller_status_t::FAULT_ROBOT;
  s.fault_text = "tilt 0.9 rad";
  const auto j = status_json(s);
  EXPECT_EQ(j.at("mode_name"), "damp");
  EXPECT_EQ(j.at("cell"), 42);
  EXPECT_EQ(j.at("fault_names"), nlohmann::json::array({"tilt", "robot"}));
  EXPECT_EQ(j.at("fault_text"), "tilt 0.9 rad");
  EXPECT_STREQ(mode_name(99), "unknown");
}

TEST(FrameJson, ArchiveKeepsFilledCellsWithHeadingDistanceFitness) {
  archive_t a{};
  a.archive_id = "abc";
  a.gait = "trot";
  a.num_cells = 3;
  a.cells.resize(3);
  a.cells[1].filled = true;
  a.cells[1].fitness = 2.5;
  a.cells[1].heading_rad = M_PI / 2;
  a.cells[1].final_x = 0.0;
  a.cells[1].final_y = 3.0;
  const auto j = archive_json(a);
  EXPECT_EQ(j.at("filled"), 1);
  ASSERT_EQ(j.at("cells").size(), 1u);
  const auto& c = j.at("cells").at(0);
  EXPECT_EQ(c.at("i"), 1);
  EXPECT_DOUBLE_EQ(c.at("heading_deg").get<double>(), 90.0);
  EXPECT_DOUBLE_EQ(c.at("distance").get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(c.at("fitness").get<double>(), 2.5);
}

TEST(FrameBuilder, AttachesNewestReferenceAndStatusOnlyOnChangeWhenAsked) {
  FrameBuilder b;
  EXPECT_FALSE(b.frame(sample_state(0)).contains("ref"));
  srbd_reference_t r{};
  r.cell = 7;
  r.base_quat_world[0] = 1;
  r.num_feet = 1;
  r.foot_pos_world = {{0.3, 0.2, 0.03}};
  r.foot_vel_world = {{0, 0, 0}};
  r.foot_stance = {0};
  r.foot_force_world = {{0, 0, 0}};
  r.foot_phase = {3};
  b.on_reference(r);
  controller_status_t s{};
  s.mode = controller_status_t::MODE_WALK;
  b.on_status(s);
  const auto f1 = b.frame(sample_state(1000), true);
  EXPECT_EQ(f1.at("ref").at("cell"), 7);
  EXPECT_EQ(f1.at("ref").at("stance").at(0), false);
  EXPECT_EQ(f1.at("status").at("mode_name"), "walk");
  EXPECT_FALSE(b.frame(sample_state(2000), true).contains("status"));  // unchanged
  EXPECT_TRUE(b.frame(sample_state(3000), false).contains("status"));
  s.mode = controller_status_t::MODE_STOP;
  b.on_status(s);
  EXPECT_EQ(b.frame(sample_state(4000), true).at("status").at("mode_name"), "stop");
}

TEST(FrameSampler, TakesOneStateAtEachPeriodBoundary) {
  FrameSampler sampler(30);
  std::vector<int64_t> taken;
  for (int64_t us = 1'000'000; us <= 3'000'000; us += 1000) {
    if (sampler.take(us * 1e-6)) taken.push_back(us);
  }
  // 2 s at 30 Hz: the boundaries t0 + k/30 for k = 0..60.
  ASSERT_EQ(taken.size(), 61u);
  EXPECT_EQ(taken.front(), 1'000'000);
  for (size_t k = 0; k < taken.size(); ++k) {
    const double boundary = 1.0 + k / 30.0;
    EXPECT_GE(taken[k] * 1e-6 + 1e-9, boundary) << k;
    EXPECT_LT(taken[k] * 1e-6, boundary + 0.001 + 1e-9) << k;  // the first state after it
  }
}

TEST(FrameSampler, SkipsGapsAndRestartsWhenTimeGoesBack) {
  FrameSampler sampler(10);
  EXPECT_TRUE(sampler.take(0.0));
  EXPECT_FALSE(sampler.take(0.05));
  EXPECT_TRUE(sampler.take(0.75));   // a gap of several periods: one frame
  EXPECT_FALSE(sampler.take(0.79));  // the grid goes on from t0: the next boundary is 0.8
  EXPECT_TRUE(sampler.take(0.8));
  EXPECT_TRUE(sampler.take(0.1));  // reset: a new grid
  EXPECT_FALSE(sampler.take(0.15));
  EXPECT_TRUE(sampler.take(0.2));
  EXPECT_THROW(FrameSampler(0), std::invalid_argument);
}

}  // namespace
}  // namespace evoloco
