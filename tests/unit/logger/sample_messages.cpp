#include "tests/unit/logger/sample_messages.h"

#include <random>

namespace evoloco::testing {

namespace {

class Values {
 public:
  explicit Values(uint64_t seed) : rng_(seed) {}
  double real() { return std::uniform_real_distribution<double>(-10, 10)(rng_); }
  float real_f() { return static_cast<float>(real()); }
  int32_t integer() { return std::uniform_int_distribution<int32_t>(-100000, 100000)(rng_); }
  int64_t big() { return std::uniform_int_distribution<int64_t>(1, int64_t{1} << 50)(rng_); }
  int8_t small() { return static_cast<int8_t>(std::uniform_int_distribution<int>(0, 5)(rng_)); }
  int8_t flag() { return static_cast<int8_t>(std::uniform_int_distribution<int>(0, 1)(rng_)); }
  std::string text(const std::string& stem) { return stem + "_" + std::to_string(integer()); }
  std::vector<double> reals(size_t n) {
    std::vector<double> v(n);
    for (auto& x : v) x = real();
    return v;
  }
  template <size_t N>
  void fill(double (&a)[N]) {
    for (auto& x : a) x = real();
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace

// A trailer with seeded values (not a valid MAC: export and logs carry it as it is).
void fill_auth(auth_t& a, Values& v) {
  a.session = v.big();
  a.counter = v.big();
  a.utime = v.big();
  for (auto& b : a.mac) b = static_cast<uint8_t>(v.integer());
}

robot_state_t make_robot_state(int64_t seq, uint64_t seed) {
  Values v(seed * 1000003 + static_cast<uint64_t>(seq));
  robot_state_t m{};
  m.utime = 1'000'000 + seq * 1000;
  m.seq = seq;
  m.last_command_seq = seq - 1;
  m.num_joints = 12;
  for (int i = 0; i < 12; ++i) m.joint_names.push_back(std::string("J").append(std::to_string(i)));
  m.q = v.reals(12);
  m.qd = v.reals(12);
  m.tau = v.reals(12);
  v.fill(m.base_pos_world);
  v.fill(m.base_quat_world);
  v.fill(m.base_linvel_world);
  v.fill(m.base_angvel_body);
  m.num_feet = 4;
  m.foot_names = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};
  for (int i = 0; i < 4; ++i) {
    m.foot_contact.push_back(v.flag());
    m.foot_force_world.push_back(v.reals(3));
  }
  m.flags = v.integer();
  m.rejected_stale = v.integer();
  m.rejected_out_of_order = v.integer();
  m.rejected_nonfinite = v.integer();
  m.rejected_size = v.integer();
  m.rejected_gains = v.integer();
  m.rejected_undecodable = v.integer();
  m.rejected_unauthenticated = v.integer();
  m.rejected_bad_mac = v.integer();
  m.rejected_replayed = v.integer();
  m.reject_text = "kp < 0 on joint " + std::to_string(seq % 12);
  fill_auth(m.auth, v);
  return m;
}

SampleMessages make_sample_messages(uint64_t seed) {
  Values v(seed);
  SampleMessages s{};  // {}: LCM types leave their fields uninitialised
  s.robot_state = make_robot_state(7, seed);

  auto& c = s.joint_command;
  c.utime = v.big();
  c.seq = v.big();
  c.state_seq = v.big();
  c.mode = joint_command_t::MODE_IMPEDANCE;
  c.num_joints = 12;
  c.tau_ff = v.reals(12);
  c.q_des = v.reals(12);
  c.qd_des = v.reals(12);
  c.kp = v.reals(12);
  c.kd = v.reals(12);
  fill_auth(c.auth, v);

  auto& r = s.srbd_reference;
  r.utime = v.big();
  r.seq = v.big();
  r.cell = v.integer();
  r.t_s = v.real();
  v.fill(r.base_pos_world);
  v.fill(r.base_quat_world);
  v.fill(r.base_linvel_world);
  v.fill(r.base_angvel_body);
  r.num_feet = 4;
  for (int i = 0; i < 4; ++i) {
    r.foot_pos_world.push_back(v.reals(3));
    r.foot_vel_world.push_back(v.reals(3));
    r.foot_stance.push_back(v.flag());
    r.foot_force_world.push_back(v.reals(3));
    r.foot_phase.push_back(v.integer());
  }

  auto& st = s.controller_status;
  st.utime = v.big();
  st.seq = v.big();
  st.mode = v.small();
  st.active_cell = v.integer();
  st.archive_id = v.text("archive");
  st.period_mean_us = v.real();
  st.period_max_us = v.real();
  st.jitter_p99_us = v.real();
  st.compute_mean_us = v.real();
  st.compute_max_us = v.real();
  st.ticks = v.big();
  st.overruns = v.big();
  st.state_age_ms = v.real();
  st.wbik_residual = v.real();
  st.wbik_iterations = v.integer();
  st.faults = v.integer();
  st.fault_text = "tilt, \"quoted\" and\nmultiline";  // CSV quoting
  st.dropped_undecodable = v.big();
  st.dropped_auth = v.big();
  st.dropped_invalid = v.big();
  st.drop_text = "ROBOT_STATE truncated 2, bad_mac 1";

  auto& a = s.archive;
  a.utime = v.big();
  a.seq = v.big();
  a.archive_id = v.text("id");
  a.robot = "anymal";
  a.gait = "trot";
  a.num_inputs = 26;
  a.num_hidden = 5;
  a.num_outputs = 12;
  a.activation = "tanh";
  a.seed = v.big();
  a.evaluations = v.big();
  a.steps = v.big();
  a.wall_s = v.real();
  a.config_text = "[evolver]\nseed = 1\nbatch = 256\n";
  a.num_cells = 3;
  for (int i = 0; i < 3; ++i) {
    archive_cell_t cell{};
    cell.filled = v.flag();
    cell.fitness = v.real();
    cell.heading_rad = v.real();
    cell.final_x = v.real();
    cell.final_y = v.real();
    cell.final_yaw = v.real();
    cell.num_params = 7;
    for (int k = 0; k < 7; ++k) cell.params.push_back(v.real_f());
    a.cells.push_back(cell);
  }

  auto& p = s.evolver_progress;
  p.utime = v.big();
  p.seq = v.big();
  p.gait = "jump";
  p.evaluations = v.big();
  p.steps = v.big();
  p.invalid = v.big();
  p.elapsed_s = v.real();
  p.time_left_s = v.real();
  p.steps_per_s = v.real();
  p.episodes_per_s = v.real();
  p.coverage = v.integer();
  p.num_cells = v.integer();
  p.qd_score = v.real();
  p.best_fitness = v.real();
  p.best_distance_m = v.real();

  auto& ps = s.policy_select;
  ps.utime = v.big();
  ps.seq = v.big();
  ps.command = v.small();
  ps.by_heading = v.flag();
  ps.cell = v.integer();
  ps.heading_rad = v.real();
  fill_auth(ps.auth, v);

  auto& sc = s.sim_control;
  sc.utime = v.big();
  sc.seq = v.big();
  sc.command = v.small();
  v.fill(sc.push_force_world);
  sc.push_duration_s = v.real();
  v.fill(sc.base_pos_world);
  v.fill(sc.base_quat_world);
  sc.num_joints = 12;
  sc.q = v.reals(12);
  fill_auth(sc.auth, v);

  auto& ri = s.run_info;
  ri.utime = v.big();
  ri.seq = v.big();
  ri.process = "evoloco-test";
  ri.version = "0.0.0 (git test)";
  ri.num_entries = 2;
  ri.keys = {"robot", "config:x.ini"};
  ri.values = {"anymal", "[a]\nb = 1, 2\n"};
  return s;
}

std::vector<std::pair<std::string, std::vector<uint8_t>>> encoded_samples(const SampleMessages& s) {
  return {{"ROBOT_STATE", encode(s.robot_state)},
          {"ROBOT_COMMAND", encode(s.joint_command)},
          {"SRBD_REFERENCE", encode(s.srbd_reference)},
          {"CONTROLLER_STATUS", encode(s.controller_status)},
          {"EVOLOCO_ARCHIVE", encode(s.archive)},
          {"EVOLOCO_PROGRESS", encode(s.evolver_progress)},
          {"POLICY_SELECT", encode(s.policy_select)},
          {"SIM_CONTROL", encode(s.sim_control)},
          {"TEST_RUN_INFO", encode(s.run_info)}};
}

}  // namespace evoloco::testing
