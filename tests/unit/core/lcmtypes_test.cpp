// Every evoloco LCM type survives an encode/decode round trip; truncated or foreign bytes are
// refused by the decoder instead of producing a message.
#include <gtest/gtest.h>
#include <evoloco/archive_t.hpp>
#include <evoloco/controller_status_t.hpp>
#include <evoloco/evolver_progress_t.hpp>
#include <evoloco/joint_command_t.hpp>
#include <evoloco/policy_select_t.hpp>
#include <evoloco/robot_state_t.hpp>
#include <evoloco/run_info_t.hpp>
#include <evoloco/sim_control_t.hpp>
#include <evoloco/srbd_reference_t.hpp>

#include <random>
#include <vector>

namespace evoloco {
namespace {

std::mt19937_64 rng(42);
double rnd() {
  return std::uniform_real_distribution<double>(-10, 10)(rng);
}

template <class Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> buf(m.getEncodedSize());
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

template <class Msg>
void expect_round_trip(const Msg& m) {
  const auto bytes = encode(m);
  Msg back;
  ASSERT_EQ(back.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  EXPECT_EQ(encode(back), bytes);  // every field came back (re-encoding is byte-identical)
  // Any truncation is refused.
  for (size_t cut : {size_t{0}, size_t{4}, size_t{8}, bytes.size() / 2, bytes.size() - 1}) {
    Msg t;
    EXPECT_LT(t.decode(bytes.data(), 0, static_cast<int>(cut)), 0) << "cut at " << cut;
  }
}

// Bytes of another type (a different fingerprint) are refused.
template <class Msg, class Other>
void expect_foreign_refused(const Other& other) {
  const auto bytes = encode(other);
  Msg m;
  EXPECT_LT(m.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
}

robot_state_t make_state() {
  robot_state_t s;
  s.utime = 123456789;
  s.seq = 42;
  s.last_command_seq = 41;
  s.num_joints = 12;
  for (int i = 0; i < 12; ++i) {
    s.joint_names.push_back(std::string("J").append(std::to_string(i)));
    s.q.push_back(rnd());
    s.qd.push_back(rnd());
    s.tau.push_back(rnd());
  }
  for (int i = 0; i < 3; ++i) {
    s.base_pos_world[i] = rnd();
    s.base_linvel_world[i] = rnd();
    s.base_angvel_body[i] = rnd();
  }
  s.base_quat_world[0] = 1;
  s.num_feet = 4;
  for (int i = 0; i < 4; ++i) {
    s.foot_names.push_back(std::string("F").append(std::to_string(i)));
    s.foot_contact.push_back(i % 2);
    s.foot_force_world.push_back({rnd(), rnd(), rnd()});
  }
  s.flags = int32_t{robot_state_t::FLAG_WATCHDOG} | int32_t{robot_state_t::FLAG_FALLEN};
  s.rejected_stale = 1;
  s.rejected_out_of_order = 2;
  s.rejected_nonfinite = 3;
  s.rejected_size = 4;
  return s;
}

TEST(LcmTypes, RobotStateRoundTrip) {
  expect_round_trip(make_state());
}

TEST(LcmTypes, JointCommandRoundTrip) {
  joint_command_t c;
  c.utime = 1;
  c.seq = 2;
  c.state_seq = 3;
  c.mode = joint_command_t::MODE_IMPEDANCE;
  c.num_joints = 12;
  for (auto* v : {&c.tau_ff, &c.q_des, &c.qd_des, &c.kp, &c.kd})
    for (int i = 0; i < 12; ++i) v->push_back(rnd());
  expect_round_trip(c);
  expect_foreign_refused<joint_command_t>(make_state());
}

TEST(LcmTypes, SrbdReferenceRoundTrip) {
  srbd_reference_t r{};
  r.utime = 5;
  r.seq = 6;
  r.cell = 90;
  r.t_s = 1.25;
  r.base_quat_world[0] = 1;
  r.num_feet = 4;
  for (int i = 0; i < 4; ++i) {
    r.foot_pos_world.push_back({rnd(), rnd(), rnd()});
    r.foot_vel_world.push_back({rnd(), rnd(), rnd()});
    r.foot_stance.push_back(i < 2);
    r.foot_force_world.push_back({rnd(), rnd(), rnd()});
    r.foot_phase.push_back(i * 25);
  }
  expect_round_trip(r);
  expect_foreign_refused<srbd_reference_t>(make_state());
}

TEST(LcmTypes, ControllerStatusRoundTrip) {
  controller_status_t s{};
  s.utime = 7;
  s.seq = 8;
  s.mode = controller_status_t::MODE_WALK;
  s.active_cell = 3;
  s.archive_id = "abcdef";
  s.period_mean_us = 1000.5;
  s.overruns = 3;
  s.faults = controller_status_t::FAULT_TILT;
  s.fault_text = "tilt 0.9 rad";
  expect_round_trip(s);
}

TEST(LcmTypes, ArchiveRoundTrip) {
  archive_t a{};
  a.utime = 9;
  a.seq = 10;
  a.archive_id = "0123456789abcdef";
  a.robot = "anymal";
  a.gait = "trot";
  a.num_inputs = 26;
  a.num_hidden = 5;
  a.num_outputs = 12;
  a.activation = "tanh";
  a.seed = 1;
  a.evaluations = 1000;
  a.config_text = "[evolver]\nseed = 1\n";
  a.num_cells = 180;
  for (int c = 0; c < 180; ++c) {
    archive_cell_t cell{};
    cell.filled = c % 3 != 0;
    cell.fitness = rnd();
    cell.heading_rad = rnd();
    cell.num_params = cell.filled ? 207 : 0;
    for (int p = 0; p < cell.num_params; ++p) cell.params.push_back(static_cast<float>(rnd()));
    a.cells.push_back(cell);
  }
  expect_round_trip(a);
  expect_foreign_refused<archive_t>(make_state());
}

TEST(LcmTypes, SmallTypesRoundTrip) {
  evolver_progress_t p{};
  p.utime = 1;
  p.gait = "jump";
  p.coverage = 180;
  p.num_cells = 180;
  p.qd_score = 1234.5;
  expect_round_trip(p);
  policy_select_t s{};
  s.command = policy_select_t::COMMAND_WALK;
  s.by_heading = true;
  s.heading_rad = 1.0;
  expect_round_trip(s);
  sim_control_t c{};
  c.command = sim_control_t::COMMAND_PUSH;
  c.push_force_world[0] = 50;
  c.push_duration_s = 0.2;
  c.num_joints = 12;
  c.q.assign(12, 0.3);
  expect_round_trip(c);
  run_info_t r{};
  r.process = "evoloco-logger";
  r.num_entries = 2;
  r.keys = {"robot", "archive_id"};
  r.values = {"anymal", "abc"};
  expect_round_trip(r);
  expect_foreign_refused<policy_select_t>(c);
}

}  // namespace
}  // namespace evoloco
